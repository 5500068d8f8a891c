// Small standalone SVG charts for the command's reports (gestureflow bench --plots): line charts with optional
// min-max whiskers, and histograms of per-frame samples; several panels side by side under one title. The files
// are self-contained (their own style), so a browser or a Markdown page shows them as they are.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace gf::cli::plot {

/// One line of a panel: its points in drawing order, with optional whiskers (lo[i]..hi[i] around y[i]).
struct Series {
  std::string name;
  std::vector<double> x, y;
  std::vector<double> lo, hi;  ///< empty, or one per point
  bool dashed = false;
};

struct LinePanel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  /// Where ticks go on x, with their text; empty: evenly spaced round values.
  std::vector<std::pair<double, std::string>> x_ticks;
  /// A dashed horizontal guide (e.g. a target) at this y with this text; none if the text is empty.
  double guide_y = 0;
  std::string guide_label;
};

/// Panels in rows of `per_row`, each with its axes (x and y from 0 to a round value above the data), its legend
/// under it, and the chart's title on top. Non-finite points are left out.
std::string line_chart_svg(const std::string& title, const std::vector<LinePanel>& panels, int per_row = 3);

struct HistPanel {
  std::string title, x_label;
  std::vector<std::pair<std::string, std::vector<double>>> samples;  ///< (name, values) drawn as outlines
};

/// One histogram per panel over shared bins from 0 to the 99.5th percentile of all its samples (larger values go
/// to the last bin, which says so); y is the share of each series' samples; each series' median is marked and its
/// legend gives median and p99.
std::string histogram_svg(const std::string& title, const std::vector<HistPanel>& panels, int bins = 40, int per_row = 3);

/// `s` with &, <, > and " as XML entities (for SVG and HTML text and attributes).
std::string xml_escape(const std::string& s);

/// A round tick step for a 0..max axis with about `n` ticks (1, 2 or 5 times a power of ten).
double nice_step(double max, int n = 5);

}  // namespace gf::cli::plot
