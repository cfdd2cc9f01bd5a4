# Tests.  Each area has its own folder and CMakeLists.txt:
#   support/  shared test helpers (random cameras, the Model House loader,
#             the Eigen Levenberg-Marquardt oracle)
#   lib/      Check unit tests of the C core
#   cli/      end-to-end tests of service/optri
#   opencv/   tests of the OpenCV drop-in against real OpenCV
#   optrid/   unit, memq:// and end-to-end (udpm:// in a network namespace) tests of optrid
#   python/   pytest suite for the Python package (driven by `make test`)
#   bench/    benchmarks: built, never run by CTest
#   install/  installs the project and builds consumers against it
#   embedded/ the core cross-built for a Cortex-M4F and run under QEMU (lib/README.md)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Real data that no one here wrote, kept in the tree (see its NOTES.md and
# SOURCE.md) so that a clone needs nothing beside it.
set(OPTRI_HOUSE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data/oxford-house"
    CACHE PATH "Oxford VGG Model House data")

foreach(_area support lib cli opencv optrid bench install embedded)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_area}/CMakeLists.txt)
    add_subdirectory(${_area})
  endif()
endforeach()
