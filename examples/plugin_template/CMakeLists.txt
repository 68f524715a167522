# A third-party trailscope plugin, built out of tree against the installed SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<trailscope prefix> && cmake --build build
#   trailscope inspect brightest_column --plugin-path build
cmake_minimum_required(VERSION 3.20)
project(brightest_column_plugin LANGUAGES C CXX)
find_package(trailscope 0.1 REQUIRED)
trailscope_add_plugin(brightest_column SOURCES brightest_column.cpp)
