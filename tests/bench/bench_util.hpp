#pragma once
// Shared by the benchmarks: `--quick` (the short run CI does) and medians over repetitions.
#include <algorithm>
#include <cstring>
#include <vector>

namespace gf::bench {

/// Removes `--quick` from the arguments (the rest go to Google Benchmark); true when it was there.
inline bool take_quick(int argc, char** argv, std::vector<char*>& rest) {
  bool quick = false;
  rest = {argv[0]};
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else
      rest.push_back(argv[i]);
  return quick;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace gf::bench
