# ground_ransac: the algorithm core (framework-free, src/ and include/) and its node adapter
# (node.cpp, the plugin .so).
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search filters sample_consensus segmentation)

add_library(trailscope_ground_ransac_core STATIC
    src/geometry.cpp
    src/keyframe_cloud.cpp
    src/keyframe_accumulator.cpp
    src/voxel_grid.cpp
    src/neighbour_grid.cpp
    src/obstacle_mask.cpp
    src/local_ground.cpp
    src/ground_segmenter.cpp   # the only PCL translation unit
    src/ground_ransac.cpp
    src/revision_schedule.cpp)
target_include_directories(trailscope_ground_ransac_core PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(trailscope_ground_ransac_core
    PUBLIC trailscope_types Eigen3::Eigen opencv_core opencv_imgproc
    PRIVATE pcl_common pcl_kdtree pcl_search pcl_filters pcl_sample_consensus pcl_segmentation
            FLANN::FLANN)
# PCL's headers (and flags) stay private to the library: no public header includes PCL.
target_include_directories(trailscope_ground_ransac_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(trailscope_ground_ransac_core PRIVATE ${PCL_DEFINITIONS})
# The neighbour search's inner loops take square roots of squared distances (never negative):
# without errno semantics std::sqrt is one instruction and those loops vectorise. No other effect
# on the results.
set_source_files_properties(src/neighbour_grid.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins/ground_ransac ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
if(TRAILSCOPE_BUILD_BENCHMARKS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/benchmarks/ground_ransac
                   ${CMAKE_CURRENT_BINARY_DIR}/benchmarks)
endif()

# The node adapter: libtrailscope_ground_ransac.so.
trailscope_add_plugin(ground_ransac SOURCES node.cpp LIBRARIES trailscope_ground_ransac_core)
