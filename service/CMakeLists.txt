# Programs built on optri's public API (lib/include/optri).
#   optri/  the `optri` command-line tool: `optri triangulate ...` reads point
#           tracks, writes a CSV of 3-D points (see `optri --help`)
#   optrid/ the LCM daemon (OPTRI_BUILD_DAEMON): keypoint triplets in, 3-D points out
#   replay/ optri-replay: track files -> keypoint_triplets_t -> optrid -> points (PLY, CSV)
#   demo/   house_demo.sh: optimal vs linear on the Oxford Model House
#           (the top-level Makefile runs it as `make demo`)
#
# The executable's target is optri_cli because the library target is
# already called optri; the file it builds and installs is `optri`.
add_executable(optri_cli
  optri/main.c
  optri/cli_args.c
  optri/camera_file.c
  optri/record_reader.c
  optri/track_stream.c
  optri/csv_writer.c
  optri/progress.c)
set_target_properties(optri_cli PROPERTIES
  OUTPUT_NAME optri
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  # Found next to the library when installed, if it is built shared.
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# C99 plus POSIX.1-2008: isatty, fileno, fstat, clock_gettime.  getopt_long
# is declared by glibc's <getopt.h> regardless.
target_compile_definitions(optri_cli PRIVATE _POSIX_C_SOURCE=200809L)
target_compile_options(optri_cli PRIVATE -Wall -Wextra -Wpedantic -Wshadow
  -Wstrict-prototypes -Wmissing-prototypes -Werror)
target_link_libraries(optri_cli PRIVATE optri::optri)
install(TARGETS optri_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---- optrid: the LCM daemon ----------------------------------------------
# optrid_core holds everything but main(): the unit tests, the memq:// tests
# and the fuzz target link it and drive the handler or the loop directly.
#   wire         bounded reading of LCM input (no allocation before checks)
#   calibration  FileStorage files and rig_calibration_t -> rigs, one rule set
#   undistort    cv::undistortPoints to convergence, checked
#   rig_cache    one core rig per (rig, camera triple), LRU
#   handler      bytes in -> one answer out (no LCM calls)
#   workers      bounded queue, worker threads, chunks of a message
#   status       counters -> daemon_status_t
#   loop         the receiving thread: poll, calibration updates, status
#   options      the command line
#   numbers      the number parsers of the command lines (optri-replay too)
if(OPTRI_BUILD_DAEMON)
  find_package(OpenCV REQUIRED COMPONENTS core calib3d)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GLIB REQUIRED IMPORTED_TARGET glib-2.0)
  find_package(Threads REQUIRED)
  add_library(optrid_core STATIC
    optrid/wire.cpp
    optrid/calibration.cpp
    optrid/undistort.cpp
    optrid/rig_cache.cpp
    optrid/handler.cpp
    optrid/workers.cpp
    optrid/status.cpp
    optrid/receive_socket.cpp
    optrid/priority.cpp
    optrid/log_reader.cpp
    optrid/fleet.cpp
    optrid/loop.cpp
    optrid/options.cpp
    optrid/numbers.cpp)
  set_target_properties(optrid_core PROPERTIES
    CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_include_directories(optrid_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/optrid)
  target_compile_options(optrid_core PRIVATE -Wall -Wextra -Wshadow -Werror)
  target_link_libraries(optrid_core PUBLIC optri::optri optri::lcmtypes opencv_core
    opencv_calib3d PkgConfig::GLIB Threads::Threads)
  # The C++ types' headers: wire.cpp takes the fingerprints from their public
  # getHash() (it decodes nothing with them; see wire.hpp).
  target_link_libraries(optrid_core PRIVATE optri_lcmtypes_cpp)

  add_executable(optrid optrid/main.cpp)
  set_target_properties(optrid PROPERTIES
    CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
    INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  target_compile_options(optrid PRIVATE -Wall -Wextra -Wshadow -Werror)
  target_link_libraries(optrid PRIVATE optrid_core)
  install(TARGETS optrid RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---- optri-replay: track files -> optrid -> points -----------------------
# Reads the CLI's track format with the CLI's own record reader (the same
# source file, so one grammar), publishes keypoint_triplets_t, collects the
# answers (read with optrid's bounded reader), writes PLY / CSV.
if(OPTRI_BUILD_DAEMON)
  add_executable(optri_replay
    replay/main.cpp
    replay/tracks.cpp
    replay/answers.cpp
    optri/record_reader.c)
  set_target_properties(optri_replay PROPERTIES
    OUTPUT_NAME optri-replay
    CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  target_include_directories(optri_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/optri)
  target_compile_definitions(optri_replay PRIVATE _POSIX_C_SOURCE=200809L)
  target_compile_options(optri_replay PRIVATE -Wall -Wextra -Wshadow -Werror)
  target_link_libraries(optri_replay PRIVATE optrid_core)
  install(TARGETS optri_replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
