#include "gf/diagnostics.hpp"

#include <algorithm>
#include <map>

namespace gf {

std::string SourceLoc::str() const {
  if (!text.empty()) return text;
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(col);
}

void Diagnostics::sort() {
  std::map<std::string, std::size_t> file_order;
  for (auto& d : items_) file_order.emplace(d.loc.file, file_order.size());
  std::stable_sort(items_.begin(), items_.end(), [&](const Diagnostic& a, const Diagnostic& b) {
    auto fa = file_order[a.loc.file], fb = file_order[b.loc.file];
    if (fa != fb) return fa < fb;
    if (a.loc.line != b.loc.line) return a.loc.line < b.loc.line;
    return a.loc.col < b.loc.col;
  });
}

std::string Diagnostics::str() const {
  std::string s;
  for (auto& d : items_) s += d.str() + "\n";
  return s;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      auto ca = static_cast<char>(std::tolower(static_cast<unsigned char>(a[i - 1])));
      auto cb = static_cast<char>(std::tolower(static_cast<unsigned char>(b[j - 1])));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca == cb ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::size_t best = std::string::npos;
  const std::string* pick = nullptr;
  for (auto& c : candidates) {
    std::size_t d = edit_distance(word, c);
    if (d < best) {
      best = d;
      pick = &c;
    }
  }
  if (!pick) return {};
  // A prefix ("sleep" for "sleep_ms") is a likely slip too.
  if (best > 0 && word.size() >= 3)
    for (auto& c : candidates)
      if (c.rfind(word, 0) == 0 || word.rfind(c, 0) == 0) return "; did you mean '" + c + "'?";
  std::size_t limit = std::max<std::size_t>(2, std::max(word.size(), pick->size()) / 3);
  if (best > limit) return {};
  return "; did you mean '" + *pick + "'?";
}

}  // namespace gf

namespace gf {
std::string hint_or_list(const std::string& word, const std::vector<std::string>& candidates) {
  std::string h = did_you_mean(word, candidates);
  if (!h.empty() || candidates.empty() || candidates.size() > 12) return h;
  std::string list;
  for (auto& c : candidates) list += (list.empty() ? "'" : ", '") + c + "'";
  return "; expected " + std::string(candidates.size() == 1 ? "" : "one of ") + list;
}
}  // namespace gf
