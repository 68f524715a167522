# trailscope_eval: the metric functions of `trailscope eval`, computed from a run's outputs, which
# it reads through the record formats (libs/records). Framework-free: records, OpenCV, Eigen,
# yaml-cpp.
add_library(trailscope_eval STATIC
  src/statistics.cpp
  src/principal_axis.cpp
  src/trail_success.cpp
  src/baseline_region.cpp
  src/trail_success_summary.cpp
  src/trail_success_evaluator.cpp
  src/pose_association.cpp
  src/umeyama_alignment.cpp
  src/absolute_trajectory_error.cpp
  src/relative_pose_error.cpp
  src/tracking_loss.cpp
  src/mask_resize.cpp
  src/mask_metrics.cpp
  src/depth_error.cpp
  src/ground_error.cpp
  src/validator_metrics.cpp
  src/run_masks.cpp
  src/run_outputs.cpp
  src/report_table.cpp
  src/csv_table_writer.cpp
  src/json_table_writer.cpp
  src/markdown_table_writer.cpp
  src/plot_canvas.cpp
  src/bar_chart.cpp
  src/trajectory_plot.cpp
  src/timing_plot.cpp
)
target_include_directories(trailscope_eval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(trailscope_eval PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(trailscope_eval
  PUBLIC trailscope_records trailscope_types opencv_core opencv_imgproc Eigen3::Eigen
  PRIVATE opencv_imgcodecs yaml-cpp)

# The evaluation driver (`trailscope eval`): eval files, runs as `trailscope run` subprocesses,
# the report. Separate from the metric library so the metrics stay free of trailsim.
add_library(trailscope_eval_driver STATIC
  src/slurm_options.cpp
  src/eval_file.cpp
  src/sequence_cache.cpp
  src/run_completeness.cpp
  src/subprocess.cpp
  src/task_executor.cpp
  src/local_executor.cpp
  src/slurm_batch.cpp
  src/slurm_executor.cpp
  src/evaluation_runner.cpp
  src/report.cpp
  src/eval_command.cpp
)
target_link_libraries(trailscope_eval_driver
  PUBLIC trailscope_eval
  PRIVATE trailscope_sim opencv_imgcodecs yaml-cpp Threads::Threads)
if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/tools/eval ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
if(TRAILSCOPE_BUILD_BENCHMARKS AND EXISTS "${PROJECT_SOURCE_DIR}/benchmarks/eval/CMakeLists.txt")
  add_subdirectory(${PROJECT_SOURCE_DIR}/benchmarks/eval ${CMAKE_CURRENT_BINARY_DIR}/benchmarks)
endif()
