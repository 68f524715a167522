# depth_lsd: semi-dense direct monocular SLAM core (LSD-SLAM style). Framework-free: Eigen, OpenCV,
# Ceres. The plugin/node adapter is not part of this folder yet.
find_package(Ceres 2 REQUIRED)

add_library(trailscope_depth_lsd_core STATIC
  lie.cpp
  options.cpp
  image_pyramid.cpp
  depth_map.cpp
  tracking_reference.cpp
  direct_alignment.cpp
  pose_graph.cpp
  two_view_init.cpp
  lsd_slam.cpp
  evaluation.cpp)
target_include_directories(trailscope_depth_lsd_core PUBLIC ${PROJECT_SOURCE_DIR}/plugins)
target_link_libraries(trailscope_depth_lsd_core PUBLIC Eigen3::Eigen ${OpenCV_LIBS} PRIVATE Ceres::ceres)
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
