# End-to-end tests of the optri command-line tool (service/optri).
#
# cli_test.sh holds one case per behaviour; each runs the real binary on
# files it builds: a noise-free synthetic scene from scene.awk (exact 3-D
# points and their projections: the oracle), edge-case inputs, bad camera
# files, and the Oxford Model House tracks (${OPTRI_HOUSE_DIR}).  Each case is
# one CTest test, cli.<case>, with its own scratch directory.
if(NOT TARGET optri_cli)
  message(STATUS "tests/cli: the optri CLI is not built (OPTRI_BUILD_SERVICE=OFF); no cli tests")
  return()
endif()

find_program(OPTRI_SH sh REQUIRED)
# script(1) gives the CLI a pseudo-terminal, to see the progress bar.
find_program(OPTRI_SCRIPT script)

set(_cli_cases
  header_names_six_columns_then_two_per_view
  noise_free_tracks_recover_X_to_nine_digits
  noise_free_tracks_report_ok
  point_behind_a_camera_reports_behind_camera
  numbers_are_printed_with_17_significant_digits
  bad_lines_get_bad_input_rows_in_place
  comments_and_blank_lines_are_skipped
  commas_and_white_space_separate_alike
  stdin_and_file_give_identical_output
  output_option_writes_the_file
  thread_count_does_not_change_the_output
  rows_follow_input_order_across_chunks
  long_lines_do_not_break_the_reader
  err_px2_is_the_distance_to_the_corrected_points
  corrected_points_are_projections_of_X
  optimal_error_is_not_above_linear_on_house_tracks
  house_demo_prints_the_comparison_table
  missing_camera_file_exits_2_naming_it
  unparsable_camera_file_exits_2_naming_it
  rank_deficient_camera_exits_2_naming_it
  coincident_camera_centres_exit_2
  usage_errors_exit_2_with_the_usage
  help_prints_the_usage_with_defaults
  n_view_noise_free_tracks_recover_X_and_are_ok
  missing_views_are_nan_or_star_pairs_and_left_out
  lone_nan_and_single_views_are_bad_input
  covariance_columns_are_the_kcr_bound
  robust_leaves_out_the_wrong_view_and_names_it
  sigma_outside_its_range_is_a_usage_error_and_zero_estimates
  track_in_two_views_of_one_centre_has_nan_covariance
  angle_column_and_min_angle_flag
  house_every_observed_view_optimal_not_above_linear
  missing_points_file_exits_2_naming_it
  write_error_exits_1
  progress_stays_silent_when_stderr_is_not_a_terminal)
if(OPTRI_SCRIPT)
  list(APPEND _cli_cases progress_bar_is_drawn_on_a_terminal)
else()
  message(STATUS "tests/cli: script(1) not found; the progress bar's terminal case is not built")
endif()

foreach(_case IN LISTS _cli_cases)
  add_test(NAME cli.${_case}
    COMMAND ${OPTRI_SH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${_case}
            $<TARGET_FILE:optri_cli> ${OPTRI_HOUSE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/work/${_case} ${CMAKE_CURRENT_SOURCE_DIR}
            ${PROJECT_SOURCE_DIR}/service/demo/house_demo.sh)
  set_tests_properties(cli.${_case} PROPERTIES TIMEOUT 300 LABELS cli)
  if(OPTRI_SCRIPT)
    set_tests_properties(cli.${_case} PROPERTIES ENVIRONMENT "SCRIPT=${OPTRI_SCRIPT}")
  endif()
endforeach()
