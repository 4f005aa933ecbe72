# The SIMD level of the build (as GROMACS's GMX_SIMD): the pair kernel is written once
# against xsimd's batch<double>, whose width follows the instruction set the compiler is
# told it may use. The scalar kernel is always built beside it (tests compare the two).
#
#   STAPLES_SIMD=AUTO    this machine's own level (-march=native): the default
#   STAPLES_SIMD=AVX512  x86-64-v4 (AVX-512 F/BW/CD/DQ/VL), 8 doubles per vector
#   STAPLES_SIMD=AVX2    x86-64-v3 (AVX2, FMA), 4 doubles: runs on any x86 of the last decade
#   STAPLES_SIMD=SSE2    baseline x86-64, 2 doubles
#   STAPLES_SIMD=NONE    no vector kernel: the portable scalar path only
#
# A binary built with AUTO or AVX512 stops with SIGILL on a CPU without those
# instructions; build cluster binaries with the lowest level of the nodes.
set(STAPLES_SIMD AUTO CACHE STRING "SIMD level of the pair kernel: AUTO, AVX512, AVX2, SSE2 or NONE")
set_property(CACHE STAPLES_SIMD PROPERTY STRINGS AUTO AVX512 AVX2 SSE2 NONE)
string(TOUPPER "${STAPLES_SIMD}" _simd)

include(CheckCXXCompilerFlag)
set(STAPLES_ARCH_FLAGS "")
if(_simd STREQUAL "AUTO")
  check_cxx_compiler_flag(-march=native STAPLES_HAS_MARCH_NATIVE)
  if(STAPLES_HAS_MARCH_NATIVE)
    set(STAPLES_ARCH_FLAGS -march=native)
  endif()
elseif(_simd STREQUAL "AVX512")
  set(STAPLES_ARCH_FLAGS -march=x86-64-v4)
elseif(_simd STREQUAL "AVX2")
  set(STAPLES_ARCH_FLAGS -march=x86-64-v3)
elseif(NOT _simd STREQUAL "SSE2" AND NOT _simd STREQUAL "NONE")
  message(FATAL_ERROR "STAPLES_SIMD=${STAPLES_SIMD}: expected AUTO, AVX512, AVX2, SSE2 or NONE")
endif()

set(STAPLES_USE_XSIMD OFF)
if(NOT _simd STREQUAL "NONE")
  find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp)
  if(XSIMD_INCLUDE_DIR)
    set(STAPLES_USE_XSIMD ON)
  elseif(_simd STREQUAL "AUTO")
    message(WARNING "xsimd not found (Debian: libxsimd-dev): building the scalar pair kernel only")
  else()
    message(FATAL_ERROR "STAPLES_SIMD=${STAPLES_SIMD} needs xsimd (Debian: libxsimd-dev)")
  endif()
endif()

# The whole project is built for one instruction set, so that no inline function is
# compiled for two. -fno-math-errno lets sqrt be one instruction and the loops around it
# vectorise; -fno-trapping-math lets the compiler evaluate both sides of a select. Neither
# reorders arithmetic (no -ffast-math). -ffp-contract=off: GCC would otherwise fuse a*b+c
# into an FMA wherever the target has one (in C++ even in ISO mode), differently in the
# scalar and the vector kernel and differently per SIMD level; off, every build computes
# the IEEE double results the source spells out, and the two kernels agree bit for bit.
add_compile_options(${STAPLES_ARCH_FLAGS} -fno-math-errno -fno-trapping-math -ffp-contract=off)
message(STATUS "Staples SIMD: ${_simd} (flags: ${STAPLES_ARCH_FLAGS}; xsimd: ${STAPLES_USE_XSIMD})")
