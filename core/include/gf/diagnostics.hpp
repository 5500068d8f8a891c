#pragma once
/// @file diagnostics.hpp
/// Errors with a source location, collected rather than thrown, so validation reports all of them at once.
#include <string>
#include <vector>

#include "gf/types.hpp"

namespace gf {

/// A place in a pipeline file (1-based line and column), or a command-line item (line 0).
struct SourceLoc {
  SourceLoc() = default;
  SourceLoc(std::string f, int l, int c, std::string t = {})
      : file(std::move(f)), line(l), col(c), text(std::move(t)) {}
  std::string file;
  int line = 0;
  int col = 0;
  std::string text;  ///< when set, printed instead of file:line:col (command-line items)
  GF_API std::string str() const;  ///< "file:line:col" or "file"
};

struct Diagnostic {
  SourceLoc loc;
  std::string message;
  std::string str() const { return loc.str() + ": " + message; }
};

class GF_API Diagnostics {
 public:
  void error(SourceLoc loc, std::string message) { items_.push_back({std::move(loc), std::move(message)}); }
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  /// Stable order: by file (in order of first appearance), line, column.
  void sort();
  std::string str() const;  ///< one line per error

 private:
  std::vector<Diagnostic> items_;
};

/// Levenshtein distance, for did-you-mean hints.
GF_API std::size_t edit_distance(const std::string& a, const std::string& b);
/// "; did you mean 'x'?" for the closest candidate within a sensible distance, else "".
GF_API std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

/// did_you_mean(), or when nothing is close, "; expected one of 'a', 'b'" (for short lists).
GF_API std::string hint_or_list(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace gf
