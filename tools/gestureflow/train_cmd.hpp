#pragma once
#include <functional>

#include <CLI/CLI.hpp>

namespace gf::cli {
/// Adds `gestureflow train`; returns a function that runs it (exit code) once parsed. `load_plugins` loads the
/// plugins and reports rejections (false: some were rejected).
std::function<int()> add_train_command(CLI::App& app, std::function<bool()> load_plugins);
}  // namespace gf::cli
