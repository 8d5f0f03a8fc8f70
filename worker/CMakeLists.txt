# The worker's logic lives in the yawsweep_service library (with the
# coordinator); a standalone yawsweep-worker binary is built here too, for
# hosts that only compute: it is `yawsweep worker` and nothing else.
target_sources(yawsweep_service PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/worker.c)

add_executable(yawsweep-worker main.c)
target_link_libraries(yawsweep-worker PRIVATE yawsweep_service)
install(TARGETS yawsweep-worker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
