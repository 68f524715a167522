# The ROS 1 parts (README, "ROS"): the bag reader that `trailscope run --input flight.bag` uses, the
# sink_rosbag plugin that writes results into a bag, and the live node trailscope_ros. Built when
# TRAILSCOPE_WITH_ROS is on (the default) and Debian's ROS 1 packages are installed (the Makefile's
# DEBS). libtrailscope_core never links any of it: the bag reader is registered with source_video
# by the programs that link it (host/frame_sequence.h).
option(TRAILSCOPE_WITH_ROS "Build the ROS 1 parts when the ROS packages are installed" ON)
if(NOT TRAILSCOPE_WITH_ROS)
  message(STATUS "ROS parts switched off (TRAILSCOPE_WITH_ROS=OFF)")
  return()
endif()

# Debian's ROS 1 packages ship catkin CMake configs that need catkin (and pkg-config files that name
# packages Debian does not ship), so the headers and libraries are found directly.
set(ros_headers rosbag/bag.h ros/ros.h sensor_msgs/Image.h sensor_msgs/CompressedImage.h
    sensor_msgs/CameraInfo.h sensor_msgs/PointCloud2.h geometry_msgs/PolygonStamped.h
    geometry_msgs/PoseStamped.h geometry_msgs/Vector3Stamped.h nav_msgs/Path.h
    diagnostic_msgs/DiagnosticArray.h tf2_msgs/TFMessage.h)
set(ros_libraries rosbag_storage roscpp roscpp_serialization rostime cpp_common rosconsole
    xmlrpcpp console_bridge)
set(missing "")
set(TRAILSCOPE_ROS_INCLUDE_DIRS "")
foreach(h ${ros_headers})
  string(MAKE_C_IDENTIFIER "${h}" var)
  find_path(TRAILSCOPE_ROS_HEADER_${var} ${h})
  if(TRAILSCOPE_ROS_HEADER_${var})
    list(APPEND TRAILSCOPE_ROS_INCLUDE_DIRS "${TRAILSCOPE_ROS_HEADER_${var}}")
  else()
    list(APPEND missing ${h})
  endif()
endforeach()
set(TRAILSCOPE_ROS_LIBRARIES "")
foreach(l ${ros_libraries})
  find_library(TRAILSCOPE_ROS_LIB_${l} ${l})
  if(TRAILSCOPE_ROS_LIB_${l})
    list(APPEND TRAILSCOPE_ROS_LIBRARIES "${TRAILSCOPE_ROS_LIB_${l}}")
  else()
    list(APPEND missing lib${l})
  endif()
endforeach()
find_package(Boost QUIET COMPONENTS system filesystem)
if(NOT Boost_FOUND)
  list(APPEND missing boost_system boost_filesystem)
endif()
if(missing)
  message(STATUS "ROS parts not built: missing ${missing} (Debian 12: the ROS packages of the "
                 "Makefile's DEBS)")
  return()
endif()
# Debian 12's rosbag/bag.h includes <pluginlib/class_loader.hpp>, which Debian ships from ROS 2's
# pluginlib in ROS 2's nested layout (/usr/include/pluginlib/pluginlib/...), with its own includes
# nested likewise.
foreach(nested pluginlib/class_loader.hpp:pluginlib class_loader/class_loader.hpp:class_loader
               rcutils/allocator.h:rcutils rcpputils/env.hpp:rcpputils
               ament_index_cpp/get_resource.hpp:ament_index_cpp)
  string(REPLACE ":" ";" parts ${nested})
  list(GET parts 0 header)
  list(GET parts 1 suffix)
  find_path(TRAILSCOPE_ROS_NESTED_${suffix} ${header} PATH_SUFFIXES ${suffix})
  if(TRAILSCOPE_ROS_NESTED_${suffix})
    list(APPEND TRAILSCOPE_ROS_INCLUDE_DIRS "${TRAILSCOPE_ROS_NESTED_${suffix}}")
  else()
    list(APPEND missing ${header})
  endif()
endforeach()
if(missing)
  message(STATUS "ROS parts not built: missing ${missing} (Debian 12: the ROS packages of the "
                 "Makefile's DEBS)")
  return()
endif()
list(REMOVE_DUPLICATES TRAILSCOPE_ROS_INCLUDE_DIRS)
message(STATUS "ROS parts: bag input, sink_rosbag, trailscope_ros")

add_library(trailscope_ros_deps INTERFACE)
target_include_directories(trailscope_ros_deps SYSTEM INTERFACE ${TRAILSCOPE_ROS_INCLUDE_DIRS})
target_link_libraries(trailscope_ros_deps INTERFACE ${TRAILSCOPE_ROS_LIBRARIES} Boost::system
                      Boost::filesystem)

# Message conversions and the bag reader (static, so the programs linking it need nothing of ours at
# run time beyond libtrailscope_core).
add_library(trailscope_ros_io STATIC
  src/bag_file_check.cpp
  src/bag_sequence.cpp
  src/camera_info.cpp
  src/image_message.cpp
  src/result_messages.cpp)
target_include_directories(trailscope_ros_io PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(trailscope_ros_io PUBLIC trailscope_core trailscope_ros_deps opencv_imgcodecs
                      opencv_imgproc)

# sink_rosbag: libtrailscope_sink_rosbag.so, loaded like any plugin (graph files, `trailscope run --bag`).
trailscope_add_plugin(sink_rosbag SOURCES src/sink_rosbag.cpp LIBRARIES trailscope_ros_io)

# `trailscope run --input flight.bag`: the command line (cli/) links trailscope_ros_io and registers
# the bag reader.

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/ros ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()

# trailscope_ros, laid out as a ROS package in <build>/ros_package/trailscope so that roslaunch
# finds it (ROS_PACKAGE_PATH=<build>/ros_package), with the launch file of the paper's pipeline.
set(TRAILSCOPE_ROS_PACKAGE_DIR "${PROJECT_BINARY_DIR}/ros_package/trailscope")
configure_file(package.xml.in "${TRAILSCOPE_ROS_PACKAGE_DIR}/package.xml" @ONLY)
configure_file(launch/paper.launch.in "${TRAILSCOPE_ROS_PACKAGE_DIR}/launch/paper.launch" @ONLY)
add_executable(trailscope_ros src/trailscope_ros_main.cpp src/topic_input.cpp)
target_link_libraries(trailscope_ros PRIVATE trailscope_ros_io)
add_dependencies(trailscope_ros trailscope_plugins)
set_target_properties(trailscope_ros PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${TRAILSCOPE_ROS_PACKAGE_DIR}")
install(TARGETS trailscope_ros RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
