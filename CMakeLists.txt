# yawsweep: power of a yawed wind turbine under sheared and veered inflow,
# swept over a grid by workers over Cyclone DDS and served as lookup tables.
cmake_minimum_required(VERSION 3.22)
project(yawsweep VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(YS_WERROR "Treat compiler warnings as errors" OFF)
option(YS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(YS_BUILD_TESTS "Build the test suite" ON)
option(YS_FUZZ "Build libFuzzer targets (needs clang)" OFF)

# Same bits on every host: no floating-point contraction into FMA, no fast-math.
# A table filled by many machines must not depend on which one filled a cell.
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)
# M_PI and POSIX calls (clock_gettime, fork, ...) with C11.
add_compile_definitions(_DEFAULT_SOURCE _POSIX_C_SOURCE=200809L)
if(YS_WERROR)
  add_compile_options(-Werror)
endif()
if(YS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(YS_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "YS_FUZZ needs clang for libFuzzer: configure with CC=clang")
  endif()
  # Everything is instrumented for coverage and the sanitizers; only the fuzz
  # targets link libFuzzer's driver (-fsanitize=fuzzer, fuzz/CMakeLists.txt).
  # UBSan must stop at the first report, or libFuzzer never sees it as a crash.
  # The numerical kernels and solvers run without coverage feedback
  # (fuzz/coverage-ignore.txt says why), still under both sanitizers.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined
                      -fsanitize-coverage-ignorelist=${CMAKE_SOURCE_DIR}/fuzz/coverage-ignore.txt)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(NLopt REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
# OpenSSL's libcrypto: the SHA-256 of a turbine's source files (libcore; the
# cli finds OpenSSL on its own for the DDS Security documents).
pkg_check_modules(CRYPTO REQUIRED IMPORTED_TARGET libcrypto)
find_path(CSV_INCLUDE_DIR csv.h REQUIRED)
find_library(CSV_LIBRARY csv REQUIRED)

# Where the shared reference data sits (tests read it, never copy it).
set(YS_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Path to ../shared")

find_package(CycloneDDS REQUIRED)
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf)
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)

# The layers, one library per folder; each links only the ones above it:
#
#   libcore/      yawsweep::core         the physics; no DDS (installed, with its headers)
#   idl/          yawsweep::bus          the bus contract: IDL types, topics, QoS, Cyclone
#                                        configuration, conversions; a participant's runtime
#   worker/       yawsweep::worker       computes work items: core + bus    -> yawsweep-worker
#   coordinator/  yawsweep::coordinator  jobs, journal (SQLite), pre-flight, dispatch, tables,
#                                        serve: core + bus
#   cli/          yawsweep               the verb table; point, curve, bench, run, listen,
#                                        status, lookup, summarize, plan: all of the above
#   examples/controller/                 a controller on the bus: core + bus
add_subdirectory(libcore)
# The fuzz build needs libcore and, for the DDS sample targets, the bus,
# worker and coordinator libraries; the command line and the test suite are
# built by the normal and the YS_SANITIZE builds.
add_subdirectory(idl)
add_subdirectory(worker)
add_subdirectory(coordinator)
if(NOT YS_FUZZ)
  add_subdirectory(cli)
  add_subdirectory(examples/controller)
endif()

if(YS_BUILD_TESTS AND NOT YS_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
# The libFuzzer targets (YS_FUZZ), or their corpora replayed in the test suite.
if(YS_FUZZ OR YS_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
