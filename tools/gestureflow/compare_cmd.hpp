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

/// A gallery frame's pictures: a thumbnail (JPEG bytes, inline in the page) and the page-relative path of the
/// full-size overlay written beside it. Either may be empty (a re-report from results files has neither).
struct GalleryImage {
  std::string thumb, href;
};

/// The HTML page of a compare report (the --json document): inline CSS and SVG, thumbnails as data: URIs, no
/// script, nothing fetched; a click on a thumbnail opens its full-size overlay (CSS :target). `images[pipeline][i]`
/// goes with report.pipelines[pipeline].worst[i].
std::string render_compare_html(const nlohmann::ordered_json& report,
                                const std::map<std::string, std::vector<GalleryImage>>& images);

/// The side-by-side terminal table of a compare report.
std::string render_compare_table(const nlohmann::ordered_json& report);

}  // namespace gf::cli
