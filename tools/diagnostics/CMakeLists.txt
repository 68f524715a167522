# Developer diagnostics and long measurements: programs a developer runs by hand on sequences to see
# inside a core or to measure a change (docs/notes/ holds what they measured). Not tests, not
# installed; built with the tests because several share the tests' helpers (tests/common,
# tests/integration/integration_util.h, tests/tools/trailsim/benchmark_measures.h). Each file's
# header says how to run it; the binaries are in <build>/tools/diagnostics/.

# The long acceptance measurements of issues 4-7 (scripts/measure_integration.sh runs them).
add_executable(trailscope_integration_measure measure_integration.cpp)
target_link_libraries(trailscope_integration_measure PRIVATE trailscope_integration_util)
add_dependencies(trailscope_integration_measure trailscope_plugin_detector_swarm
                 trailscope_plugin_depth_oracle trailscope_plugin_ground_ransac
                 trailscope_plugin_validator trailscope_plugin_depth_lsd trailscope_plugin_depth_sfm
                 trailscope_plugin_detector_brightband)

# detector_swarm's core in-process on cached trailsim / photo sequences, per-frame maps (issue 4).
add_executable(trailscope_swarm_diag swarm_diag.cpp)
target_link_libraries(trailscope_swarm_diag PRIVATE trailscope_integration_util
                      trailscope_detector_swarm_core)

# ground_ransac's obstacle masks on a trailsim sequence with depth_oracle's core (issue 5).
add_executable(trailscope_ground_diagnose ground_diagnose.cpp)
target_link_libraries(trailscope_ground_diagnose PRIVATE trailscope_ground_ransac_core
                      trailscope_depth_oracle_core trailscope_sim trailscope_eval)

# The trail_wedge core on sequences (issue 14).
add_executable(trailscope_wedge_diag wedge_diag.cpp)
target_link_libraries(trailscope_wedge_diag PRIVATE trailscope_trail_wedge trailscope_eval
                      trailscope_sim opencv_imgcodecs)

# The validator's appearance check replayed on saved runs (`trailscope run --save-masks`), scored
# against the hit rule (issue 14).
add_executable(trailscope_validator_replay validator_replay.cpp)
target_link_libraries(trailscope_validator_replay PRIVATE trailscope_validator_core trailscope_eval
                      trailscope_sim trailscope_records trailscope_core opencv_imgcodecs)

# depth_lsd's depth maps on trailsim sequences: depth_lsd_diag gtpose|slam ...
add_executable(depth_lsd_diag depth_lsd_diag.cpp)
target_link_libraries(depth_lsd_diag PRIVATE trailscope_depth_lsd_core trailscope_eval trailscope_sim)

# depth_lsd and depth_sfm on TUM-layout recordings: depth_lsd_real_diag / sfm_real_diag DIR ...
add_executable(depth_lsd_real_diag depth_lsd_real_diag.cpp)
target_link_libraries(depth_lsd_real_diag PRIVATE trailscope_depth_lsd_core trailscope_eval
                      trailscope_core)
target_include_directories(depth_lsd_real_diag PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
add_executable(sfm_real_diag sfm_real_diag.cpp)
target_link_libraries(sfm_real_diag PRIVATE trailscope_sfm_core trailscope_eval trailscope_core
                      opencv_imgcodecs)
target_include_directories(sfm_real_diag PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)

# How hard a trailsim scenario is (fixed-region and brightest-band hit rates by eval's rule,
# negatives, litter's luma rule; tools/trailsim/README.md, "Scenarios").
add_executable(trailscope_scenario_stats scenario_stats.cpp)
target_include_directories(trailscope_scenario_stats PRIVATE ${PROJECT_SOURCE_DIR}/tests/tools/trailsim)
target_link_libraries(trailscope_scenario_stats PRIVATE trailscope_sim trailscope_eval
                      trailscope_detector_brightband_core opencv_imgcodecs)
