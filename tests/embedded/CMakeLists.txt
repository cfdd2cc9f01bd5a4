# The core on a Cortex-M4F, emulated (lib/README.md, "Embedded").
#
#   make_cases         host: the answers the emulated run is checked
#                      against (the independent oracle's global minimum,
#                      the host build's points) -> m4_cases.h
#   optri_m4_<V>       firmware/ cross-built with
#                      lib/cmake/arm-none-eabi-cortex-m4f.cmake for each
#                      OPTRI_MAX_VIEWS V of OPTRI_M4_VIEWS
#   embedded.cortex_m4 the test: run_m4_check.py runs each firmware under
#                      qemu-system-arm (mps2-an386, semihosting) and holds
#                      its stack depths to the budget table of lib/README.md
#
# Nothing is skipped: without arm-none-eabi-gcc the firmware is not built
# and the test fails saying so (`make deps` installs gcc-arm-none-eabi,
# libnewlib-arm-none-eabi and qemu-system-arm).
# Once, in the plain build: the sanitizers instrument the host, not the
# emulated firmware, and `make test` runs both trees.
if(OPTRI_SANITIZE)
  return()
endif()

add_executable(make_cases make_cases.cpp)
target_link_libraries(make_cases PRIVATE optri::optri optri_test_support)
set_target_properties(make_cases PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/m4_cases.h
  COMMAND make_cases ${CMAKE_CURRENT_BINARY_DIR}/m4_cases.h
  DEPENDS make_cases
  COMMENT "Host answers for the Cortex-M4 checks")
add_custom_target(m4_cases ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/m4_cases.h)

set(OPTRI_M4_VIEWS 3 4 8 16 CACHE STRING "OPTRI_MAX_VIEWS of the Cortex-M4 builds (the README's table)")
find_program(OPTRI_ARM_GCC arm-none-eabi-gcc)
if(OPTRI_ARM_GCC)
  include(ExternalProject)
  foreach(_v IN LISTS OPTRI_M4_VIEWS)
    ExternalProject_Add(optri_m4_${_v}
      SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/firmware
      BINARY_DIR ${CMAKE_CURRENT_BINARY_DIR}/m4-${_v}
      CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/lib/cmake/arm-none-eabi-cortex-m4f.cmake
                 -DCMAKE_BUILD_TYPE=MinSizeRel -DOPTRI_MAX_VIEWS=${_v} -DOPTRI_WITH_THREADS=OFF
                 -DOPTRI_M4_CASES_DIR=${CMAKE_CURRENT_BINARY_DIR}
      INSTALL_COMMAND ""
      # lib/ is not a dependency CMake can see from here: always let the
      # firmware's own make decide (a second or two when nothing changed).
      BUILD_ALWAYS ON
      DEPENDS m4_cases)
  endforeach()
endif()

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME embedded.cortex_m4
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/run_m4_check.py
          --build ${CMAKE_CURRENT_BINARY_DIR} --readme ${PROJECT_SOURCE_DIR}/lib/README.md
          --views ${OPTRI_M4_VIEWS})
set_tests_properties(embedded.cortex_m4 PROPERTIES TIMEOUT 300 LABELS "lib;embedded")
