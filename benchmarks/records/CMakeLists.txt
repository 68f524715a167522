# Google Benchmark binaries of trailscope_records (built only with TRAILSCOPE_BUILD_BENCHMARKS).
add_executable(frames_jsonl_benchmark frames_jsonl_benchmark.cpp)
target_link_libraries(frames_jsonl_benchmark PRIVATE trailscope_records benchmark::benchmark)
