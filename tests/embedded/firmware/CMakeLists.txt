# The Cortex-M4F firmware of the embedded checks, a project of its own,
# configured with lib/cmake/arm-none-eabi-cortex-m4f.cmake by
# tests/embedded/CMakeLists.txt (once for each OPTRI_MAX_VIEWS of the
# budget table).  It adds lib/ alone, as a firmware tree would.
#   optri_m4_check.elf  check.c: the checks, for QEMU's mps2-an386
#   optri_m4_min.elf    min.c: one rig, one point; its size is the flash figure
cmake_minimum_required(VERSION 3.18)
project(optri_m4 C)

set(OPTRI_M4_CASES_DIR "" CACHE PATH "Folder of m4_cases.h (written by make_cases on the host)")
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../../lib ${CMAKE_BINARY_DIR}/lib)

# GCC's call graph with each frame's size (a .ci file beside each object):
# run_m4_check.py adds the frames up along it (stack_graph.py), the static
# bound beside the depth the run paints.
target_compile_options(optri_objects PRIVATE -fcallgraph-info=su)

set(_ld ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
foreach(_fw check min)
  add_executable(optri_m4_${_fw} ${_fw}.c startup.c)
  set_target_properties(optri_m4_${_fw} PROPERTIES SUFFIX .elf C_STANDARD 99 LINK_DEPENDS ${_ld})
  target_compile_options(optri_m4_${_fw} PRIVATE -Wall -Wextra -Werror)
  target_include_directories(optri_m4_${_fw} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # libm by name: the toolchain file finds no host library.
  target_link_libraries(optri_m4_${_fw} PRIVATE optri::optri m)
  target_link_options(optri_m4_${_fw} PRIVATE -nostartfiles -T${_ld})
endforeach()
# The checks print through semihosting (newlib's rdimon); the minimal
# program links no I/O at all.
target_include_directories(optri_m4_check PRIVATE ${OPTRI_M4_CASES_DIR})
target_link_options(optri_m4_check PRIVATE --specs=rdimon.specs)
target_link_options(optri_m4_min PRIVATE --specs=nosys.specs)
