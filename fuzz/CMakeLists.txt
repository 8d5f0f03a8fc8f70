# libFuzzer targets, one per input parser (issue 4, point 9). Built only with
# -DYS_FUZZ=ON and clang: the top-level file then compiles everything with
# -fsanitize=fuzzer-no-link,address,undefined, and each target here links
# libFuzzer's driver with -fsanitize=fuzzer. scripts/fuzz.sh builds and runs
# them over the seed corpora in corpus/<target>/.
add_library(ys_fuzz_common STATIC fuzz_common.c)
target_link_libraries(ys_fuzz_common PUBLIC yawsweep::core)

# The OpenFAST readers' private interface (ys__openfast.h) is what the
# AeroDyn, blade, ElastoDyn and DISCON targets call.
set(YS_FUZZ_TARGETS
  fuzz_job_yaml
  fuzz_turbine_yaml
  fuzz_aerodyn
  fuzz_blade
  fuzz_polar
  fuzz_elastodyn
  fuzz_discon
  fuzz_profile_csv)

foreach(t IN LISTS YS_FUZZ_TARGETS)
  add_executable(${t} ${t}.c)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/libcore/src)
  target_link_libraries(${t} PRIVATE ys_fuzz_common yawsweep::core)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()

# The list for scripts/fuzz.sh, so that a target added here is run there.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "")
foreach(t IN LISTS YS_FUZZ_TARGETS)
  file(APPEND ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${t}\n")
endforeach()
