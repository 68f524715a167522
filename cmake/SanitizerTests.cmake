# The tests a sanitizer tree runs (issue 18 item 7), each test executable as one ctest test
# (label `sanitize` for ASan+UBSan, `tsan` for TSan) so a tree builds only what these name:
#   cmake --build build-asan --target sanitize_tests && ctest --test-dir build-asan -L sanitize
# The framework's and the cores' unit tests; left out, with the reason:
#   reliability_test, cli_test: they run the command line in children and check deaths by signal
#     and the crash report, which ASan's own fatal-signal handling replaces;
#   sequence-scale tests (real videos, shared data sets, whole flights, KITTI-size images): minutes
#     each under ASan, and their code paths are the ones the unit tests run on small inputs;
#   the eval tool's tests: not a core (its file reader is fuzzed, tests/fuzz).
# Each entry: executable|gtest filter ("*" for all).
set(trailscope_sanitize_tests
  "back_edge_test|*" "camera_test|*" "graph_validation_test|*" "loader_test|*" "replay_test|*"
  "realtime_test|*" "bad_input_test|*" "option_binder_test|*" "png_decoder_test|*"
  "trail_wedge_test|*"
  "depth_lsd_lie_test|*" "depth_lsd_image_pyramid_test|*" "depth_lsd_direct_alignment_test|*"
  "depth_lsd_depth_map_test|*" "depth_lsd_pose_graph_test|*" "depth_lsd_evaluation_test|*"
  "depth_lsd_mapping_thread_test|*" "depth_lsd_trailsim_test|*"
  "depth_lsd_robustness_test|*" "depth_lsd_edge_test|*"
  "sfm_feature_tracker_test|*" "sfm_triangulation_test|*" "sfm_relative_pose_test|*"
  "sfm_absolute_pose_test|*" "sfm_bundle_adjustment_test|*" "sfm_sim3_alignment_test|*"
  "sfm_sparse_sfm_test|-SparseSfm.TwoInstancesInterleavedEqualAlone" "sfm_edge_test|*"
  "ground_ransac_geometry_test|*" "ground_ransac_voxel_grid_test|*"
  "ground_ransac_neighbour_grid_test|*" "ground_ransac_keyframe_cloud_test|*"
  "ground_ransac_keyframe_accumulator_test|*" "ground_ransac_ground_segmenter_test|*"
  "ground_ransac_obstacle_mask_test|*" "ground_ransac_ground_ransac_test|*" "ground_ransac_edge_test|*"
  "detector_swarm_map_ops_test|*" "detector_swarm_conspicuity_test|*"
  "detector_swarm_appearance_test|*" "detector_swarm_agents_test|*"
  "detector_swarm_neural_field_test|*" "detector_swarm_motion_compensation_test|*"
  "detector_swarm_trail_hypothesis_test|*" "detector_swarm_obstacle_aid_test|*"
  "detector_swarm_detector_test|*" "detector_swarm_edge_test|*"
  "detector_brightband_test|*" "validator_test|*" "validator_edge_test|*" "depth_oracle_test|*"
  "depth_oracle_edge_test|*" "controller_trail_test|*"
  "trailsim_live_test|*" "trailsim_scenario_params_test|*" "trailsim_sequence_io_test|*"
  "trailsim_edge_test|*")
# TSan: the realtime scheduler (a thread per node), replay, depth_lsd's mapping thread.
set(trailscope_tsan_tests "realtime_test|*" "replay_test|*" "depth_lsd_mapping_thread_test|*")

if(TRAILSCOPE_SANITIZE STREQUAL "address")
  set(label sanitize)
  set(entries ${trailscope_sanitize_tests})
  # leak detection on; a report fails the test (UBSan already stops at the first finding).
  set(env "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=0"
          "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
elseif(TRAILSCOPE_SANITIZE STREQUAL "thread")
  set(label tsan)
  set(entries ${trailscope_tsan_tests})
  set(env "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1")
else()
  return()
endif()
set(targets "")
foreach(entry ${entries})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 exe)
  list(GET parts 1 filter)
  if(NOT TARGET ${exe})
    message(FATAL_ERROR "cmake/SanitizerTests.cmake names '${exe}', which is not a target")
  endif()
  get_target_property(dir ${exe} BINARY_DIR)
  add_test(NAME ${label}/${exe} COMMAND ${exe} --gtest_filter=${filter} --gtest_brief=1
           WORKING_DIRECTORY ${dir})
  set_tests_properties(${label}/${exe} PROPERTIES LABELS ${label} ENVIRONMENT "${env}" TIMEOUT 900)
  list(APPEND targets ${exe})
endforeach()
add_custom_target(${label}_tests DEPENDS ${targets})
