#pragma once
#include <filesystem>
#include <string>

#include "test_env.hpp"

namespace gf::test {
/// A fresh folder under the system temp dir, removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag);
  ~TempDir();
  std::string str(const std::string& rel = "") const { return (path / rel).string(); }
};
/// Runs a pipeline given as YAML text; returns the result and fills `stats`.
RunResult run_yaml(const std::string& yaml, GraphStats* stats = nullptr,
                   const std::vector<std::pair<std::string, std::function<void(const Packet&)>>>& observers = {});
/// Writes `bytes` to `path`.
void write_bytes(const std::string& path, const std::string& bytes);
/// The shared real-data folder, or empty when it is absent (CI has it; a user's clone does not).
std::string shared_data();
}  // namespace gf::test
