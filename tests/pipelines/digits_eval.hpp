#pragma once
// Runs a shipped pipeline file on the sign-language digits in ../shared (its results writers removed) and scores
// one gesture stream against the frames' labels. Rejections count as errors.
#include <string>
#include <vector>

namespace gf::test {
struct Figures {
  double accuracy = 0, rejected = 0;
  std::size_t n = 0;
};
/// `file` relative to pipelines/; `sets` are --set overrides; the dataset path is set to ../shared's copy.
Figures figures_on_digits(const std::string& file, const std::string& gesture_stream,
                          const std::vector<std::string>& sets = {});
}  // namespace gf::test
