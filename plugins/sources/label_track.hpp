#pragma once
// A per-frame label track for a video: CSV `frame,label` (header required), one row per frame or per change —
// a row holds until the next one. `gestureflow synth --video` writes `<video>.labels.csv` beside the video.
#include <map>
#include <optional>
#include <string>

namespace gf {

class LabelTrack {
 public:
  /// Throws std::runtime_error naming the file and line.
  static LabelTrack load(const std::string& path);
  std::optional<std::string> at(long long frame) const;
  bool empty() const { return rows_.empty(); }

 private:
  std::map<long long, std::string> rows_;
};

}  // namespace gf
