# Tests of optrid, the LCM daemon (service/optrid).
#
#   *_test.cpp   Check unit tests, one executable and one CTest test each
#                (optrid.<name>): the wire reader, the calibration file and
#                messages, the handler (every message status, distortion
#                against OpenCV, points against the core's batch call), the
#                whole loop over LCM's memq:// provider
#   e2e.py       end-to-end: real optrid processes over udpm:// inside a
#                private network namespace, with publishers and subscribers
#                written with PyPI `lcm` and the `optri` Python package as the
#                oracle (optrid.e2e.<case>; needs root and the test venv)
#   fuzz/        the libFuzzer target (built only with OPTRI_FUZZ=ON and clang)
if(NOT TARGET optrid_core)
  message(STATUS "tests/optrid: optrid is not built (OPTRI_BUILD_DAEMON=OFF); no optrid tests")
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core calib3d)

add_library(optrid_test_messages STATIC messages.cpp)
set_target_properties(optrid_test_messages PROPERTIES
  CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_include_directories(optrid_test_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(optrid_test_messages PUBLIC optri_lcmtypes_cpp optri_test_support
  Eigen3::Eigen opencv_core opencv_calib3d)

if(OPTRI_FUZZ)
  # A fuzzing tree builds only the fuzz target (see fuzz/CMakeLists.txt).
  add_subdirectory(fuzz)
  return()
endif()

file(GLOB _optrid_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(_src IN LISTS _optrid_tests)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(optrid_${_name} ${_src})
  set_target_properties(optrid_${_name} PROPERTIES
    CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(optrid_${_name} PRIVATE -Wall -Wextra)
  target_link_libraries(optrid_${_name} PRIVATE optrid_core optrid_test_messages
    PkgConfig::CHECK)
  target_compile_definitions(optrid_${_name} PRIVATE
    OPTRID_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work/${_name}"
    OPTRID_HOUSE_RIG="${PROJECT_SOURCE_DIR}/service/demo/house_rig.yaml")
  add_test(NAME optrid.${_name} COMMAND optrid_${_name})
  # CK_FORK=no: one process, so ASan sees everything and failures are fast.
  set_tests_properties(optrid.${_name} PROPERTIES ENVIRONMENT "CK_FORK=no" TIMEOUT 600
    LABELS optrid)
endforeach()

# ---- end-to-end: real processes over udpm:// in a private netns ----------
# The Python of the test venv (numpy, opencv-python-headless, lcm, optri);
# `make test` passes -DOPTRI_TEST_PYTHON=build/venv/bin/python and builds the
# venv before ctest.  Without it, the first python3 on PATH is used, and the
# tests fail with a message naming what is missing.
set(OPTRI_TEST_PYTHON "" CACHE FILEPATH
    "Python with numpy, cv2, lcm and optri for the optrid end-to-end tests")
if(OPTRI_TEST_PYTHON)
  set(_e2e_python ${OPTRI_TEST_PYTHON})
else()
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(_e2e_python ${Python3_EXECUTABLE})
endif()
find_program(OPTRI_LCM_LOGGER lcm-logger REQUIRED)
find_program(OPTRI_LCM_LOGPLAYER lcm-logplayer REQUIRED)

set(_e2e_cases load load_stock_buffer bursts kernel_drops malformed calibration two_daemons
  overlapping_daemons many_channels signals logs log_safety damaged_logs replay
  startup)
foreach(_case IN LISTS _e2e_cases)
  add_test(NAME optrid.e2e.${_case}
    COMMAND ${_e2e_python} ${CMAKE_CURRENT_SOURCE_DIR}/e2e.py ${_case}
            --optrid $<TARGET_FILE:optrid>
            --types ${OPTRI_LCMTYPES_PYTHON_DIR}
            --work ${CMAKE_CURRENT_BINARY_DIR}/work/e2e_${_case}
            --replay $<TARGET_FILE:optri_replay>
            --lcm-logger ${OPTRI_LCM_LOGGER} --lcm-logplayer ${OPTRI_LCM_LOGPLAYER})
  set_tests_properties(optrid.e2e.${_case} PROPERTIES TIMEOUT 600 LABELS "optrid;e2e")
endforeach()

# The daemon half of `make demo`, in both of its modes, on a short run.
find_program(OPTRID_SH sh REQUIRED)
foreach(_mode netns file)
  add_test(NAME optrid.demo_${_mode}
    COMMAND ${OPTRID_SH} ${CMAKE_CURRENT_SOURCE_DIR}/demo_test.sh ${_mode} ${PROJECT_BINARY_DIR}
            ${OPTRI_HOUSE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/demo_${_mode})
  set_tests_properties(optrid.demo_${_mode} PROPERTIES TIMEOUT 300 LABELS "optrid;e2e")
endforeach()
