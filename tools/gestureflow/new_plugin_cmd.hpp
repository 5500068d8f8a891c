#pragma once
#include <CLI/CLI.hpp>

namespace gf::cli {
/// Adds `gestureflow new-plugin NAME` (a plugin folder that builds against the installed SDK and passes its own
/// test); returns a function that runs it (exit code) once parsed.
std::function<int()> add_new_plugin_command(CLI::App& app);
/// The files of a scaffold, path (relative to the plugin folder) -> text. Exposed for tests.
std::vector<std::pair<std::string, std::string>> scaffold_files(const std::string& name, const std::string& type);
}  // namespace gf::cli
