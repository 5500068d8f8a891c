#pragma once
#include <functional>

#include <CLI/CLI.hpp>

namespace gf::cli {
/// Adds `gestureflow fit-skin`; returns a function that runs it (exit code) once parsed.
std::function<int()> add_fit_skin_command(CLI::App& app);
}  // namespace gf::cli
