#pragma once
/// @file files.hpp
/// Writing an artifact (a model file) so that a reader never sees half of it: a fresh temporary file beside the
/// target (created exclusively, so a planted `OUT.tmp` symlink is never followed), flushed, then renamed over it.
/// Shared by the trainers of every plugin.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace gf {

/// Writes `text` to `path` through a new temporary file in the same folder and a rename, creating the parent
/// folders. Refuses a target that exists and is not a regular file (a device, a FIFO, a folder). On any failure the
/// temporary file is removed and the target is left as it was. Throws std::runtime_error("PATH: cannot write[ WHAT]
/// (reason)").
inline void write_file_atomic(const std::string& path, const std::string& text, const std::string& what = {}) {
  namespace fs = std::filesystem;
  const std::string fail = path + ": cannot write" + (what.empty() ? "" : " " + what);
  std::error_code ec;
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  const auto st = fs::symlink_status(p, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_symlink(st))
    throw std::runtime_error(fail + " (it exists and is not a regular file)");
  if (fs::is_symlink(st) && fs::exists(p, ec) && !fs::is_regular_file(p, ec))
    throw std::runtime_error(fail + " (it points to something that is not a regular file)");
  std::string tmp = (p.has_parent_path() ? p.parent_path() / ("." + p.filename().string() + ".XXXXXX")
                                         : fs::path("." + p.filename().string() + ".XXXXXX"))
                        .string();
  const int fd = ::mkstemp(tmp.data());  // O_CREAT | O_EXCL, mode 0600: never an existing file or link
  if (fd < 0) throw std::runtime_error(fail + " (" + std::strerror(errno) + ")");
  auto give_up = [&](const std::string& why) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error(fail + " (" + why + ")");
  };
  for (std::size_t off = 0; off < text.size();) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      give_up(std::strerror(errno));
    }
    off += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) give_up(std::strerror(errno));
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);  // as an ordinary new file would be
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(fail + " (" + std::strerror(errno) + ")");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(fail + " (" + why + ")");
  }
}

}  // namespace gf
