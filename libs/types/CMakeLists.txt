# trailscope_types: the house vocabulary (issue 15 item 1). Header-only, Eigen and OpenCV only, no
# framework: the algorithm cores return these types and the SDK's packets embed them. Cores may
# include trailscope/types/, never the SDK.
add_library(trailscope_types INTERFACE)
add_library(trailscope::types ALIAS trailscope_types)
set_target_properties(trailscope_types PROPERTIES EXPORT_NAME types)
target_include_directories(trailscope_types INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(trailscope_types INTERFACE cxx_std_17)
target_link_libraries(trailscope_types INTERFACE Eigen3::Eigen opencv_core)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/libs/types ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
