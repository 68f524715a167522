# depth_lsd: semi-dense direct monocular SLAM core (LSD-SLAM style). Framework-free: Eigen, OpenCV,
# Ceres. The node adapter (node.cpp) builds the plugin at the end of this file.
find_package(Ceres 2 REQUIRED)

add_library(trailscope_depth_lsd_core STATIC
  src/lie.cpp
  src/options.cpp
  src/image_pyramid.cpp
  src/depth_map.cpp
  src/tracking_reference.cpp
  src/direct_alignment.cpp
  src/pose_graph.cpp
  src/two_view_init.cpp
  src/lsd_slam.cpp)
target_include_directories(trailscope_depth_lsd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trailscope_depth_lsd_core PUBLIC trailscope_types Eigen3::Eigen ${OpenCV_LIBS} PRIVATE Ceres::ceres)
target_include_directories(trailscope_depth_lsd_core PUBLIC ${OpenCV_INCLUDE_DIRS})
# The inner loops (tracking, stereo, regularisation) are written to vectorise: -O3,
# -fno-trapping-math so comparisons/selects can be if-converted, and -fno-math-errno so sqrt is an
# instruction rather than a call that may set errno (nothing here reads errno). Results are IEEE
# exact as written: no fast-math, no reassociation.
target_compile_options(trailscope_depth_lsd_core PRIVATE
  $<$<OR:$<CONFIG:Release>,$<CONFIG:RelWithDebInfo>>:-O3 -fno-trapping-math -fno-math-errno>)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins/depth_lsd ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
if(TRAILSCOPE_BUILD_BENCHMARKS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/benchmarks/depth_lsd ${CMAKE_CURRENT_BINARY_DIR}/benchmarks)
endif()

# The node adapter: libtrailscope_depth_lsd.so.
trailscope_add_plugin(depth_lsd SOURCES node.cpp LIBRARIES trailscope_depth_lsd_core)
