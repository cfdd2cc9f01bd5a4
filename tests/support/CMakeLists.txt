# Shared test helpers: a portable seeded generator, cameras K[R|t], the
# paper's two scenes and random rigs, the Oxford Model House loader and the
# independent oracles (the multi-start Levenberg-Marquardt minimiser, and
# the two-view epipolar-pencil search).  None of the oracle
# code calls optri: it is what the library is checked against.
add_library(optri_test_support STATIC
  random.cpp
  camera.cpp
  scenes.cpp
  house.cpp
  lm_oracle.cpp
  pencil_oracle.cpp)
target_include_directories(optri_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The paper's scenes: one definition, in the Python package's experiments.
target_compile_definitions(optri_test_support PRIVATE
  OPTRI_SCENES_FILE="${PROJECT_SOURCE_DIR}/bindings/python/src/optri/experiments/scenes.txt")
set_target_properties(optri_test_support PROPERTIES
  CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(optri_test_support PRIVATE -Wall -Wextra)
# optri::optri is for optri_calls.h (the Eigen <-> C array glue the tests
# use) and Check for check_util.h; the oracle sources use neither.
target_link_libraries(optri_test_support PUBLIC Eigen3::Eigen optri::optri PkgConfig::CHECK)

# Under OPTRI_SANITIZE the oracle is not what is being checked, and
# instrumenting its Eigen templates makes it some fifty times slower; it is
# built without the sanitizers (it still links into sanitized executables,
# and the library under test stays instrumented).
# Eigen decides per translation unit whether malloc is aligned enough, and
# says no under __SANITIZE_ADDRESS__: the uninstrumented oracle and the
# instrumented tests would then disagree about how Eigen frees what it
# allocates (ASan: "attempting free on address which was not malloc()-ed",
# when the linker keeps one TU's allocate and the other's destructor).
# One answer for every TU that links the support library.
if(OPTRI_SANITIZE)
  target_compile_definitions(optri_test_support PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=0)
  get_target_property(_support_opts optri_test_support COMPILE_OPTIONS)
  if(_support_opts)
    list(FILTER _support_opts EXCLUDE REGEX "^-f(no-)?sanitize")
    set_target_properties(optri_test_support PROPERTIES COMPILE_OPTIONS "${_support_opts}")
  endif()
endif()
