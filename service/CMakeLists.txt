# Programs built on optri's public API (lib/include/optri).
#   optri/  the `optri` command-line tool: `optri triangulate ...` reads point
#           tracks, writes a CSV of 3-D points (see `optri --help`)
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
