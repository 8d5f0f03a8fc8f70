# The test suite: one CTest per case, each with a timeout. Every case is
# written once: cmocka cases are found in their source's case array, service
# tests are the scripts in service/ and netns/ (tests/README.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

set(YS_TEST_TIMEOUT 60 CACHE STRING "Default per-test timeout, seconds")
set(YS_REF_DIR "${YS_SHARED_DIR}/reference/nrel5mw")

# ys_cmocka_cases(SOURCE OUT): the case names of a cmocka test source, as
# Cyclone DDS's CMake finds its CU_Test() cases: every NAME written as
# WRAPPER(NAME) in the source's `const struct CMUnitTest NAME[] = {...}`
# array (cmocka_unit_test(NAME), or a macro of the file's own). Comments are
# ignored. Configuring fails when there is no such array, when it names no
# case or names one twice; CMake runs again when the source changes.
function(ys_cmocka_cases src out)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
  file(READ ${src} text)
  string(REGEX REPLACE "/\\*([^*]|\\*+[^*/])*\\*+/" " " text "${text}")
  string(REGEX REPLACE "//[^\n]*" " " text "${text}")
  set(ws "[ \t\r\n]*")
  set(id "[A-Za-z_][A-Za-z_0-9]*")
  string(REGEX MATCH "CMUnitTest${ws}${id}${ws}\\[${ws}\\]${ws}=${ws}{[^}]*}" array "${text}")
  if(NOT array)
    message(FATAL_ERROR "${src}: no `struct CMUnitTest tests[] = {...}` case array found")
  endif()
  string(REGEX MATCHALL "${id}${ws}\\(${ws}${id}${ws}\\)" entries "${array}")
  set(cases "")
  foreach(e IN LISTS entries)
    string(REGEX REPLACE "^${id}${ws}\\(${ws}(${id})${ws}\\)$" "\\1" name "${e}")
    list(APPEND cases ${name})
  endforeach()
  list(LENGTH cases n)
  set(unique ${cases})
  list(REMOVE_DUPLICATES unique)
  list(LENGTH unique n_unique)
  if(n EQUAL 0)
    message(FATAL_ERROR "${src}: the case array names no case (WRAPPER(name) entries)")
  elseif(NOT n EQUAL n_unique)
    message(FATAL_ERROR "${src}: a case is named twice in the case array")
  endif()
  set(${out} ${cases} PARENT_SCOPE)
endfunction()

# ys_add_cmocka_test(NAME SOURCES src.c [TIMEOUT s] [CASE_TIMEOUT case s ...]
#                    [LIBS ...])
# Builds one executable and registers one CTest NAME.<case> per case of its
# source (ys_cmocka_cases), with TIMEOUT (default YS_TEST_TIMEOUT) unless
# CASE_TIMEOUT gives that case its own. The executable runs only the case
# named on its command line and fails if that name is not one of its cases
# (so a typo cannot make an empty pass); exit 77 is a skip.
# registration.NAME checks that the executable's own list of cases (--list)
# is the one registered, so that an entry the scan cannot read fails there.
function(ys_add_cmocka_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;CASE_TIMEOUT;LIBS" ${ARGN})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT ${YS_TEST_TIMEOUT})
  endif()
  add_executable(${name} ${A_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                             ${YS_CORE_SRC_DIRS})
  target_compile_definitions(${name} PRIVATE
    YS_REF_DIR="${YS_REF_DIR}" YS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    YS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE yawsweep::core PkgConfig::CMOCKA ${A_LIBS})
  list(GET A_SOURCES 0 src)
  ys_cmocka_cases(${CMAKE_CURRENT_SOURCE_DIR}/${src} cases)
  foreach(c IN LISTS cases)
    set(timeout ${A_TIMEOUT})
    list(FIND A_CASE_TIMEOUT ${c} k)
    if(k GREATER_EQUAL 0)
      math(EXPR k "${k} + 1")
      list(GET A_CASE_TIMEOUT ${k} timeout)
    endif()
    add_test(NAME ${name}.${c} COMMAND ${name} ${c})
    set_tests_properties(${name}.${c} PROPERTIES TIMEOUT ${timeout} SKIP_RETURN_CODE 77)
  endforeach()
  # A CASE_TIMEOUT for a case that does not exist is a typo, not a setting.
  list(LENGTH A_CASE_TIMEOUT n)
  if(n GREATER 0)
    math(EXPR last "${n} - 1")
    foreach(k RANGE 0 ${last} 2)
      list(GET A_CASE_TIMEOUT ${k} c)
      if(NOT c IN_LIST cases)
        message(FATAL_ERROR "ys_add_cmocka_test(${name}): CASE_TIMEOUT names no case '${c}'")
      endif()
    endforeach()
  endif()
  string(REPLACE ";" "," expected "${cases}")
  add_test(NAME registration.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${name}> -DEXPECTED=${expected}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cases.cmake)
  set_tests_properties(registration.${name} PROPERTIES TIMEOUT 30)
endfunction()

# ys_add_cli_fail_test(NAME REGEX ARGS...): the yawsweep CLI must exit non-zero
# and print to stderr a message matching REGEX (file, line, field).
function(ys_add_cli_fail_test name regex)
  add_test(NAME cli_fail.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_fail.sh "${regex}"
            $<TARGET_FILE:yawsweep> ${ARGN})
  set_tests_properties(cli_fail.${name} PROPERTIES TIMEOUT 30)
endfunction()

# The model (ys_test_model.c: the fixtures they share): the identities and
# the paper's results (test_core), the torque balance and the BEM
# (test_solve), the blade-element kernels and their root tables
# (test_kernel), the skewed momentum closures (test_momentum), the
# controller's envelope (test_envelope).
ys_add_cmocka_test(test_core SOURCES test_core.c ys_test_model.c TIMEOUT 300)
ys_add_cmocka_test(test_solve SOURCES test_solve.c ys_test_model.c TIMEOUT 300)
ys_add_cmocka_test(test_kernel SOURCES test_kernel.c ys_test_model.c LIBS Threads::Threads
                   TIMEOUT 300)
ys_add_cmocka_test(test_momentum SOURCES test_momentum.c ys_test_model.c LIBS Threads::Threads
                   TIMEOUT 300)
# The turbine's whole controller: regions 1.5 to 3, blade pitch, the cuts
# (test_envelope; the NREL 5 MW's power curve skips without the reference).
ys_add_cmocka_test(test_envelope SOURCES test_envelope.c ys_test_model.c TIMEOUT 300)
# Shaft tilt and precone in the kinematics: the geometry's identities
# (test_geometry).
ys_add_cmocka_test(test_geometry SOURCES test_geometry.c ys_test_model.c TIMEOUT 300)

# Inflow profiles: power law, Ekman layer, measured CSV (libcore/src/model/inflow.c,
# ekman.c, profile_csv.c).
# The example profile shipped in examples/ is loaded as a test too, so that it
# cannot drift out of the format the reader accepts.
ys_add_cmocka_test(test_inflow SOURCES test_inflow.c)
target_compile_definitions(test_inflow PRIVATE YS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# The turbine file readers: OpenFAST AirfoilInfo, AeroDyn v15 (main and
# blade), ElastoDyn, ServoDyn, ROSCO DISCON.IN and the turbine YAML. Cases
# that need the NREL 5 MW reference files skip (77) when they are absent.
ys_add_cmocka_test(test_parsers SOURCES test_parsers.c)

# Tables: the NetCDF-4 table (round trip, ncdump, atomic write), the CSV
# export and the in-process sweep's determinism (libcore/src/table*.c,
# sweep.c). Job files: the YAML job reader, FROM:TO:STEP axes and angles
# (job_yaml.c, axis.c, angle.c); the shipped example jobs are parsed by the
# tests, so they cannot drift out of the schema the reader accepts.
ys_add_cmocka_test(test_table SOURCES test_table.c TIMEOUT 120 LIBS PkgConfig::NETCDF
                   yawsweep::core_internal)
target_compile_definitions(test_table PRIVATE YS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
ys_add_cmocka_test(test_job SOURCES test_job.c)
target_compile_definitions(test_job PRIVATE YS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# Yaw sub-ranges of a pair (libcore/src/table/sweep.c, case_ref.c): bit for bit
# the whole pair's cells for every cut and every model and solver, with the
# aligned reference solved per run or given; a table stored in pieces.
ys_add_cmocka_test(test_sweep SOURCES test_sweep.c TIMEOUT 180)

# The host-shared root-table cache (libcore/src/aero/kcache.c): the same
# cells with it off, cold, warm, after corrupted, unmarked, foreign and
# linked files, with concurrent builders (one killed), a small budget and
# eviction; folders it must refuse; written by one kernel, read by another.
ys_add_cmocka_test(test_kcache SOURCES test_kcache.c TIMEOUT 240)

# The coordinator's progress (coordinator/rate.c, progress.c) on made-up
# clocks: points/s over a moving window of results, an ETA, a resumed job's
# rate, the bar line's text.
ys_add_cmocka_test(test_progress SOURCES test_progress.c LIBS yawsweep::coordinator)

# The coordinator's journal and its groups: a group counts once committed,
# bit for bit; a process killed inside a group keeps every committed group
# and loses the open one (coordinator/journal.c).
ys_add_cmocka_test(test_journal SOURCES test_journal.c LIBS yawsweep::coordinator)

# Lookups for controllers: interpolation, the failed/flagged/outside rule,
# the table slot under concurrent readers, and the per-(shear, veer)
# summaries against the model (libcore/src/table/lut.c, summary.c).
ys_add_cmocka_test(test_lut SOURCES test_lut.c LIBS Threads::Threads)

# Tables on the bus without DDS: the Table header and TableChunk samples,
# reassembly in any order into a table and a lookup table, and every kind
# of bad sample refused (idl/tablebus_*.c).
ys_add_cmocka_test(test_tablebus SOURCES test_tablebus.c LIBS yawsweep::bus)

# Install and embed: `cmake --install` into a prefix of its own, then a small
# program built out of source against the installed tree through the CMake
# package (shared and static libcore) and through pkg-config.
set(YS_INSTALL_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/install/prefix)
set(YS_EMBED_CFLAGS "")
if(YS_SANITIZE)
  set(YS_EMBED_CFLAGS "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
foreach(mode tree find_package find_package_static pkg_config)
  add_test(NAME install.${mode} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/install.sh ${mode})
  set_tests_properties(install.${mode} PROPERTIES TIMEOUT 120
    ENVIRONMENT "YS_BUILD=${PROJECT_BINARY_DIR};YS_PREFIX=${YS_INSTALL_PREFIX};YS_WORK=${CMAKE_CURRENT_BINARY_DIR}/install;YS_SOURCE=${PROJECT_SOURCE_DIR};CC=${CMAKE_C_COMPILER};YS_EMBED_CFLAGS=${YS_EMBED_CFLAGS}")
  if(mode STREQUAL "tree")
    set_tests_properties(install.${mode} PROPERTIES FIXTURES_SETUP ys_installed)
  else()
    set_tests_properties(install.${mode} PROPERTIES FIXTURES_REQUIRED ys_installed)
  endif()
endforeach()

# The command line (cli.cmake) and the sweep service (service.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/service.cmake)
# What controllers use: lookup, summarize, plan.
include(${CMAKE_CURRENT_SOURCE_DIR}/controllers.cmake)
# The Python package (python/): tables, lookups, the service, FLORIS, plots,
# field-data validation; and its offline install into a virtual environment.
include(${CMAKE_CURRENT_SOURCE_DIR}/python.cmake)

# The documentation's examples are what the program prints (docs/check_examples.py).
# Only the io files include libyaml, libcsv or NetCDF (io_includes.cmake).
add_test(NAME layers.io_includes
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/io_includes.cmake)
# libcore's folders depend one way and no files call each other in a circle
# (layers/floors.py reads the symbols of every object file).
add_test(NAME layers.libcore_floors
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers/floors.py
                 $<TARGET_OBJECTS:yawsweep_core_objects>
         COMMAND_EXPAND_LISTS)
add_test(NAME model.umm_pressure
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_umm_pressure.py)
set_tests_properties(model.umm_pressure PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
  ENVIRONMENT "YS_SOURCE=${PROJECT_SOURCE_DIR}")
add_test(NAME docs.examples COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_examples.py)
set_tests_properties(docs.examples PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "YS_EXE=$<TARGET_FILE:yawsweep>;YS_SOURCE=${PROJECT_SOURCE_DIR};YS_SHARED=${YS_SHARED_DIR}")
