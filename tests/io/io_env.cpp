#include "io_env.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

namespace fs = std::filesystem;

namespace gf::test {

TempDir::TempDir(const std::string& tag) {
  path = fs::temp_directory_path() / ("gf_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(path);
  fs::create_directories(path);
}
TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path, ec);
}

RunResult run_yaml(const std::string& yaml, GraphStats* stats,
                   const std::vector<std::pair<std::string, std::function<void(const Packet&)>>>& observers) {
  GraphConfig cfg = config(yaml);
  Diagnostics d;
  auto g = Graph::create(cfg, Registry::global(), d);
  if (!g) {
    RunResult r;
    r.ok = false;
    r.stop_reason = d.str();
    return r;
  }
  for (auto& [s, fn] : observers) EXPECT_TRUE(g->observe(s, fn)) << s;
  RunResult r = g->run();
  if (stats) *stats = g->stats();
  return r;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string shared_data() {
  if (const char* e = std::getenv("GESTUREFLOW_DATA"))
    if (fs::is_directory(e)) return e;
  fs::path p = fs::path(GF_SOURCE_DIR) / ".." / "shared" / "data";
  return fs::is_directory(p) ? fs::canonical(p).string() : std::string();
}

}  // namespace gf::test
