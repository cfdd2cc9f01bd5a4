# CMake toolchain file: lib/ for a Cortex-M4F, bare metal, with Debian's
# gcc-arm-none-eabi and libnewlib-arm-none-eabi (lib/README.md, "Embedded").
#
#   cmake -S lib -B build-m4 -DCMAKE_TOOLCHAIN_FILE=lib/cmake/arm-none-eabi-cortex-m4f.cmake \
#         -DOPTRI_MAX_VIEWS=3 -DOPTRI_WITH_THREADS=OFF
#
# Hard-float ABI on the single-precision FPU: optri computes in double, which
# the M4F's FPU does not have, so every double operation is a libgcc call
# (__aeabi_dmul, ...); the README says what that costs.  The core keeps
# -Wall -Wextra -Werror here as on the host.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_RANLIB arm-none-eabi-ranlib)
set(CMAKE_SIZE arm-none-eabi-size)

# A test program cannot run here, and one that links needs a startup file
# and a memory map; a static library is what CMake's compiler check builds.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(OPTRI_M4_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
# Each function and object in its own section, so that the linker drops
# what a firmware does not call (--gc-sections).
set(CMAKE_C_FLAGS_INIT "${OPTRI_M4_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${OPTRI_M4_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_ASM_FLAGS_INIT "${OPTRI_M4_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${OPTRI_M4_FLAGS} -Wl,--gc-sections")
# Size first, as firmware is built; the README's numbers are of -Os.
set(CMAKE_C_FLAGS_MINSIZEREL_INIT "-Os -DNDEBUG")
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "Build type")
endif()

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
