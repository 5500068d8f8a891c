#pragma once
/// @file text.hpp
/// Small text helpers shared by plugins and the command (messages and reports read the same everywhere).
#include <cstdio>
#include <string>
#include <vector>

namespace gf {

/// "a, b, c" (or with another separator).
inline std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string r;
  for (auto& s : v) r += (r.empty() ? "" : sep) + s;
  return r;
}

/// A share as a percentage with one decimal: 0.9504 -> "95.0%".
inline std::string percent(double share) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100.0 * share);
  return b;
}

}  // namespace gf
