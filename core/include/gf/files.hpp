#pragma once
/// @file files.hpp
/// Writing an artifact (a model file) so that a reader never sees half of it: a temporary file beside the target,
/// flushed, then renamed over it. Shared by the trainers of every plugin.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace gf {

/// Writes `text` to `path` through `path.tmp` and a rename, creating the parent folders. Throws
/// std::runtime_error("PATH: cannot write[ WHAT][ (reason)]").
inline void write_file_atomic(const std::string& path, const std::string& text, const std::string& what = {}) {
  namespace fs = std::filesystem;
  const std::string fail = path + ": cannot write" + (what.empty() ? "" : " " + what);
  std::error_code ec;
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(fail);
    f << text;
    if (!f.flush()) throw std::runtime_error(fail);
  }
  fs::rename(tmp, p, ec);
  if (ec) throw std::runtime_error(fail + " (" + ec.message() + ")");
}

}  // namespace gf
