# libFuzzer harnesses (issue 18 item 7), built with TRAILSCOPE_FUZZ=ON in the clang ASan+UBSan
# tree. Each reads one input format; the seeds are in corpus/<harness>/, the inputs of every
# finding fixed so far in regressions/<harness>/ (run as the ctest tests fuzz_regressions/<harness>,
# label `sanitize`). scripts/sanitize.sh runs each harness for a bounded time from its corpus.
set(fuzz_harnesses graph_loader camera_reader eval_file sequence_reader)
# The code under fuzzing carries libFuzzer's coverage instrumentation (the harnesses add the
# driver itself with -fsanitize=fuzzer).
foreach(lib trailscope_core trailscope_records trailscope_eval trailscope_eval_driver trailscope_sim)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
add_executable(fuzz_graph_loader graph_loader_fuzz.cpp)
target_link_libraries(fuzz_graph_loader PRIVATE trailscope_core)
add_executable(fuzz_camera_reader camera_reader_fuzz.cpp)
target_link_libraries(fuzz_camera_reader PRIVATE trailscope_core)
add_executable(fuzz_eval_file eval_file_fuzz.cpp)
target_link_libraries(fuzz_eval_file PRIVATE trailscope_eval_driver)
add_executable(fuzz_sequence_reader sequence_reader_fuzz.cpp)
target_link_libraries(fuzz_sequence_reader PRIVATE trailscope_sim)
set(fuzz_targets "")
foreach(h ${fuzz_harnesses})
  target_compile_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${h} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
  list(APPEND fuzz_targets fuzz_${h})
  # Every input that once crashed the harness, run once each (libFuzzer runs files given to it).
  file(GLOB regressions "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${h}/*")
  if(regressions)
    add_test(NAME fuzz_regressions/${h} COMMAND fuzz_${h} ${regressions})
    set_tests_properties(fuzz_regressions/${h} PROPERTIES LABELS sanitize
                         ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endif()
endforeach()
add_custom_target(fuzzers DEPENDS ${fuzz_targets})
