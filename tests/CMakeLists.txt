# Framework tests; each component's own tests are added by that component's CMakeLists.txt.
add_subdirectory(framework)
# Whole-graph integration tests against trailsim ground truth.
add_subdirectory(integration)
