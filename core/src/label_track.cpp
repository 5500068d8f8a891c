#include "gf/label_track.hpp"

#include <fstream>
#include <stdexcept>

namespace gf {

LabelTrack LabelTrack::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open label track");
  LabelTrack t;
  std::string line;
  std::size_t lineno = 0;
  bool header = true;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      if (line.rfind("frame,", 0) != 0)
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected the header 'frame,label'");
      header = false;
      continue;
    }
    auto comma = line.find(',');
    if (comma == std::string::npos)
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected 'frame,label'");
    try {
      std::size_t used = 0;
      long long f = std::stoll(line.substr(0, comma), &used);
      if (used != comma || f < 0) throw std::invalid_argument("frame");
      t.rows_[f] = line.substr(comma + 1);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": frame '" + line.substr(0, comma) +
                               "' is not a whole number >= 0");
    }
  }
  return t;
}

std::optional<std::string> LabelTrack::at(long long frame) const {
  auto it = rows_.upper_bound(frame);
  if (it == rows_.begin()) return std::nullopt;
  --it;
  if (it->second.empty()) return std::nullopt;
  return it->second;
}

}  // namespace gf
