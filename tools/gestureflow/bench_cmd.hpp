#pragma once
#include <CLI/CLI.hpp>

namespace gf::cli {
/// Adds `gestureflow bench` to the app; returns a function that runs it (exit code; -1 when not the chosen command).
std::function<int()> add_bench_command(CLI::App& app);
}  // namespace gf::cli
