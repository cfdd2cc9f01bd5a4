# A user of the installed optri: nothing from the source or build tree.
cmake_minimum_required(VERSION 3.18)
project(optri_consumer LANGUAGES C)

# The version file must refuse an incompatible request (SameMinorVersion)...
find_package(optri 99.0 CONFIG QUIET)
if(optri_FOUND)
  message(FATAL_ERROR "find_package(optri 99.0) accepted version ${optri_VERSION}")
endif()
# Refused because it saw our package and its version, not because it found
# nothing at all.
if(NOT EXPECTED_VERSION IN_LIST optri_CONSIDERED_VERSIONS)
  message(FATAL_ERROR "find_package(optri 99.0) considered '${optri_CONSIDERED_VERSIONS}'"
          " in '${optri_CONSIDERED_CONFIGS}', not version ${EXPECTED_VERSION}")
endif()
unset(optri_DIR CACHE)

# ...and the plain request must find the scratch install, at its version.
find_package(optri CONFIG REQUIRED)
get_filename_component(_found "${optri_DIR}" REALPATH)
get_filename_component(_want "${EXPECTED_PREFIX}" REALPATH)
string(FIND "${_found}" "${_want}/" _at)
if(NOT _at EQUAL 0)
  message(FATAL_ERROR "optri_DIR is ${optri_DIR}, not inside ${EXPECTED_PREFIX}")
endif()
if(NOT optri_VERSION STREQUAL EXPECTED_VERSION)
  message(FATAL_ERROR "optri_VERSION is ${optri_VERSION}, want ${EXPECTED_VERSION}")
endif()

add_executable(triangulate_exact_point triangulate_exact_point.c)
target_link_libraries(triangulate_exact_point PRIVATE optri::optri)
set_target_properties(triangulate_exact_point PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF)
target_compile_options(triangulate_exact_point PRIVATE -Wall -Wextra -Wpedantic -Werror)

# ---- the OpenCV component (optri::opencv) ---------------------------------
# Switched on by install_check.cmake when the install tree has
# optriOpenCVTargets.cmake: opencv_consumer.cpp triangulates the same exact
# point through the drop-in and returns non-zero when the result is off.
if(OPTRI_CONSUMER_OPENCV)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/opencv_consumer.cpp)
    message(FATAL_ERROR "the OpenCV component is installed, but "
            "tests/install/consumer/opencv_consumer.cpp, which checks it, is missing")
  endif()
  enable_language(CXX)
  find_package(optri CONFIG REQUIRED COMPONENTS opencv)
  if(NOT TARGET optri::opencv)
    message(FATAL_ERROR "find_package(optri COMPONENTS opencv) did not define optri::opencv")
  endif()
  add_executable(opencv_consumer opencv_consumer.cpp)
  target_link_libraries(opencv_consumer PRIVATE optri::opencv)
  set_target_properties(opencv_consumer PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_compile_options(opencv_consumer PRIVATE -Wall -Wextra -Werror)
endif()
