#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace gf::cli {

/// Adds `gestureflow compare`; returns a function that runs it (exit code) once parsed.
std::function<int()> add_compare_command(CLI::App& app, std::function<bool()> load_plugins);

/// One self-contained HTML page (inline CSS and SVG, images as data: URIs, no script) from a compare report
/// (the --json document). `images[pipeline][i]` is the PNG of report.pipelines[pipeline].worst[i], may be empty.
std::string render_compare_html(const nlohmann::ordered_json& report,
                                const std::map<std::string, std::vector<std::string>>& images);

/// The side-by-side terminal table of a compare report.
std::string render_compare_table(const nlohmann::ordered_json& report);

}  // namespace gf::cli
