add_executable(source_video_benchmark source_video_benchmark.cpp)
target_link_libraries(source_video_benchmark PRIVATE trailscope_core trailscope_sim trailscope_records opencv_imgcodecs
                      opencv_imgproc opencv_videoio benchmark::benchmark)

add_executable(sink_run_benchmark sink_run_benchmark.cpp)
target_link_libraries(sink_run_benchmark PRIVATE trailscope_core trailscope_testing trailscope_sim trailscope_records
                      opencv_imgcodecs opencv_imgproc benchmark::benchmark)
