# The test suite: one CTest per case, each with a timeout.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

set(YS_TEST_TIMEOUT 60 CACHE STRING "Default per-test timeout, seconds")
set(YS_REF_DIR "${YS_SHARED_DIR}/reference/nrel5mw")

# ys_add_cmocka_test(NAME src.c CASES a b c [TIMEOUT s] [LIBS ...])
# Builds one executable and registers one CTest per cmocka case: the
# executable runs only the case named on its command line and fails if that
# name is not one of its cases (so a typo cannot make an empty pass).
function(ys_add_cmocka_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;CASES;LIBS" ${ARGN})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT ${YS_TEST_TIMEOUT})
  endif()
  add_executable(${name} ${A_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                             ${PROJECT_SOURCE_DIR}/libcore/src)
  target_compile_definitions(${name} PRIVATE
    YS_REF_DIR="${YS_REF_DIR}" YS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    YS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE yawsweep::core PkgConfig::CMOCKA ${A_LIBS})
  foreach(c IN LISTS A_CASES)
    add_test(NAME ${name}.${c} COMMAND ${name} ${c})
    set_tests_properties(${name}.${c} PROPERTIES TIMEOUT ${A_TIMEOUT}
      SKIP_RETURN_CODE 77)
  endforeach()
endfunction()

# ys_add_cli_fail_test(NAME REGEX ARGS...): the yawsweep CLI must exit non-zero
# and print to stderr a message matching REGEX (file, line, field).
function(ys_add_cli_fail_test name regex)
  add_test(NAME cli_fail.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_fail.sh "${regex}"
            $<TARGET_FILE:yawsweep> ${ARGN})
  set_tests_properties(cli_fail.${name} PROPERTIES TIMEOUT 30)
endfunction()

# Each area of the suite keeps its registrations in its own file.
include(${CMAKE_CURRENT_SOURCE_DIR}/core.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/parsers.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/inflow.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/service.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/table.cmake OPTIONAL)
