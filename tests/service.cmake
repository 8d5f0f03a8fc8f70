# service.cmake: tests of the sweep service (coordinator, workers, run, serve,
# listen) with real processes and real DDS on the loopback interface. Each
# test is a shell script in service/ with its own DDS domain id (counted up
# from YS_SERVICE_DOMAIN_BASE) and a discovery tag unique to the invocation,
# so `ctest -j` and concurrent build trees are safe.
add_executable(ys_table_tool service/ys_table_tool.c)
target_link_libraries(ys_table_tool PRIVATE yawsweep::core PkgConfig::NETCDF)

set(YS_SERVICE_DOMAIN_BASE 100 CACHE STRING "First DDS domain id used by the service tests")
set_property(GLOBAL PROPERTY YS_SERVICE_NEXT_DOMAIN ${YS_SERVICE_DOMAIN_BASE})

# ys_add_service_test(NAME [TIMEOUT s]): runs service/NAME.sh.
function(ys_add_service_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "" ${ARGN})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 60)
  endif()
  get_property(domain GLOBAL PROPERTY YS_SERVICE_NEXT_DOMAIN)
  math(EXPR next "${domain} + 1")
  set_property(GLOBAL PROPERTY YS_SERVICE_NEXT_DOMAIN ${next})
  add_test(NAME service.${name}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/service/${name}.sh)
  set_tests_properties(service.${name} PROPERTIES
    TIMEOUT ${A_TIMEOUT}
    SKIP_RETURN_CODE 77
    ENVIRONMENT "YS_EXE=$<TARGET_FILE:yawsweep>;YS_WORKER_EXE=$<TARGET_FILE:yawsweep-worker>;YS_TOOL=$<TARGET_FILE:ys_table_tool>;YS_DOMAIN=${domain};YS_DDS_CONFIG=${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml;YS_DATA=${CMAKE_CURRENT_SOURCE_DIR}/service/data;YS_WORK=${CMAKE_CURRENT_BINARY_DIR}/service/${name}")
endfunction()

if(TARGET yawsweep_service)
  ys_add_service_test(help TIMEOUT 20)
  ys_add_service_test(e2e TIMEOUT 40)
  ys_add_service_test(determinism TIMEOUT 40)
  ys_add_service_test(late_worker TIMEOUT 40)
  ys_add_service_test(two_jobs TIMEOUT 40)
  ys_add_service_test(serve_listen TIMEOUT 40)
  ys_add_service_test(many_processes TIMEOUT 60)
  ys_add_service_test(worker_sigterm TIMEOUT 40)
  ys_add_cli_fail_test(service_bad_job "grid.yaw_deg" coordinator
    ${CMAKE_CURRENT_SOURCE_DIR}/service/data/bad.yaml --dds-config
    ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml)
  ys_add_cli_fail_test(service_run_bad_job "grid.yaw_deg" run
    ${CMAKE_CURRENT_SOURCE_DIR}/service/data/bad.yaml --workers 1)
  ys_add_cli_fail_test(service_bad_dds_config "no-such-file.xml" worker
    --dds-config /nonexistent/no-such-file.xml)
  ys_add_cli_fail_test(service_bad_workers "--workers" run --workers 0)
  ys_add_cli_fail_test(service_serve_no_file "no table" serve)
endif()
