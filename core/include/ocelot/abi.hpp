#pragma once
// The ABI tag: what must match between the core and a plugin for objects to be
// shared safely: toolkit version, compiler, C++ library, Eigen version and the
// flags that change Eigen's memory layout. Expanded in the plugin's own
// translation unit, so it records how the plugin was compiled.
#include <Eigen/Core>

#include "ocelot/version.hpp"

#define OCELOT_ABI_STR2(x) #x
#define OCELOT_ABI_STR(x) OCELOT_ABI_STR2(x)

#if defined(__clang__)
#define OCELOT_ABI_COMPILER "clang-" OCELOT_ABI_STR(__clang_major__)
#elif defined(__GNUC__)
#define OCELOT_ABI_COMPILER "gcc-" OCELOT_ABI_STR(__GNUC__)
#else
#define OCELOT_ABI_COMPILER "unknown"
#endif

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define OCELOT_ABI_STDLIB "libstdc++cxx11abi" OCELOT_ABI_STR(_GLIBCXX_USE_CXX11_ABI)
#else
#define OCELOT_ABI_STDLIB "stdlib"
#endif

#if defined(EIGEN_DONT_ALIGN) || defined(EIGEN_DONT_ALIGN_STATICALLY)
#define OCELOT_ABI_EIGEN_ALIGN "noalign"
#else
#define OCELOT_ABI_EIGEN_ALIGN "align" OCELOT_ABI_STR(EIGEN_MAX_STATIC_ALIGN_BYTES)
#endif

#define OCELOT_ABI_TAG                                                          \
  "ocelot-" OCELOT_VERSION_STRING ";" OCELOT_ABI_COMPILER ";" OCELOT_ABI_STDLIB \
  ";eigen-" OCELOT_ABI_STR(EIGEN_WORLD_VERSION) "." OCELOT_ABI_STR(             \
      EIGEN_MAJOR_VERSION) "." OCELOT_ABI_STR(EIGEN_MINOR_VERSION) ";" OCELOT_ABI_EIGEN_ALIGN
