#include "test_env.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "gf/plugin.hpp"

namespace gf::test {

void load_plugins() {
  static bool done = [] {
    auto r = load_plugins(Registry::global(), {GF_PLUGIN_DIR, GF_TEST_PLUGIN_DIR});
    for (auto& e : r.errors) ADD_FAILURE() << e;
    return true;
  }();
  (void)done;
}

GraphConfig config(const std::string& yaml) {
  load_plugins();
  Diagnostics d;
  GraphConfig cfg = parse_graph_string(yaml, "test.yaml", d);
  if (d.empty()) validate_graph(cfg, Registry::global(), d);
  EXPECT_TRUE(d.empty()) << d.str();
  return cfg;
}

std::unique_ptr<Graph> graph(const std::string& yaml) {
  GraphConfig cfg = config(yaml);
  Diagnostics d;
  auto g = Graph::create(cfg, Registry::global(), d);
  EXPECT_TRUE(g) << d.str();
  return g;
}

int shell(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace gf::test
