# optri_bench: per-point times of optri against OpenCV 4.6 (issue 5).
# Built with the tests, deliberately NOT registered with CTest: speed is
# measured, not asserted.  `make bench` runs build/tests/bench/optri_bench.
if(NOT TARGET optri::opencv)
  message(STATUS "optri_bench: not built (needs optri::opencv, OPTRI_BUILD_OPENCV=OFF)")
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core calib3d)

add_executable(optri_bench
  main.cpp
  machine.cpp
  timing.cpp
  points.cpp
  report.cpp
  synthetic_bench.cpp
  nview_bench.cpp
  robust_bench.cpp
  house_bench.cpp)
set_target_properties(optri_bench PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF)
# tests/support: the seeded generator, the cameras and the Model House loader.
target_link_libraries(optri_bench PRIVATE optri::opencv optri::optri optri_test_support
  opencv_core opencv_calib3d)
# -O2 whatever the build type, so that a Debug tree does not slow the
# harness itself (the libraries keep the tree's flags; the program warns
# when those are unoptimised).  -O2 comes after the build type's -O0 on the
# command line, and the last -O wins.
target_compile_options(optri_bench PRIVATE -O2 -Wall -Wextra -Wpedantic -Wshadow)
target_compile_definitions(optri_bench PRIVATE
  OPTRI_HOUSE_DIR="${OPTRI_HOUSE_DIR}"
  OPTRI_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
if(OPTRI_SANITIZE)
  target_compile_definitions(optri_bench PRIVATE OPTRI_BENCH_SANITIZED)
endif()

# optrid_bench: optrid's throughput and latency against the raw batch call
# (issue 8); `make bench` runs it through optrid_bench.sh (a private network
# namespace as root, memq:// otherwise).  Not in a sanitizer tree: nothing
# runs it there, and make test's time is better spent on the tests.
if(TARGET optrid_core AND NOT OPTRI_SANITIZE)
  add_executable(optrid_bench optrid_bench.cpp machine.cpp)
  set_target_properties(optrid_bench PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
    CXX_EXTENSIONS OFF)
  target_link_libraries(optrid_bench PRIVATE optrid_core)
  target_compile_options(optrid_bench PRIVATE -O2 -Wall -Wextra)
endif()
