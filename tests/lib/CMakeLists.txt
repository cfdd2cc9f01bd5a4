# Check unit tests of the C core: one executable and one CTest test per
# *_test.c / *_test.cpp file in this folder, named after the file; one
# file per lib/src source file, plus the suites that cut across them
# (global_minimum, statistics, invariance, house, bad_input, edge_geometry).
# Each may use Eigen, OpenCV and tests/support as independent oracles.
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
file(GLOB _optri_lib_tests CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*_test.c ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(_src IN LISTS _optri_lib_tests)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  # optri::internal: the library's objects with lib/src on the include path,
  # so that the test of each source file can call its internal functions
  # (a shared liboptri exports only the public API).
  target_link_libraries(${_name} PRIVATE optri::internal PkgConfig::CHECK Eigen3::Eigen
                        ${OpenCV_LIBS})
  if(TARGET optri_test_support)
    target_link_libraries(${_name} PRIVATE optri_test_support)
  endif()
  target_compile_definitions(${_name} PRIVATE OPTRI_HOUSE_DIR="${OPTRI_HOUSE_DIR}")
  add_test(NAME lib.${_name} COMMAND ${_name})
  # CK_FORK=no: one process, so ASan sees everything and failures are fast.
  set_tests_properties(lib.${_name} PROPERTIES ENVIRONMENT "CK_FORK=no" TIMEOUT 600)
endforeach()
