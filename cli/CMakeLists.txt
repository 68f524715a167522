# The `trailscope` command line: run, fly, validate, plugins, inspect (the host, libtrailscope_core),
# eval (tools/eval's driver) and, in a ROS build, the bag reader (ros/). Each is linked here
# explicitly: the framework's library links none of them.
add_executable(trailscope trailscope_main.cpp)
target_link_libraries(trailscope PRIVATE trailscope_core trailscope_eval_driver)
if(TARGET trailscope_ros_io)
  target_link_libraries(trailscope PRIVATE trailscope_ros_io)
  target_compile_definitions(trailscope PRIVATE TRAILSCOPE_HAS_ROS=1)
endif()
add_dependencies(trailscope trailscope_plugins)
set_target_properties(trailscope PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin"
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS trailscope RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
