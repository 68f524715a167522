# One gtest file per unit of trailscope_eval, all in one executable to keep link time low.
add_executable(trailscope_eval_tests
  statistics_test.cpp
  principal_axis_test.cpp
  trail_success_test.cpp
  baseline_region_test.cpp
  trail_success_summary_test.cpp
  trail_success_evaluator_test.cpp
  pose_association_test.cpp
  umeyama_alignment_test.cpp
  absolute_trajectory_error_test.cpp
  relative_pose_error_test.cpp
  tracking_loss_test.cpp
  mask_resize_test.cpp
  mask_metrics_test.cpp
  depth_error_test.cpp
  ground_error_test.cpp
  validator_metrics_test.cpp
  run_masks_test.cpp
  run_outputs_test.cpp
  report_table_test.cpp
  csv_table_writer_test.cpp
  json_table_writer_test.cpp
  markdown_table_writer_test.cpp
  plot_canvas_test.cpp
  bar_chart_test.cpp
  trajectory_plot_test.cpp
  timing_plot_test.cpp
)
target_link_libraries(trailscope_eval_tests PRIVATE trailscope_eval trailscope_test_common
  opencv_imgcodecs yaml-cpp)
gtest_discover_tests(trailscope_eval_tests DISCOVERY_TIMEOUT 60)

# The evaluation driver (`trailscope eval`): eval-file validation and an end-to-end evaluation that
# runs the real `trailscope` binary and plugins on two tiny rendered sequences.
add_executable(trailscope_eval_driver_tests
  eval_file_test.cpp
  evaluation_end_to_end_test.cpp
  slurm_options_test.cpp
  slurm_batch_test.cpp
  task_executor_test.cpp
  run_completeness_test.cpp
)
target_link_libraries(trailscope_eval_driver_tests PRIVATE trailscope_eval_driver trailscope_eval
  trailscope_sim trailscope_test_common opencv_imgcodecs yaml-cpp)
# The executors' tests run their subprocess helper directly.
target_include_directories(trailscope_eval_driver_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/eval/src)
# The command line (cli/) is added after this folder; add_dependencies resolves it at generation.
add_dependencies(trailscope_eval_driver_tests trailscope)
gtest_discover_tests(trailscope_eval_driver_tests DISCOVERY_TIMEOUT 60)

# `trailscope eval --executor slurm` on a real one-node Slurm cluster started by the test
# (local_slurm_cluster.h; Debian's slurmctld, slurmd, munge: `make deps-slurm`). It skips without
# root or Slurm, unless TRAILSCOPE_REQUIRE_SLURM=1 (.ci/run). About a minute here; label "slurm".
add_executable(trailscope_eval_slurm_tests
  local_slurm_cluster.cpp
  evaluation_slurm_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/eval/src/subprocess.cpp
)
target_include_directories(trailscope_eval_slurm_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/eval/src)
target_link_libraries(trailscope_eval_slurm_tests PRIVATE trailscope_test_common yaml-cpp)
add_dependencies(trailscope_eval_slurm_tests trailscope)
gtest_discover_tests(trailscope_eval_slurm_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS slurm TIMEOUT 600)
