# worker/: the worker library (yawsweep::worker: learn jobs and assignments
# from the bus, compute them with libcore, answer) and its verb, and
# yawsweep-worker, the binary for hosts that only compute: `yawsweep worker`
# and nothing else. It links libcore and the bus contract only, so a compute
# host needs neither SQLite nor the coordinator.
include(GNUInstallDirs)

add_library(yawsweep_worker STATIC worker.c compute.c verb.c loadgen.c)
add_library(yawsweep::worker ALIAS yawsweep_worker)
target_include_directories(yawsweep_worker PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(yawsweep_worker PUBLIC yawsweep::bus)

add_executable(yawsweep-worker main.c)
target_link_libraries(yawsweep-worker PRIVATE yawsweep::worker)

install(TARGETS yawsweep-worker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/deploy/yawsweep-worker@.service
  DESTINATION ${CMAKE_INSTALL_DATADIR}/yawsweep/systemd)
