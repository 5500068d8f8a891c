#pragma once
/// @file version.hpp
/// Core version and the build id that a plugin must match to be loaded.
#include <opencv2/core/version.hpp>
#include <string>
#include <version>  // _LIBCPP_VERSION / __GLIBCXX__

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

#if defined(_LIBCPP_VERSION)
#define GF_STDLIB_ID "stdlib-libc++"
#elif defined(__GLIBCXX__)
#define GF_STDLIB_ID "stdlib-libstdc++"
#else
#define GF_STDLIB_ID "stdlib-unknown"
#endif

/// What a plugin was built with, as space-separated key-value words. The loader compares the words that decide
/// whether C++ objects can cross the boundary: the C++ standard library (`stdlib-`), its string ABI (`cxx11abi-`)
/// and OpenCV's major.minor (`opencv-`, the cv::Mat layout); the plugin ABI version is checked on its own
/// (GF_PLUGIN_ABI_VERSION). The compiler (`compiler-`) and core version (`core-`) are recorded for messages only,
/// so a plugin built with clang against a g++-built core loads when the rest agrees.
#define GF_BUILD_ID                                                                                          \
  GF_STDLIB_ID " " GF_CXXABI_ID " opencv-" GF_STR(CV_VERSION_MAJOR) "." GF_STR(CV_VERSION_MINOR) " compiler-" \
      GF_COMPILER_ID " core-" GF_CORE_VERSION

namespace gf {
/// The build id core was compiled with (compare with a plugin's GF_BUILD_ID).
__attribute__((visibility("default"))) const char* core_build_id();
/// Empty when a plugin built as `plugin_id` can share C++ objects with a core built as `core_id`; else every word
/// that differs, e.g. "C++ standard library: plugin libc++, core libstdc++; OpenCV: plugin 3.2, core 4.6".
__attribute__((visibility("default"))) std::string build_id_mismatch(const std::string& plugin_id, const std::string& core_id);
}  // namespace gf
