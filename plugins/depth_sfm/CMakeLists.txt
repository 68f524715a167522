# depth_sfm: sparse SfM depth source (OpenGV minimal solvers + Ceres bundle adjustment): the
# framework-free algorithm core, and below it the node adapter (node.cpp), libtrailscope_depth_sfm.so.
find_package(opengv REQUIRED)
find_package(Ceres 2.0 REQUIRED)

add_library(trailscope_sfm_core STATIC
    src/intrinsics.cpp
    src/sfm_options.cpp
    src/feature_tracker.cpp
    src/triangulation.cpp
    src/relative_pose.cpp
    src/absolute_pose.cpp
    src/bundle_adjustment.cpp
    src/sparse_sfm.cpp)
target_include_directories(trailscope_sfm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trailscope_sfm_core
    PUBLIC trailscope_types Eigen3::Eigen opencv_core opencv_imgproc opencv_video opencv_features2d
    PRIVATE opengv Ceres::ceres)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins/depth_sfm ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
if(TRAILSCOPE_BUILD_BENCHMARKS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/benchmarks/depth_sfm ${CMAKE_CURRENT_BINARY_DIR}/benchmarks)
endif()

# The node adapter: libtrailscope_depth_sfm.so.
trailscope_add_plugin(depth_sfm SOURCES node.cpp LIBRARIES trailscope_sfm_core)
