#pragma once
/// @file label_track.hpp
/// A per-frame label track for a recording (video, bag): CSV `frame,label` (header required), one row per frame or
/// per change — a row holds until the next one; an empty label means unlabeled. `gestureflow synth --video` writes
/// `<video>.labels.csv` beside the video.
#include <map>
#include <optional>
#include <string>

#include "gf/types.hpp"

namespace gf {

class GF_API LabelTrack {
 public:
  /// Throws std::runtime_error naming the file and line.
  static LabelTrack load(const std::string& path);
  std::optional<std::string> at(long long frame) const;
  bool empty() const { return rows_.empty(); }

 private:
  std::map<long long, std::string> rows_;
};

}  // namespace gf
