# The C99 core.  No dependency beyond libm, no allocation, no globals.
#
# Self-contained, so that it can be embedded alone -- add_subdirectory(lib)
# from another project, or configured by itself (cmake -S lib) -- and needs
# nothing of the rest of the repository.  Targets:
#   optri::optri     the library: only the functions of include/optri/*.h
#                    are visible (the sources are compiled with hidden
#                    visibility, the public declarations carry OPTRI_API)
#   optri::internal  the same objects with src/ on the include path, for the
#                    tests of internal functions (tests/lib); never
#                    installed, and built only when something links it
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.18)
  project(optri_core LANGUAGES C)
endif()
include(GNUInstallDirs)

# One version, the header's (also the Python package's, pyproject.toml).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/optri/optri.h _optri_ver
     REGEX "^#define OPTRI_VERSION_(MAJOR|MINOR|PATCH) ")
string(REGEX REPLACE ".*MAJOR ([0-9]+).*MINOR ([0-9]+).*PATCH ([0-9]+).*" "\\1.\\2.\\3"
       OPTRI_VERSION "${_optri_ver}")
string(REGEX REPLACE "\\..*" "" OPTRI_VERSION_MAJOR "${OPTRI_VERSION}")

# The capacity of a rig, fixed at build time and written into the installed
# optri/config.h, so that no consumer can disagree with the library about
# the size of its structs.
set(OPTRI_MAX_VIEWS 16 CACHE STRING "Most cameras one rig holds (2 .. 32)")
if(NOT OPTRI_MAX_VIEWS MATCHES "^[0-9]+$" OR OPTRI_MAX_VIEWS LESS 2 OR OPTRI_MAX_VIEWS GREATER 32)
  message(FATAL_ERROR "OPTRI_MAX_VIEWS must be a whole number from 2 to 32, not '${OPTRI_MAX_VIEWS}'")
endif()
configure_file(include/optri/config.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/optri/config.h @ONLY)

# One file per job (see the README's "Layout"); internal headers stay in src/.
add_library(optri_objects OBJECT
  src/status.c
  src/svd.c
  src/geometry.c
  src/options.c
  src/support.c
  src/rig.c
  src/rig_fundamental.c
  src/correct2.c
  src/correct3.c
  src/reconstruct.c
  src/point_lm.c
  src/certify.c
  src/correctN.c
  src/optimalN.c
  src/covariance.c
  src/point_status.c
  src/result.c
  src/triangulate.c
  src/robust.c
  src/batch.c)
# Position-independent objects serve a shared liboptri; bare metal (the
# Cortex-M toolchain file, cmake/arm-none-eabi-cortex-m4f.cmake) links
# statically, where -fPIC would only add a GOT to every access.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(_optri_pic OFF)
else()
  set(_optri_pic ON)
endif()
set_target_properties(optri_objects PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  POSITION_INDEPENDENT_CODE ${_optri_pic}
  C_VISIBILITY_PRESET hidden)
target_include_directories(optri_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_include_directories(optri_objects PRIVATE src)
# Warnings are errors in the core: it is small enough to keep clean.
# Not -Wpedantic: ISO C before C23 calls passing `double A[3][4]` to a
# `const double A[3][4]` parameter a qualifier mismatch, and the fixed-size,
# const-correct signatures are worth more than that warning.
target_compile_options(optri_objects PRIVATE -Wall -Wextra -Wshadow
  -Wstrict-prototypes -Wmissing-prototypes -Werror)

add_library(optri $<TARGET_OBJECTS:optri_objects>)
add_library(optri::optri ALIAS optri)
set_target_properties(optri PROPERTIES
  LINKER_LANGUAGE C
  VERSION ${OPTRI_VERSION} SOVERSION ${OPTRI_VERSION_MAJOR}
  EXPORT_NAME optri)
target_include_directories(optri PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

add_library(optri_internal STATIC EXCLUDE_FROM_ALL $<TARGET_OBJECTS:optri_objects>)
add_library(optri::internal ALIAS optri_internal)
set_target_properties(optri_internal PROPERTIES LINKER_LANGUAGE C)
target_include_directories(optri_internal PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include
  ${CMAKE_CURRENT_SOURCE_DIR}/src)

# Threads serve only the batch entry point (optri_options_t.n_threads); a
# bare-metal build turns them off and keeps a pure C99 + libm library.
option(OPTRI_WITH_THREADS "Let batch calls use POSIX threads" ON)
if(OPTRI_WITH_THREADS)
  find_package(Threads REQUIRED)
  target_compile_definitions(optri_objects PRIVATE OPTRI_WITH_THREADS _POSIX_C_SOURCE=200809L)
  target_link_libraries(optri PUBLIC Threads::Threads)
  target_link_libraries(optri_internal PUBLIC Threads::Threads)
endif()
find_library(OPTRI_LIBM m)
if(OPTRI_LIBM)
  # By name, not by the path found: the exported optriTargets.cmake must not
  # pin the build machine's libm location.
  target_link_libraries(optri PUBLIC m)
  target_link_libraries(optri_internal PUBLIC m)
endif()

# ---- install: headers, target, optriConfig.cmake, optri.pc ---------------
include(CMakePackageConfigHelpers)
set(OPTRI_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/optri CACHE INTERNAL "")
install(TARGETS optri EXPORT optriTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/optri DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/optri/config.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/optri)
install(EXPORT optriTargets NAMESPACE optri:: DESTINATION ${OPTRI_CMAKE_DIR})
configure_package_config_file(cmake/optriConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/optriConfig.cmake
  INSTALL_DESTINATION ${OPTRI_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/optriConfigVersion.cmake
  VERSION ${OPTRI_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/optriConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/optriConfigVersion.cmake
        DESTINATION ${OPTRI_CMAKE_DIR})
# optri.pc finds its prefix relative to itself (${pcfiledir}), so that the
# install tree may be moved: `cmake --install --prefix`, DESTDIR, a package.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(OPTRI_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(OPTRI_PC_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}")
  set(OPTRI_PC_INCLUDEDIR "${CMAKE_INSTALL_FULL_INCLUDEDIR}")
else()
  file(RELATIVE_PATH _optri_pc_up "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
  string(REGEX REPLACE "/$" "" _optri_pc_up "${_optri_pc_up}")
  set(OPTRI_PC_PREFIX "\${pcfiledir}/${_optri_pc_up}")
  set(OPTRI_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  set(OPTRI_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
# A static liboptri needs -lm on the consumer's link line even without
# --static; a shared one carries it as a dependency of its own.
get_target_property(_optri_type optri TYPE)
set(OPTRI_PC_LIBS "-loptri")
set(OPTRI_PC_LIBS_PRIVATE "")
if(OPTRI_LIBM)
  if(_optri_type STREQUAL "STATIC_LIBRARY")
    string(APPEND OPTRI_PC_LIBS " -lm")
  else()
    set(OPTRI_PC_LIBS_PRIVATE "-lm")
  endif()
endif()
configure_file(cmake/optri.pc.in ${CMAKE_CURRENT_BINARY_DIR}/optri.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/optri.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
