#pragma once
/// @file version.hpp
/// Core version and the build id that a plugin must match to be loaded.
#include <opencv2/core/version.hpp>

#define GF_CORE_VERSION "0.1.0"

#define GF_STR_(x) #x
#define GF_STR(x) GF_STR_(x)

#if defined(__clang__)
#define GF_COMPILER_ID "clang-" GF_STR(__clang_major__)
#elif defined(__GNUC__)
#define GF_COMPILER_ID "gcc-" GF_STR(__GNUC__)
#else
#define GF_COMPILER_ID "unknown"
#endif

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define GF_CXXABI_ID "cxx11abi-" GF_STR(_GLIBCXX_USE_CXX11_ABI)
#else
#define GF_CXXABI_ID "cxx11abi-na"
#endif

/// Everything that must agree between core and a plugin for C++ objects to cross the boundary:
/// compiler family and major version, libstdc++ string ABI, OpenCV version, core version.
#define GF_BUILD_ID GF_COMPILER_ID " " GF_CXXABI_ID " opencv-" CV_VERSION " core-" GF_CORE_VERSION

namespace gf {
/// The build id core was compiled with (compare with a plugin's GF_BUILD_ID).
__attribute__((visibility("default"))) const char* core_build_id();
}  // namespace gf
