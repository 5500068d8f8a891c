#pragma once
#include <CLI/CLI.hpp>

namespace gf::cli {
/// Adds `gestureflow synth` to the app; returns a function that runs it (exit code) once parsed.
std::function<int()> add_synth_command(CLI::App& app);
}  // namespace gf::cli
