# Sanitizer builds (issue 18 item 7). TRAILSCOPE_SANITIZE=address builds every target with ASan and
# UBSan, =thread with TSan; TRAILSCOPE_FUZZ adds the libFuzzer harnesses (tests/fuzz, clang only).
# .ci/run configures these trees with clang (scripts/sanitize.sh); the tests they run are listed in
# cmake/SanitizerTests.cmake.
set(TRAILSCOPE_SANITIZE "" CACHE STRING "Sanitize every target: address (ASan+UBSan), thread (TSan) or empty")
set_property(CACHE TRAILSCOPE_SANITIZE PROPERTY STRINGS "" address thread)
option(TRAILSCOPE_FUZZ "Build the libFuzzer harnesses (clang, with TRAILSCOPE_SANITIZE=address)" OFF)

if(TRAILSCOPE_SANITIZE STREQUAL "address")
  # Undefined behaviour stops the program (a test fails) instead of printing a line and going on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Eigen hands out 16-byte aligned memory from plain malloc on 64-bit glibc, but switches to its
  # own offset allocator ("handmade_aligned_malloc") when it sees __SANITIZE_ADDRESS__. Debian's
  # libopengv was built without ASan, so a matrix allocated on one side and freed on the other
  # (fivept_nister's solutions) met two allocators: "attempting free on address which was not
  # malloc()-ed". glibc's and ASan's malloc both return 16-byte aligned blocks, which is all Eigen
  # needs at the default alignment, so the sanitized build keeps the plain-malloc path, as the
  # library does.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
elseif(TRAILSCOPE_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT TRAILSCOPE_SANITIZE STREQUAL "")
  message(FATAL_ERROR "TRAILSCOPE_SANITIZE must be address, thread or empty, got '${TRAILSCOPE_SANITIZE}'")
endif()
if(TRAILSCOPE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT TRAILSCOPE_SANITIZE STREQUAL "address")
    message(FATAL_ERROR "TRAILSCOPE_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++) and TRAILSCOPE_SANITIZE=address")
  endif()
endif()
if(TRAILSCOPE_SANITIZE)
  # Test discovery runs each sanitized test executable when ctest starts rather than after each
  # link, so building a sanitizer tree runs none of them.
  set(CMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE PRE_TEST)
endif()
