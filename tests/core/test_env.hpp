#pragma once
#include <string>

#include "gf/graph.hpp"

namespace gf::test {
/// Loads the basic plugin and the test-only node types into the global registry (once per process).
void load_plugins();
/// Parses and validates `yaml`; fails the test with the errors if invalid.
GraphConfig config(const std::string& yaml);
/// Builds a graph from `yaml` (asserting that it is valid).
std::unique_ptr<Graph> graph(const std::string& yaml);
/// Runs `cmd` through the shell; returns the exit code, output in `out`.
int shell(const std::string& cmd, std::string& out);
std::string read_file(const std::string& path);
}  // namespace gf::test
