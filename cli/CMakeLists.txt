# The yawsweep command line: point, curve (and the service verbs).
add_executable(yawsweep main.c)
target_link_libraries(yawsweep PRIVATE yawsweep::core)
