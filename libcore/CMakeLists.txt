# libcore: the physics. Turbine and airfoil data, inflow profiles,
# blade-element integrals, torque balance with NLopt.
#
# The sources are compiled once (yawsweep_core_objects) into two libraries:
#  - yawsweep_core (yawsweep::core in this tree), static: what the programs
#    and tests link, so that every binary computes with the same code;
#  - yawsweep_core_shared, the shared library for embedding, which exports
#    only the public API (ys_*, not the internal ys__* functions).
# Both are installed as libyawsweep with the public headers, a CMake package
# (find_package(yawsweep): yawsweep::core, the shared library, and
# yawsweep::core_static) and a pkg-config file (yawsweep.pc).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The sources by layer, each folder depending only on those above it in
# this list (docs/design.md): base/ (status, angles, flags, cells, shared
# helpers), model/ (polars, turbines, inflow), aero/ (rotor geometry,
# induction models, the blade-element kernels), solve/ (the torque balance),
# table/ (jobs, axes, sweeps, tables, lookups, summaries), io/ (every parser
# and file format: the only folder that includes libyaml, libcsv or NetCDF).
set(YS_CORE_SRC_DIRS)
foreach(_d base model aero solve table io)
  list(APPEND YS_CORE_SRC_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/src/${_d})
endforeach()
set(YS_CORE_SRC_DIRS ${YS_CORE_SRC_DIRS} PARENT_SCOPE)

add_library(yawsweep_core_objects OBJECT
  src/base/status.c
  src/base/gsl.c
  src/model/polar.c
  src/model/turbine.c
  src/model/builtin.c
  src/io/openfast_text.c
  src/io/sources.c
  src/io/openfast.c
  src/io/turbine_load.c
  src/io/turbine_yaml.c
  src/io/turbine_yaml_rows.c
  src/io/windio.c
  src/model/inflow.c
  src/io/profile_csv.c
  src/model/ekman.c
  src/aero/rotor.c
  src/aero/bem.c
  src/aero/sector.c
  src/aero/umm.c
  src/aero/umm_pressure.c
  src/aero/kpolar.c
  src/aero/ktable.c
  src/aero/kcache.c
  src/aero/kernel.c
  src/aero/kernel_generic.c
  src/solve/model.c
  src/solve/curve.c
  src/solve/balance.c
  src/solve/control.c
  src/solve/pitch.c
  src/solve/case.c
  src/solve/solve_nlopt.c
  src/solve/solve_fast.c
  src/solve/operating.c
  src/base/flags.c
  src/io/yaml.c
  src/base/angle.c
  src/table/axis.c
  src/io/job_yaml.c
  src/table/job.c
  src/io/file.c
  src/base/cell.c
  src/table/table.c
  src/io/table_netcdf.c
  src/io/table_csv.c
  src/table/sweep.c
  src/solve/case_ref.c
  src/solve/scale.c
  src/table/lut.c
  src/table/lut_slot.c
  src/io/lut_netcdf.c
  src/table/summary.c
  src/io/summary_netcdf.c
  src/base/util.c
)
# The block kernels, one per instruction set, picked at run time
# (src/aero/kernel.c); AVX2 and AVX-512 where the compiler has them (x86-64).
# None contracts a * b + c into a fused multiply-add (-ffp-contract=off,
# from the top level): every path computes the same bits. -fno-math-errno
# lets sqrt vectorise, -fno-trapping-math lets the selects of a lane loop
# become blends (neither changes a value); -O3 vectorises the lane loops.
include(CheckCCompilerFlag)
check_c_compiler_flag("-mavx2" YS_CC_AVX2)
check_c_compiler_flag("-mavx512f -mavx512dq -mavx512vl" YS_CC_AVX512)
set(_kernels src/aero/kernel_generic.c)
if(YS_CC_AVX2)
  target_sources(yawsweep_core_objects PRIVATE src/aero/kernel_avx2.c)
  target_compile_definitions(yawsweep_core_objects PRIVATE YS_HAVE_AVX2=1)
  set_property(SOURCE src/aero/kernel_avx2.c APPEND PROPERTY COMPILE_OPTIONS "-mavx2;-mtune=haswell")
  list(APPEND _kernels src/aero/kernel_avx2.c)
endif()
if(YS_CC_AVX512)
  target_sources(yawsweep_core_objects PRIVATE src/aero/kernel_avx512.c)
  target_compile_definitions(yawsweep_core_objects PRIVATE YS_HAVE_AVX512=1)
  set_property(SOURCE src/aero/kernel_avx512.c APPEND PROPERTY COMPILE_OPTIONS
    "-mavx512f;-mavx512dq;-mavx512vl;-mprefer-vector-width=512;-mtune=icelake-server")
  list(APPEND _kernels src/aero/kernel_avx512.c)
endif()
set_property(SOURCE ${_kernels} APPEND PROPERTY COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
target_include_directories(yawsweep_core_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${YS_CORE_SRC_DIRS} ${CMAKE_CURRENT_SOURCE_DIR}/internal ${CSV_INCLUDE_DIR})
target_compile_definitions(yawsweep_core_objects PRIVATE
  YS_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(yawsweep_core_objects
  PRIVATE NLopt::nlopt PkgConfig::YAML PkgConfig::GSL PkgConfig::NETCDF PkgConfig::CRYPTO)
set_target_properties(yawsweep_core_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)

foreach(kind STATIC SHARED)
  if(kind STREQUAL "STATIC")
    set(t yawsweep_core)
  else()
    set(t yawsweep_core_shared)
  endif()
  add_library(${t} ${kind} $<TARGET_OBJECTS:yawsweep_core_objects>)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t}
    PUBLIC m Threads::Threads
    PRIVATE NLopt::nlopt PkgConfig::YAML PkgConfig::GSL PkgConfig::NETCDF PkgConfig::CRYPTO
            ${CSV_LIBRARY})
  set_target_properties(${t} PROPERTIES OUTPUT_NAME yawsweep)
endforeach()
add_library(yawsweep::core ALIAS yawsweep_core)

# The helpers every layer of this tree shares (internal/ys__util.h: the hash,
# the UTC time stamp), for the programs and libraries built here; they link
# the static library, which has them. Not installed.
add_library(yawsweep_core_internal INTERFACE)
target_include_directories(yawsweep_core_internal INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>)
target_link_libraries(yawsweep_core_internal INTERFACE yawsweep_core)
add_library(yawsweep::core_internal ALIAS yawsweep_core_internal)
add_library(yawsweep::core_shared ALIAS yawsweep_core_shared)

# The shared library's dynamic symbol table: the public API only. The
# headers carry no export macros (libuv's and Cyclone's would be the other
# way); every public function is ys_<name> and every internal one ys__<name>,
# so a version script draws the line.
set(YS_CORE_MAP ${CMAKE_CURRENT_BINARY_DIR}/yawsweep_core.map)
file(WRITE ${YS_CORE_MAP} "{\n  global: ys_[!_]*;\n  local: *;\n};\n")
set_target_properties(yawsweep_core_shared PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME core LINK_DEPENDS ${YS_CORE_MAP})
target_link_options(yawsweep_core_shared PRIVATE "LINKER:--version-script=${YS_CORE_MAP}")
set_target_properties(yawsweep_core PROPERTIES EXPORT_NAME core_static)

# ---- install: libraries, headers, CMake package, pkg-config ----

set(YS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/yawsweep)
install(TARGETS yawsweep_core_shared EXPORT yawsweepTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS yawsweep_core EXPORT yawsweepStaticTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/yawsweep DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(EXPORT yawsweepTargets NAMESPACE yawsweep:: DESTINATION ${YS_CMAKE_DIR})
install(EXPORT yawsweepStaticTargets NAMESPACE yawsweep:: DESTINATION ${YS_CMAKE_DIR})
# yawsweep::core_static needs libcore's own dependencies where the consumer
# links (NLopt, libyaml, GSL, NetCDF and OpenSSL's libcrypto under the imported names this build
# used, and libcsv by path): it is defined only when they are found.
set(YS_PACKAGE_INIT "@PACKAGE_INIT@") # left for configure_package_config_file
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/yawsweepConfig.cmake.in @ONLY CONTENT [=[
# yawsweepConfig.cmake: find_package(yawsweep) gives yawsweep::core (the
# shared libyawsweep) and, when libcore's dependencies are found too,
# yawsweep::core_static.
@YS_PACKAGE_INIT@
include(CMakeFindDependencyMacro)
find_dependency(Threads)
include("${CMAKE_CURRENT_LIST_DIR}/yawsweepTargets.cmake")
if(NOT TARGET yawsweep::core_static)
  find_package(NLopt QUIET)
  find_package(PkgConfig QUIET)
  if(NLopt_FOUND AND PKG_CONFIG_FOUND)
    foreach(_ys_dep YAML:yaml-0.1 GSL:gsl NETCDF:netcdf CRYPTO:libcrypto)
      string(REPLACE ":" ";" _ys_dep "${_ys_dep}")
      list(GET _ys_dep 0 _ys_prefix)
      list(GET _ys_dep 1 _ys_module)
      if(NOT TARGET PkgConfig::${_ys_prefix})
        pkg_check_modules(${_ys_prefix} QUIET IMPORTED_TARGET ${_ys_module})
      endif()
    endforeach()
    if(TARGET PkgConfig::YAML AND TARGET PkgConfig::GSL AND TARGET PkgConfig::NETCDF AND
       TARGET PkgConfig::CRYPTO)
      include("${CMAKE_CURRENT_LIST_DIR}/yawsweepStaticTargets.cmake")
    endif()
  endif()
endif()
set(yawsweep_core_static_FOUND FALSE)
if(TARGET yawsweep::core_static)
  set(yawsweep_core_static_FOUND TRUE)
endif()
check_required_components(yawsweep)
]=])
configure_package_config_file(${CMAKE_CURRENT_BINARY_DIR}/yawsweepConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/yawsweepConfig.cmake INSTALL_DESTINATION ${YS_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/yawsweepConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/yawsweepConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/yawsweepConfigVersion.cmake
        DESTINATION ${YS_CMAKE_DIR})

# yawsweep.pc finds the prefix from its own place (pcfiledir), so that the
# tree works wherever `cmake --install --prefix` puts it.
file(RELATIVE_PATH YS_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" YS_PC_TO_PREFIX "${YS_PC_TO_PREFIX}")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/yawsweep.pc @ONLY CONTENT [=[
prefix=${pcfiledir}/@YS_PC_TO_PREFIX@
libdir=${prefix}/@CMAKE_INSTALL_LIBDIR@
includedir=${prefix}/@CMAKE_INSTALL_INCLUDEDIR@

Name: yawsweep
Description: Power of a yawed wind turbine under sheared and veered inflow (libcore)
Version: @PROJECT_VERSION@
Requires.private: nlopt yaml-0.1 gsl netcdf libcrypto
Libs: -L${libdir} -lyawsweep
Libs.private: -lcsv -lm -pthread
Cflags: -I${includedir}
]=])
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/yawsweep.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
