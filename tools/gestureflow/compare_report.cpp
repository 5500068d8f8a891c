// The two faces of a compare report: the terminal table and the HTML page (inline CSS and SVG, thumbnails as
// data: URIs, the full-size overlays in a folder beside it, no script, nothing fetched). Both read only the JSON report, so they show the same
// figures as --json.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "compare_cmd.hpp"
#include "svg_plot.hpp"

namespace gf::cli {

namespace {

using json = nlohmann::ordered_json;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string pct(double v) { return fmt("%.1f%%", 100 * v); }
std::string ms(const json& v) { return fmt("%.2f", v.get<double>()); }
std::string pval(double p) { return p < 1e-4 ? fmt("%.1e", p) : fmt("%.4f", p); }

std::string esc(const std::string& s) { return plot::xml_escape(s); }

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    o += t[v >> 18], o += t[(v >> 12) & 63], o += t[(v >> 6) & 63], o += t[v & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    o += t[v >> 18], o += t[(v >> 12) & 63];
    o += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    o += '=';
  }
  return o;
}

// The rows of the side-by-side table: (label, value per pipeline). Shared by the terminal and the page.
using Rows = std::vector<std::pair<std::string, std::vector<std::string>>>;

std::string model_cell(const json& p) {
  if (p["models"].empty()) return "-";
  std::string s;
  for (auto& m : p["models"]) s += (s.empty() ? "" : ", ") + m["provenance"].get<std::string>();
  return s;
}

// The classes that have frames, in the order the pipelines list them.
std::vector<std::string> truth_labels(const json& ps) {
  std::vector<std::string> labels;
  for (auto& p : ps)
    for (auto& c : p["per_class"])
      if (c["support"].get<std::size_t>() > 0 &&
          std::find(labels.begin(), labels.end(), c["label"].get<std::string>()) == labels.end())
        labels.push_back(c["label"]);
  return labels;
}

Rows summary_rows(const json& rep) {
  const json& ps = rep["pipelines"];
  Rows rows;
  auto row = [&](const std::string& label, auto cell) {
    std::vector<std::string> v;
    for (auto& p : ps) v.push_back(cell(p));
    rows.emplace_back(label, v);
  };
  row("frames scored", [](const json& p) { return std::to_string(p["labeled"].get<std::size_t>()); });
  row("accuracy", [](const json& p) { return pct(p["accuracy"]); });
  row("accepted accuracy", [](const json& p) { return pct(p["accepted_accuracy"]); });
  row("rejected", [](const json& p) { return pct(p["rejection_rate"]); });
  std::vector<std::string> reasons;
  for (auto& p : ps)
    for (auto& [k, v] : p["rejected_by_reason"].items())
      if (std::find(reasons.begin(), reasons.end(), k) == reasons.end()) reasons.push_back(k);
  std::sort(reasons.begin(), reasons.end());
  for (auto& r : reasons)
    row("  " + r, [&](const json& p) { return p["rejected_by_reason"].contains(r) ? pct(p["rejected_by_reason"][r]["rate"]) : "-"; });
  row("macro-F1", [](const json& p) { return fmt("%.3f", p["macro_f1"]); });
  row("  95% CI", [](const json& p) { return fmt("%.3f", p["macro_f1_ci95"][0]) + "-" + fmt("%.3f", p["macro_f1_ci95"][1]); });
  const std::vector<std::string> labels = truth_labels(ps);
  for (auto& l : labels)
    row("  F1 " + l, [&](const json& p) {
      for (auto& c : p["per_class"])
        if (c["label"] == l && c["support"].get<std::size_t>() > 0) return fmt("%.3f", c["f1"]);
      return std::string("-");
    });
  bool seg = false;
  for (auto& p : ps) seg = seg || !p["segmentation"].is_null();
  if (seg) {
    for (const char* k : {"iou", "pixel_precision", "pixel_recall"})
      row(std::string(k == std::string("iou") ? "mask IoU" : k == std::string("pixel_precision") ? "pixel precision" : "pixel recall"),
          [&](const json& p) { return p["segmentation"].is_null() ? std::string("-") : fmt("%.3f", p["segmentation"][k]); });
  }
  // The pipeline's own time on a frame first: its nodes' CPU time in process() (the same whatever else runs beside
  // it and in whatever order the pipelines are listed; "-" for a results file that lacks it), their wall time in
  // process() (which also counts the waits for a core), then end to end in the shared graph (with the waits behind
  // the other pipelines' nodes).
  for (const char* k : {"median", "p95", "p99", "max"})
    row(std::string("pipeline cpu ms ") + k, [&](const json& p) {
      const json& c = p["latency_ms"]["pipeline_cpu"];
      return c.is_null() ? std::string("-") : ms(c[k]);
    });
  for (const char* k : {"median", "p95", "p99", "max"})
    row(std::string("pipeline ms ") + k, [&](const json& p) { return ms(p["latency_ms"]["pipeline"][k]); });
  for (const char* k : {"median", "p95", "p99", "max"})
    row(std::string("e2e ms ") + k, [&](const json& p) { return ms(p["latency_ms"]["e2e"][k]); });
  row("fps (1 core)", [](const json& p) { return fmt("%.0f", p["fps"]); });
  row("model", model_cell);
  row("failed frames", [](const json& p) { return std::to_string(p["failed_frames"].size()); });
  row("missing", [](const json& p) { return std::to_string(p["missing"].get<std::size_t>()); });
  return rows;
}

}  // namespace

std::string render_compare_table(const nlohmann::ordered_json& rep) {
  const Rows rows = summary_rows(rep);
  std::size_t w0 = 0;
  for (auto& r : rows) w0 = std::max(w0, r.first.size());
  std::vector<std::size_t> w;
  for (auto& p : rep["pipelines"]) w.push_back(std::max<std::size_t>(10, p["name"].get<std::string>().size()));
  for (auto& r : rows)
    for (std::size_t i = 0; i < r.second.size(); ++i) w[i] = std::max(w[i], r.second[i].size());
  std::ostringstream o;
  const json& ds = rep["dataset"];
  if (!ds["path"].is_null())
    o << "\ndataset: " << ds["path"].get<std::string>() << " (" << ds["part"].get<std::string>() << "), "
      << ds["frames"].get<std::size_t>() << " frames\n";
  o << "\n" << std::string(w0, ' ');
  std::size_t i = 0;
  for (auto& p : rep["pipelines"]) {
    const std::string n = p["name"];
    o << "  " << std::string(w[i++] - n.size(), ' ') << n;
  }
  o << "\n";
  for (auto& [label, cells] : rows) {
    o << label << std::string(w0 - label.size(), ' ');
    for (std::size_t k = 0; k < cells.size(); ++k) o << "  " << std::string(w[k] - cells[k].size(), ' ') << cells[k];
    o << "\n";
  }
  if (!rep["mcnemar"].empty()) {
    o << "\nMcNemar's test on the frames both scored (b: only the first right, c: only the second):\n";
    for (auto& m : rep["mcnemar"])
      o << "  " << m["a"].get<std::string>() << " vs " << m["b"].get<std::string>() << ": "
        << m["frames"].get<std::size_t>() << " frames, b " << m["only_a_correct"].get<std::size_t>() << ", c "
        << m["only_b_correct"].get<std::size_t>() << ", chi2 " << fmt("%.2f", m["statistic"]) << ", p "
        << pval(m["p_value"]) << " (" << m["method"].get<std::string>() << ")\n";
  }
  o << "\n";
  return o.str();
}

namespace {

// A white-to-blue ramp (the heat maps).
std::string blue(double v) {
  v = std::clamp(v, 0.0, 1.0);
  const int r = static_cast<int>(247 + (8 - 247) * v), g = static_cast<int>(251 + (48 - 251) * v),
            b = static_cast<int>(255 + (107 - 255) * v);
  char s[16];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", r, g, b);
  return s;
}

const char* kPalette[] = {"#9e9ac8", "#fd8d3c", "#74c476", "#e377c2", "#bcbd22", "#17becf", "#8c564b", "#7f7f7f"};

std::string heatmap(const json& conf) {
  const auto rows = conf["rows"].get<std::vector<std::string>>();
  const auto cols = conf["columns"].get<std::vector<std::string>>();
  const auto counts = conf["counts"].get<std::vector<std::vector<std::size_t>>>();
  const int cell = 34, left = 70, top = 58, gap = 8;
  const int width = left + cell * static_cast<int>(cols.size()) + gap + 10,
            height = top + cell * static_cast<int>(rows.size()) + 10;
  std::ostringstream s;
  s << "<svg class=\"chart heatmap\" width=\"" << width << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << " "
    << height << "\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\" aria-label=\"confusion matrix\">";
  s << "<text x=\"" << left << "\" y=\"14\" class=\"axis\">predicted &#8594;</text>";
  s << "<text x=\"4\" y=\"" << top + 12 << "\" class=\"axis\">truth &#8595;</text>";
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const int x = left + cell * static_cast<int>(c) + (c + 1 == cols.size() ? gap : 0);
    s << "<text x=\"" << x + cell / 2 << "\" y=\"" << top - 8 << "\" text-anchor=\"middle\" class=\"tick\">"
      << esc(cols[c] == "rejected" ? "rej" : cols[c]) << "</text>";
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::size_t total = 0;
    for (auto v : counts[r]) total += v;
    const int y = top + cell * static_cast<int>(r);
    s << "<text x=\"" << left - 6 << "\" y=\"" << y + cell / 2 + 4 << "\" text-anchor=\"end\" class=\"tick\">"
      << esc(rows[r]) << "</text>";
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const double v = total ? static_cast<double>(counts[r][c]) / static_cast<double>(total) : 0;
      const int x = left + cell * static_cast<int>(c) + (c + 1 == cols.size() ? gap : 0);
      s << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << cell - 1 << "\" height=\"" << cell - 1 << "\" fill=\""
        << blue(v) << "\"><title>truth " << esc(rows[r]) << ", " << esc(cols[c]) << ": " << counts[r][c] << " ("
        << pct(v) << " of the row)</title></rect>";
      if (counts[r][c])
        s << "<text x=\"" << x + cell / 2 << "\" y=\"" << y + cell / 2 + 4 << "\" text-anchor=\"middle\" class=\"cell\" fill=\""
          << (v > 0.5 ? "#fff" : "#222") << "\">" << counts[r][c] << "</text>";
    }
  }
  s << "</svg>";
  return s.str();
}

std::string histogram_svg(const json& h) {
  const auto counts = h["counts"].get<std::vector<std::size_t>>();
  const double lo = h["lo"], hi = h["hi"];
  const int w = 420, ht = 170, l = 44, b = 30, t = 10;
  std::size_t mx = 1;
  for (auto c : counts) mx = std::max(mx, c);
  std::ostringstream s;
  s << "<svg class=\"chart histogram\" width=\"" << w << "\" height=\"" << ht << "\" viewBox=\"0 0 " << w << " " << ht
    << "\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\" aria-label=\"end-to-end latency histogram\">";
  const double bw = static_cast<double>(w - l - 10) / static_cast<double>(counts.size());
  const int ph = ht - b - t;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double hgt = ph * static_cast<double>(counts[i]) / static_cast<double>(mx);
    s << "<rect x=\"" << fmt("%.1f", l + bw * static_cast<double>(i)) << "\" y=\"" << fmt("%.1f", t + ph - hgt) << "\" width=\""
      << fmt("%.1f", std::max(1.0, bw - 1)) << "\" height=\"" << fmt("%.1f", hgt) << "\" fill=\"#e6550d\"><title>"
      << fmt("%.2f", lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(counts.size())) << "-"
      << fmt("%.2f", lo + (hi - lo) * static_cast<double>(i + 1) / static_cast<double>(counts.size())) << " ms: " << counts[i]
      << " frames</title></rect>";
  }
  s << "<line x1=\"" << l << "\" y1=\"" << t + ph << "\" x2=\"" << w - 10 << "\" y2=\"" << t + ph << "\" stroke=\"#444\"/>";
  s << "<line x1=\"" << l << "\" y1=\"" << t << "\" x2=\"" << l << "\" y2=\"" << t + ph << "\" stroke=\"#444\"/>";
  for (int k = 0; k <= 4; ++k) {
    const double x = l + (w - l - 10) * k / 4.0;
    s << "<text x=\"" << fmt("%.1f", x) << "\" y=\"" << ht - 14 << "\" text-anchor=\"" << (k == 4 ? "end" : "middle")
      << "\" class=\"tick\">" << fmt("%.2f", lo + (hi - lo) * k / 4.0) << "</text>";
  }
  s << "<text x=\"" << (w + l) / 2 << "\" y=\"" << ht - 1 << "\" text-anchor=\"middle\" class=\"axis\">end-to-end ms</text>";
  s << "<text x=\"" << l - 4 << "\" y=\"" << t + 10 << "\" text-anchor=\"end\" class=\"tick\">" << mx << "</text>";
  s << "<text x=\"" << l - 4 << "\" y=\"" << t + ph << "\" text-anchor=\"end\" class=\"tick\">0</text>";
  s << "</svg>";
  return s.str();
}

// Accuracy and macro-F1 (with its interval) of every pipeline, as horizontal bars.
std::string summary_svg(const json& ps) {
  const int l = 170, w = 640, bar = 14, row = 44, t = 24;
  const int h = t + row * static_cast<int>(ps.size()) + 26;
  const double span = w - l - 60;
  std::ostringstream s;
  s << "<svg class=\"chart summary\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " " << h
    << "\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\" aria-label=\"accuracy and macro-F1\">";
  s << "<rect x=\"" << l << "\" y=\"4\" width=\"12\" height=\"10\" fill=\"#3182bd\"/><text x=\"" << l + 16
    << "\" y=\"13\" class=\"tick\">accuracy (rejections as errors)</text>";
  s << "<rect x=\"" << l + 230 << "\" y=\"4\" width=\"12\" height=\"10\" fill=\"#31a354\"/><text x=\"" << l + 246
    << "\" y=\"13\" class=\"tick\">macro-F1, 95% bootstrap interval</text>";
  int i = 0;
  for (auto& p : ps) {
    const int y = t + row * i++;
    const double acc = p["accuracy"], f1 = p["macro_f1"], lo = p["macro_f1_ci95"][0], hi = p["macro_f1_ci95"][1];
    s << "<text x=\"" << l - 8 << "\" y=\"" << y + bar + 6 << "\" text-anchor=\"end\" class=\"label\">"
      << esc(p["name"].get<std::string>()) << "</text>";
    s << "<rect x=\"" << l << "\" y=\"" << y << "\" width=\"" << fmt("%.1f", std::max(1.0, span * acc)) << "\" height=\"" << bar
      << "\" fill=\"#3182bd\"/><text x=\"" << fmt("%.1f", l + span * acc + 4) << "\" y=\"" << y + 11 << "\" class=\"tick\">"
      << pct(acc) << "</text>";
    s << "<rect x=\"" << l << "\" y=\"" << y + bar + 2 << "\" width=\"" << fmt("%.1f", std::max(1.0, span * f1)) << "\" height=\""
      << bar << "\" fill=\"#31a354\"/>";
    const double yc = y + bar + 2 + bar / 2.0;
    s << "<line x1=\"" << fmt("%.1f", l + span * lo) << "\" y1=\"" << yc << "\" x2=\"" << fmt("%.1f", l + span * hi) << "\" y2=\""
      << yc << "\" stroke=\"#111\" stroke-width=\"2\"/>";
    for (double e : {lo, hi})
      s << "<line x1=\"" << fmt("%.1f", l + span * e) << "\" y1=\"" << yc - 5 << "\" x2=\"" << fmt("%.1f", l + span * e)
        << "\" y2=\"" << yc + 5 << "\" stroke=\"#111\" stroke-width=\"2\"/>";
    s << "<text x=\"" << fmt("%.1f", l + span * std::max(f1, hi) + 4) << "\" y=\"" << y + 2 * bar + 1 << "\" class=\"tick\">"
      << fmt("%.3f", f1) << "</text>";
  }
  for (int k = 0; k <= 4; ++k)
    s << "<text x=\"" << fmt("%.1f", l + span * k / 4.0) << "\" y=\"" << h - 6 << "\" text-anchor=\"middle\" class=\"tick\">"
      << k * 25 << "%</text>";
  s << "</svg>";
  return s.str();
}

std::string reasons_svg(const json& p) {
  const int w = 420, h = 46;
  std::ostringstream s;
  s << "<svg class=\"chart reasons\" width=\"" << w << "\" height=\"" << h + 18 * static_cast<int>(p["rejected_by_reason"].size())
    << "\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\" aria-label=\"rejections by reason\">";
  s << "<rect x=\"0\" y=\"4\" width=\"" << w - 20 << "\" height=\"18\" fill=\"#eee\"/>";
  double x = 0;
  int k = 0;
  for (auto& [reason, v] : p["rejected_by_reason"].items()) {
    const double r = v["rate"], ww = (w - 20) * r;
    const char* col = kPalette[k % 8];
    s << "<rect x=\"" << fmt("%.1f", x) << "\" y=\"4\" width=\"" << fmt("%.1f", ww) << "\" height=\"18\" fill=\"" << col
      << "\"><title>" << esc(reason) << ": " << v["count"].get<std::size_t>() << "</title></rect>";
    s << "<rect x=\"0\" y=\"" << 32 + 18 * k << "\" width=\"10\" height=\"10\" fill=\"" << col << "\"/><text x=\"14\" y=\""
      << 41 + 18 * k << "\" class=\"tick\">" << esc(reason) << ": " << v["count"].get<std::size_t>() << " (" << pct(r)
      << ")</text>";
    x += ww;
    ++k;
  }
  if (k == 0) s << "<text x=\"4\" y=\"40\" class=\"tick\">no frame rejected</text>";
  s << "</svg>";
  return s.str();
}


const char* kPipeColors[] = {"#3182bd", "#e6550d", "#31a354", "#756bb1", "#636363", "#e7ba52", "#d6616b", "#17becf"};

// Per-class F1 of every pipeline as grouped bars: one group per truth class, one bar per pipeline.
std::string f1_bars_svg(const json& ps) {
  const std::vector<std::string> labels = truth_labels(ps);
  const int np = static_cast<int>(ps.size()), nl = static_cast<int>(labels.size());
  const int bw = np <= 2 ? 22 : np <= 4 ? 16 : 10, gap = 18, l = 44, t = 14, ph = 200, b = 40;
  const int gw = bw * np + gap;
  std::size_t longest = 4;
  for (auto& p : ps) longest = std::max(longest, p["name"].get<std::string>().size());
  const int plot_right = l + gw * nl + 10, legend_w = 30 + 7 * static_cast<int>(longest);
  const int w = plot_right + legend_w, h = std::max(t + ph + b, 20 * np + 20);
  std::ostringstream s;
  s << "<svg class=\"chart f1bars\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " " << h
    << "\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\" aria-label=\"per-class F1 of every pipeline\">";
  for (int k = 0; k < np; ++k)  // the legend, right of the plot
    s << "<rect x=\"" << plot_right + 10 << "\" y=\"" << t + 20 * k << "\" width=\"12\" height=\"10\" fill=\"" << kPipeColors[k % 8]
      << "\"/><text x=\"" << plot_right + 26 << "\" y=\"" << t + 9 + 20 * k << "\" class=\"tick\">"
      << esc(ps[static_cast<std::size_t>(k)]["name"].get<std::string>()) << "</text>";
  for (int g = 0; g <= 4; ++g) {
    const double y = t + ph - ph * g / 4.0;
    s << "<line x1=\"" << l << "\" y1=\"" << fmt("%.1f", y) << "\" x2=\"" << plot_right << "\" y2=\"" << fmt("%.1f", y)
      << "\" stroke=\"" << (g == 0 ? "#444" : "#e3e3e3") << "\"/><text x=\"" << l - 6 << "\" y=\"" << fmt("%.1f", y + 4)
      << "\" text-anchor=\"end\" class=\"tick\">" << fmt("%.2f", g / 4.0) << "</text>";
  }
  for (int c = 0; c < nl; ++c) {
    const int gx = l + gap / 2 + gw * c;
    for (int k = 0; k < np; ++k) {
      double f1 = 0;
      bool has = false;
      for (auto& pc : ps[static_cast<std::size_t>(k)]["per_class"])
        if (pc["label"] == labels[static_cast<std::size_t>(c)] && pc["support"].get<std::size_t>() > 0) f1 = pc["f1"], has = true;
      const double hgt = ph * f1;
      s << "<rect x=\"" << gx + bw * k << "\" y=\"" << fmt("%.1f", t + ph - hgt) << "\" width=\"" << bw - 2 << "\" height=\""
        << fmt("%.1f", std::max(hgt, has ? 1.0 : 0.0)) << "\" fill=\"" << kPipeColors[k % 8] << "\"><title>"
        << esc(ps[static_cast<std::size_t>(k)]["name"].get<std::string>()) << ", class " << esc(labels[static_cast<std::size_t>(c)])
        << ": F1 " << (has ? fmt("%.3f", f1) : std::string("-")) << "</title></rect>";
    }
    s << "<text x=\"" << gx + bw * np / 2 << "\" y=\"" << t + ph + 16 << "\" text-anchor=\"middle\" class=\"tick\">"
      << esc(labels[static_cast<std::size_t>(c)]) << "</text>";
  }
  s << "<text x=\"" << (l + plot_right) / 2 << "\" y=\"" << t + ph + 34 << "\" text-anchor=\"middle\" class=\"axis\">truth class</text>";
  s << "</svg>";
  return s.str();
}

// The gallery of one pipeline: per truth class its mistakes (what it was taken for, how often) and the pictured
// worst ones; then the rejected frames by reason. A thumbnail opens its full-size overlay (CSS :target, no script).
std::string gallery_html(const json& p, std::size_t pi, const std::vector<GalleryImage>* imgs) {
  std::ostringstream h;
  const std::string gid = "g" + std::to_string(pi);
  h << "<h3 id=\"" << gid << "\">Gallery</h3><p class=\"meta\">Per class, its worst wrong answers (the most frequent kinds "
       "of mistake first, the most confident of each first); then rejected frames, per reason. Click a picture to "
       "enlarge it.</p>";
  const json& conf = p["confusion"];
  const auto rows = conf["rows"].get<std::vector<std::string>>();
  const auto cols = conf["columns"].get<std::vector<std::string>>();
  const auto counts = conf["counts"].get<std::vector<std::vector<std::size_t>>>();
  auto figure = [&](const json& w, std::size_t idx) {
    const GalleryImage* gi = imgs && idx < imgs->size() ? &(*imgs)[idx] : nullptr;
    std::ostringstream cap;
    cap << "frame " << w["frame"].get<std::uint64_t>() << ": truth <b>" << esc(w["truth"].get<std::string>()) << "</b>, ";
    if (w["rejected"].get<bool>() || w["gesture"].is_null())
      cap << "rejected (" << esc(w["reason"].get<std::string>().empty() ? "no gesture" : w["reason"].get<std::string>()) << ")";
    else
      cap << "said <b>" << esc(w["gesture"].get<std::string>()) << "</b> (score " << fmt("%.2f", w["score"]) << ")";
    if (w.contains("of")) cap << ", 1 of " << w["of"].get<std::size_t>() << " such";
    const std::string zid = "z" + std::to_string(pi) + "-" + std::to_string(idx);
    h << "<figure>";
    if (gi && !gi->thumb.empty()) {
      h << "<a href=\"#" << zid << "\"><img alt=\"overlay of frame " << w["frame"].get<std::uint64_t>()
        << "\" src=\"data:image/jpeg;base64," << base64(gi->thumb) << "\"></a>";
    }
    h << "<figcaption>" << cap.str() << "<br><small>" << esc(w["source"].get<std::string>()) << "</small></figcaption></figure>";
    if (gi && !gi->href.empty())
      h << "<div class=\"zoom\" id=\"" << zid << "\"><a href=\"#" << gid << "\" title=\"close\"><img loading=\"lazy\" alt=\"overlay of frame "
        << w["frame"].get<std::uint64_t>() << ", full size\" src=\"" << esc(gi->href) << "\"></a><p>" << cap.str()
        << " &middot; <a href=\"" << esc(gi->href) << "\">the file</a> &middot; <a href=\"#" << gid << "\">close</a></p></div>";
  };
  const json& worst = p["worst"];
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::size_t total = 0;
    for (auto v : counts[r]) total += v;
    if (total == 0) continue;
    std::string said;
    std::vector<std::pair<std::size_t, std::string>> off;
    for (std::size_t c = 0; c < cols.size(); ++c)
      if (cols[c] != rows[r] && counts[r][c] > 0) off.emplace_back(counts[r][c], cols[c]);
    std::stable_sort(off.begin(), off.end(), [](auto& x, auto& y) { return x.first > y.first; });
    for (auto& [n, col] : off)
      said += (said.empty() ? "" : " &middot; ") + std::string(col == "rejected" ? "rejected" : "said " + esc(col)) + ": " +
              std::to_string(n);
    h << "<div class=\"grow\"><div class=\"ghead\"><b>truth " << esc(rows[r]) << "</b><br><small>" << total << " frames";
    if (off.empty()) h << ", all right";
    h << "</small><br><small>" << said << "</small></div><div class=\"thumbs\">";
    bool any = false;
    for (std::size_t i = 0; i < worst.size(); ++i)
      if (worst[i].value("row", std::string()) == rows[r]) figure(worst[i], i), any = true;
    if (!any) h << "<p class=\"meta\">" << (off.empty() ? "no mistake" : "only rejections (below)") << "</p>";
    h << "</div></div>";
  }
  // Rejections, by reason.
  std::size_t rejected = 0;
  std::string reasons;
  for (auto& [reason, v] : p["rejected_by_reason"].items()) {
    rejected += v["count"].get<std::size_t>();
    reasons += (reasons.empty() ? "" : " &middot; ") + esc(reason) + ": " + std::to_string(v["count"].get<std::size_t>());
  }
  h << "<div class=\"grow rejected\"><div class=\"ghead\"><b>rejected</b><br><small>" << rejected << " frames</small><br><small>"
    << reasons << "</small></div><div class=\"thumbs\">";
  bool any = false;
  for (std::size_t i = 0; i < worst.size(); ++i)
    if (worst[i].value("row", std::string()) == "rejected") figure(worst[i], i), any = true;
  if (!any) h << "<p class=\"meta\">no frame rejected</p>";
  h << "</div></div>";
  return h.str();
}

const char* kCss = R"(body{font:14px/1.4 system-ui,-apple-system,"Segoe UI",sans-serif;margin:24px;color:#222;background:#fff}
h1{font-size:22px;margin:0 0 4px}h2{font-size:18px;margin:28px 0 8px;border-bottom:1px solid #ddd;padding-bottom:4px}
h3{font-size:15px;margin:14px 0 6px}.meta{color:#555}table{border-collapse:collapse;margin:6px 0}
td,th{border:1px solid #ddd;padding:3px 8px;text-align:right}th{background:#f4f4f4}td:first-child,th:first-child{text-align:left}
.grid{display:flex;flex-wrap:wrap;gap:24px;align-items:flex-start}.card{border:1px solid #ddd;border-radius:6px;padding:12px;margin:12px 0}
svg text.tick{font-size:11px;fill:#333}svg text.axis{font-size:11px;fill:#666;font-style:italic}svg text.cell{font-size:11px}
svg text.label{font-size:13px;fill:#222}figure{margin:0;width:320px}figure img{width:320px;height:auto;border:1px solid #ccc;cursor:zoom-in}
figcaption{font-size:12px;color:#333}.warn{color:#a33}td.sub{padding-left:22px;color:#444}
.grow{display:flex;gap:16px;border-top:1px solid #eee;padding:10px 0}.ghead{width:170px;flex:none;font-size:13px}
.thumbs{display:flex;flex-wrap:wrap;gap:14px}.grow.rejected .ghead b{color:#a33}
.zoom{display:none;position:fixed;inset:0;z-index:9;background:rgba(0,0,0,.88);flex-direction:column;align-items:center;justify-content:center}
.zoom:target{display:flex}.zoom img{max-width:96vw;max-height:88vh;cursor:zoom-out}.zoom p{color:#eee;font-size:14px}.zoom p a{color:#9cf}
.cm h3{margin:0 0 4px})";

}  // namespace

std::string render_compare_html(const nlohmann::ordered_json& rep,
                                const std::map<std::string, std::vector<GalleryImage>>& images) {
  std::ostringstream h;
  const json& ds = rep["dataset"];
  const json& ps = rep["pipelines"];
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>gestureflow compare</title><style>" << kCss
    << "</style></head><body>\n";
  h << "<h1>gestureflow compare</h1><p class=\"meta\">" << esc(rep["created"].get<std::string>()) << " &middot; ";
  if (!ds["path"].is_null())
    h << "dataset <code>" << esc(ds["path"].get<std::string>()) << "</code> (" << esc(ds["source"].get<std::string>()) << ", "
      << esc(ds["part"].get<std::string>()) << "), " << ds["frames"].get<std::size_t>() << " frames";
  else
    h << "from results files";
  h << " &middot; classes " << esc(ds["classes"].dump()) << "</p>\n";
  if (!ds["unreadable"].empty())
    h << "<p class=\"warn\">" << ds["unreadable"].size() << " image(s) could not be read and are left out.</p>";
  for (auto& e : rep["run"]["errors"]) h << "<p class=\"warn\">" << esc(e.get<std::string>()) << "</p>";

  h << "<h2>Summary</h2>" << summary_svg(ps) << "<table><tr><th></th>";
  for (auto& p : ps) h << "<th>" << esc(p["name"].get<std::string>()) << "</th>";
  h << "</tr>";
  for (auto& [label, cells] : summary_rows(rep)) {
    if (label.rfind("  ", 0) == 0)
      h << "<tr><td class=\"sub\">" << esc(label.substr(2)) << "</td>";
    else
      h << "<tr><td>" << esc(label) << "</td>";
    for (auto& c : cells) h << "<td>" << esc(c) << "</td>";
    h << "</tr>";
  }
  h << "</table>";
  h << "<p class=\"meta\">Accuracy counts rejections as errors; accepted accuracy is over the frames the pipeline did "
       "not reject. fps (1 core) = 1000 / mean time in the pipeline's own nodes per frame.</p>";
  if (!rep["mcnemar"].empty()) {
    h << "<h3>McNemar's test (same frames)</h3><table><tr><th>pair</th><th>frames</th><th>only first right</th><th>only "
         "second right</th><th>&chi;&sup2;</th><th>p</th><th>method</th></tr>";
    for (auto& m : rep["mcnemar"])
      h << "<tr><td>" << esc(m["a"].get<std::string>()) << " vs " << esc(m["b"].get<std::string>()) << "</td><td>"
        << m["frames"].get<std::size_t>() << "</td><td>" << m["only_a_correct"].get<std::size_t>() << "</td><td>"
        << m["only_b_correct"].get<std::size_t>() << "</td><td>" << fmt("%.2f", m["statistic"]) << "</td><td>"
        << pval(m["p_value"]) << "</td><td>" << esc(m["method"].get<std::string>()) << "</td></tr>";
    h << "</table>";
  }
  h << "<h2>Confusion matrices</h2><p class=\"meta\">Rows: truth; columns: the answer, then rejected. A cell's shade is its "
       "share of the row.</p><div class=\"grid\">";
  for (auto& p : ps)
    h << "<div class=\"cm\"><h3>" << esc(p["name"].get<std::string>()) << " &middot; " << pct(p["accuracy"]) << "</h3>"
      << heatmap(p["confusion"]) << "</div>";
  h << "</div>";
  h << "<h2>Per-class F1</h2>" << f1_bars_svg(ps);

  std::size_t pi = 0;
  for (auto& p : ps) {
    const std::string name = p["name"];
    h << "<h2>" << esc(name) << "</h2><div class=\"card\"><p class=\"meta\">";
    if (!p["file"].is_null()) h << "<code>" << esc(p["file"].get<std::string>()) << "</code> (" << esc(p["from"].get<std::string>()) << ")";
    for (auto& m : p["models"]) {
      const bool trained = m["provenance"] == "trained";
      const std::string on = m["trained_on"];
      h << "<br>" << esc(m["node"].get<std::string>()) << " (" << esc(m["type"].get<std::string>()) << "): model <code>"
        << esc(m["model"].get<std::string>()) << "</code>, "
        << (trained ? "trained by this compare on " + esc(on)
                    : "given" + (on.empty() ? std::string() : " (its file says: trained on " + esc(on) + ")"));
    }
    h << "</p><div class=\"grid\">";
    h << "<div><h3>Per class</h3><table><tr><th>class</th><th>n</th><th>precision</th><th>recall</th><th>F1</th></tr>";
    for (auto& c : p["per_class"])
      h << "<tr><td>" << esc(c["label"].get<std::string>()) << "</td><td>" << c["support"].get<std::size_t>() << "</td><td>"
        << fmt("%.3f", c["precision"]) << "</td><td>" << fmt("%.3f", c["recall"]) << "</td><td>" << fmt("%.3f", c["f1"])
        << "</td></tr>";
    h << "</table></div>";
    h << "<div><h3>Rejections</h3>" << reasons_svg(p) << "</div>";
    h << "<div><h3>Latency</h3>" << histogram_svg(p["latency_ms"]["e2e_histogram"])
      << "<table><tr><th>node (ms)</th><th>median</th><th>p95</th><th>p99</th><th>max</th><th>cpu median</th><th>cpu p99</th></tr>";
    const json& cpu = p["latency_ms"]["nodes_cpu"];
    auto lrow = [&](const std::string& n, const json& l, const json* c) {
      h << "<tr><td>" << esc(n) << "</td><td>" << ms(l["median"]) << "</td><td>" << ms(l["p95"]) << "</td><td>" << ms(l["p99"])
        << "</td><td>" << ms(l["max"]) << "</td><td>" << (c ? ms((*c)["median"]) : "-") << "</td><td>"
        << (c ? ms((*c)["p99"]) : "-") << "</td></tr>";
    };
    for (auto& [n, l] : p["latency_ms"]["nodes"].items())
      lrow(n, l, cpu.is_object() && cpu.contains(n) ? &cpu[n] : nullptr);
    const json& pc = p["latency_ms"]["pipeline_cpu"];
    lrow("pipeline (its nodes)", p["latency_ms"]["pipeline"], pc.is_null() ? nullptr : &pc);
    lrow("end to end", p["latency_ms"]["e2e"], nullptr);
    h << "</table></div></div>";
    const auto it = images.find(name);
    h << gallery_html(p, pi++, it == images.end() ? nullptr : &it->second);
    if (!p["failed_frames"].empty()) {
      h << "<h3 class=\"warn\">Failed frames (" << p["failed_frames"].size() << ")</h3><table><tr><th>frame</th><th>source</th><th>node</th><th>error</th></tr>";
      for (auto& f : p["failed_frames"])
        h << "<tr><td>" << f["frame"].get<std::uint64_t>() << "</td><td>" << esc(f["source"].get<std::string>()) << "</td><td>"
          << esc(f["node"].get<std::string>()) << "</td><td>" << esc(f["message"].get<std::string>()) << "</td></tr>";
      h << "</table>";
    }
    h << "</div>\n";
  }
  h << "<p class=\"meta\">Made by <code>gestureflow compare</code>; every figure is in the JSON report (docs/compare.md).</p>";
  h << "</body></html>\n";
  return h.str();
}

}  // namespace gf::cli
