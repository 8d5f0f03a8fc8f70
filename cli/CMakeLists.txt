# The yawsweep command line: point and curve here; the service verbs (run,
# coordinator, worker, serve, listen, status) come from yawsweep_service.
add_executable(yawsweep main.c bench.c)
target_link_libraries(yawsweep PRIVATE yawsweep::core)
if(TARGET yawsweep_service)
  target_link_libraries(yawsweep PRIVATE yawsweep_service)
  target_compile_definitions(yawsweep PRIVATE YS_HAVE_SERVICE=1)
endif()
