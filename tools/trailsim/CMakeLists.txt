# trailsim: procedural forest-trail world with full ground truth (issue 3). Framework-free; its
# sequence folders are laid out as libs/records says (trailscope/records/sequence_layout.h).
add_library(trailscope_sim STATIC
  src/scenarios.cpp
  src/pinhole_camera.cpp
  src/texture.cpp
  src/procedural_textures.cpp
  src/world.cpp
  src/flight.cpp
  src/renderer.cpp
  src/image_effects.cpp
  src/sequence_writer.cpp
  src/sequence_reader.cpp
  src/photo_sequence.cpp)
target_include_directories(trailscope_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trailscope_sim PUBLIC trailscope_types Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads
                      PRIVATE trailscope_records yaml-cpp)
set_target_properties(trailscope_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(trailscope_sim PRIVATE -fno-math-errno)

add_executable(trailscope-sim apps/trailscope_sim_main.cpp)
target_link_libraries(trailscope-sim PRIVATE trailscope_sim)
install(TARGETS trailscope-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/tools/trailsim ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
if(TRAILSCOPE_BUILD_BENCHMARKS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/benchmarks/trailsim ${CMAKE_CURRENT_BINARY_DIR}/benchmarks)
endif()
