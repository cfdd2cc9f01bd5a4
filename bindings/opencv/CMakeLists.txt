# optri::opencv -- the OpenCV drop-in layer: optri::triangulatePoints and
# optri::correctMatches with the contracts of their cv:: namesakes.
# A thin C++ adapter over optri::optri; it holds no mathematics of its own.
#
# Users get it with
#   find_package(optri REQUIRED COMPONENTS opencv)
#   target_link_libraries(app PRIVATE optri::opencv)
find_package(OpenCV REQUIRED COMPONENTS core calib3d)

add_library(optri_opencv
  src/arrays.cpp
  src/options.cpp
  src/triangulate.cpp
  src/correct_matches.cpp)
add_library(optri::opencv ALIAS optri_opencv)
set_target_properties(optri_opencv PROPERTIES
  CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  OUTPUT_NAME optri_opencv
  EXPORT_NAME opencv)
target_include_directories(optri_opencv PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(optri_opencv PRIVATE src)
# The public header includes <opencv2/core.hpp> and <optri/optri.h>, so both
# are part of the interface.  OpenCV's imported targets carry their include
# directories; calib3d is only needed by the tests, core by the layer.
target_link_libraries(optri_opencv PUBLIC optri::optri opencv_core)
# The layer is small enough to keep warning-free, like the core.
target_compile_options(optri_opencv PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)

install(TARGETS optri_opencv EXPORT optriOpenCVTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/optri DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT optriOpenCVTargets NAMESPACE optri:: DESTINATION ${OPTRI_CMAKE_DIR})
