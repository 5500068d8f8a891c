#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "gf/metrics.hpp"

namespace gf::cli::plot {

namespace {

const char* kColors[] = {"#3182bd", "#e6550d", "#31a354", "#756bb1", "#636363", "#e7ba52", "#d6616b", "#17becf"};
constexpr int kPanelW = 380, kLeft = 58, kRight = 14, kTop = 30, kPlotH = 200, kBottom = 48, kLegendRow = 15;
constexpr int kTitleH = 30;

std::string esc(const std::string& s) { return xml_escape(s); }

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  return o;
}

namespace {

std::string num(double v, int prec = 1) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

// The text of a tick at v on an axis stepping by `step`: as many decimals as the step needs.
std::string tick_text(double v, double step) {
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return num(v, std::clamp(decimals, 0, 6));
}

// Maps data to the pixels of one panel's plot area.
struct Frame {
  double x0, x1, y1;  // data ranges: x in [x0, x1], y in [0, y1]
  int left, top;      // the plot area's corner in the chart
  int w, h = kPlotH;
  double px(double x) const { return left + (x1 > x0 ? (x - x0) / (x1 - x0) : 0.5) * w; }
  double py(double y) const { return top + h - (y1 > 0 ? y / y1 : 0) * h; }
};

// The axes, grid, y ticks and labels of a panel; x ticks are the caller's.
void axes(std::ostringstream& s, const Frame& f, double ystep, const std::string& title, const std::string& xl,
          const std::string& yl) {
  s << "<text x=\"" << f.left + f.w / 2 << "\" y=\"" << f.top - 12 << "\" text-anchor=\"middle\" class=\"ptitle\">" << esc(title)
    << "</text>";
  for (double y = 0; y <= f.y1 + ystep * 1e-6; y += ystep) {
    const double yy = f.py(y);
    s << "<line x1=\"" << f.left << "\" y1=\"" << num(yy) << "\" x2=\"" << f.left + f.w << "\" y2=\"" << num(yy)
      << "\" stroke=\"" << (y == 0 ? "#444" : "#e3e3e3") << "\"/><text x=\"" << f.left - 5 << "\" y=\"" << num(yy + 4)
      << "\" text-anchor=\"end\">" << tick_text(y, ystep) << "</text>";
  }
  s << "<line x1=\"" << f.left << "\" y1=\"" << f.top << "\" x2=\"" << f.left << "\" y2=\"" << f.top + f.h << "\" stroke=\"#444\"/>";
  s << "<text x=\"" << f.left + f.w / 2 << "\" y=\"" << f.top + f.h + 32 << "\" text-anchor=\"middle\" class=\"axis\">" << esc(xl)
    << "</text>";
  s << "<text transform=\"translate(" << f.left - 42 << "," << f.top + f.h / 2 << ") rotate(-90)\" text-anchor=\"middle\" "
    << "class=\"axis\">" << esc(yl) << "</text>";
}

void x_tick(std::ostringstream& s, const Frame& f, double x, const std::string& text) {
  const double xx = f.px(x);
  s << "<line x1=\"" << num(xx) << "\" y1=\"" << f.top + f.h << "\" x2=\"" << num(xx) << "\" y2=\"" << f.top + f.h + 4
    << "\" stroke=\"#444\"/><text x=\"" << num(xx) << "\" y=\"" << f.top + f.h + 16 << "\" text-anchor=\"middle\">" << esc(text)
    << "</text>";
}

void legend(std::ostringstream& s, const Frame& f, int k, const std::string& text, bool dashed) {
  const int y = f.top + f.h + kBottom + kLegendRow * k;
  s << "<line x1=\"" << f.left << "\" y1=\"" << y - 4 << "\" x2=\"" << f.left + 18 << "\" y2=\"" << y - 4 << "\" stroke=\""
    << kColors[k % 8] << "\" stroke-width=\"2\"" << (dashed ? " stroke-dasharray=\"5,3\"" : "") << "/><text x=\""
    << f.left + 24 << "\" y=\"" << y << "\">" << esc(text) << "</text>";
}

std::string open_svg(int w, int h, const std::string& title) {
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " " << h
    << "\" role=\"img\" aria-label=\"" << esc(title) << "\">"
    << "<style>text{font:11px sans-serif;fill:#333}.title{font-size:14px;font-weight:bold}.ptitle{font-size:12px;"
       "font-weight:bold}.axis{font-size:11px;fill:#555}</style>"
    << "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>"
    << "<text x=\"12\" y=\"20\" class=\"title\">" << esc(title) << "</text>";
  return s.str();
}

// Where panel i goes and how tall the chart is, given each panel's legend rows.
struct Layout {
  std::vector<std::pair<int, int>> corner;  // the plot area's left, top per panel
  int w = 0, h = 0;
  int pw = kPanelW;  // a panel's width: wider than the default where a legend line would not fit
  int plot_w() const { return pw - kLeft - kRight; }
};
Layout layout(const std::vector<int>& legend_rows, int per_row, std::size_t longest_legend) {
  per_row = std::max(1, per_row);
  Layout l;
  l.pw = std::max(kPanelW, kLeft + 24 + static_cast<int>(6.2 * static_cast<double>(longest_legend)) + 16);
  const int n = static_cast<int>(legend_rows.size());
  int y = kTitleH;
  for (int r0 = 0; r0 < n; r0 += per_row) {
    int rows = 0;
    for (int i = r0; i < std::min(n, r0 + per_row); ++i) rows = std::max(rows, legend_rows[static_cast<std::size_t>(i)]);
    for (int i = r0; i < std::min(n, r0 + per_row); ++i) l.corner.emplace_back(l.pw * (i - r0) + kLeft, y + kTop);
    y += kTop + kPlotH + kBottom + kLegendRow * rows + 6;
  }
  l.w = l.pw * std::max(1, std::min(n, per_row));
  l.h = y;
  return l;
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

double nice_step(double max, int n) {
  if (!(max > 0) || !std::isfinite(max)) return 1;
  const double raw = max / std::max(1, n);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  return (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * mag;
}

std::string line_chart_svg(const std::string& title, const std::vector<LinePanel>& panels, int per_row) {
  std::vector<int> rows;
  std::size_t longest = 0;
  for (const auto& p : panels) {
    rows.push_back(static_cast<int>(p.series.size()) + (p.guide_label.empty() ? 0 : 1));
    for (const Series& se : p.series) longest = std::max(longest, se.name.size());
    longest = std::max(longest, p.guide_label.size());
  }
  const Layout lay = layout(rows, per_row, longest);
  std::ostringstream s;
  s << open_svg(lay.w, lay.h, title);
  for (std::size_t pi = 0; pi < panels.size(); ++pi) {
    const LinePanel& p = panels[pi];
    double xmin = 0, xmax = 0, ymax = p.guide_label.empty() ? 0 : p.guide_y;
    bool any = false;
    for (const Series& se : p.series)
      for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i) {
        if (!finite(se.x[i]) || !finite(se.y[i])) continue;
        xmin = any ? std::min(xmin, se.x[i]) : se.x[i];
        xmax = any ? std::max(xmax, se.x[i]) : se.x[i];
        any = true;
        ymax = std::max(ymax, se.y[i]);
        if (i < se.hi.size() && finite(se.hi[i])) ymax = std::max(ymax, se.hi[i]);
      }
    for (const auto& t : p.x_ticks) xmin = std::min(xmin, t.first), xmax = std::max(xmax, t.first);
    double x0 = 0, x1 = 0, xstep = 1;
    if (!p.x_ticks.empty()) {  // the caller's ticks: a margin on both sides
      const double pad = xmax > xmin ? 0.08 * (xmax - xmin) : 0.5;
      x0 = xmin - pad;
      x1 = xmax + pad;
    } else {  // from 0 to a round value, so a cost proportional to x is a line through the corner
      xstep = nice_step(xmax);
      x0 = std::min(0.0, xmin);
      x1 = std::max(xstep, std::ceil(xmax / xstep - 1e-9) * xstep);
    }
    const double ystep = nice_step(ymax);
    const double y1 = std::max(ystep, std::ceil(ymax / ystep - 1e-9) * ystep);
    const Frame f{x0, x1, y1, lay.corner[pi].first, lay.corner[pi].second, lay.plot_w()};
    axes(s, f, ystep, p.title, p.x_label, p.y_label);
    if (!p.x_ticks.empty())
      for (const auto& [x, text] : p.x_ticks) x_tick(s, f, x, text);
    else
      for (double x = 0; x <= x1 + xstep * 1e-6; x += xstep) x_tick(s, f, x, tick_text(x, xstep));
    for (std::size_t k = 0; k < p.series.size(); ++k) {
      const Series& se = p.series[k];
      const char* col = kColors[k % 8];
      std::ostringstream pts;
      for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i) {
        if (!finite(se.x[i]) || !finite(se.y[i])) continue;
        pts << num(f.px(se.x[i])) << "," << num(f.py(se.y[i])) << " ";
        if (i < se.lo.size() && i < se.hi.size() && finite(se.lo[i]) && finite(se.hi[i])) {
          const double xx = f.px(se.x[i]);
          s << "<path d=\"M" << num(xx) << " " << num(f.py(se.lo[i])) << "V" << num(f.py(se.hi[i])) << "M" << num(xx - 3) << " "
            << num(f.py(se.lo[i])) << "h6M" << num(xx - 3) << " " << num(f.py(se.hi[i])) << "h6\" stroke=\"" << col
            << "\" fill=\"none\"/>";
        }
        s << "<circle cx=\"" << num(f.px(se.x[i])) << "\" cy=\"" << num(f.py(se.y[i])) << "\" r=\"2.5\" fill=\"" << col
          << "\"><title>" << esc(se.name) << ": " << num(se.y[i], 3) << "</title></circle>";
      }
      s << "<polyline points=\"" << pts.str() << "\" fill=\"none\" stroke=\"" << col << "\" stroke-width=\"1.6\""
        << (se.dashed ? " stroke-dasharray=\"5,3\"" : "") << "/>";
      legend(s, f, static_cast<int>(k), se.name, se.dashed);
    }
    if (!p.guide_label.empty()) {
      const double yy = f.py(p.guide_y);
      s << "<line x1=\"" << f.left << "\" y1=\"" << num(yy) << "\" x2=\"" << f.left + f.w << "\" y2=\"" << num(yy)
        << "\" stroke=\"#999\" stroke-dasharray=\"2,3\"/>";
      const int y = f.top + f.h + kBottom + kLegendRow * static_cast<int>(p.series.size());
      s << "<line x1=\"" << f.left << "\" y1=\"" << y - 4 << "\" x2=\"" << f.left + 18 << "\" y2=\"" << y - 4
        << "\" stroke=\"#999\" stroke-dasharray=\"2,3\"/><text x=\"" << f.left + 24 << "\" y=\"" << y << "\">"
        << esc(p.guide_label) << "</text>";
    }
  }
  s << "</svg>\n";
  return s.str();
}

std::string histogram_svg(const std::string& title, const std::vector<HistPanel>& panels, int bins, int per_row) {
  bins = std::max(1, bins);
  // Per series, once: its finite values, median and legend line (the longest line decides the panels' width).
  struct Stats {
    std::vector<double> v;
    double median = 0;
    std::string legend;
  };
  std::vector<std::vector<Stats>> stats;
  std::vector<int> rows;
  std::size_t longest = 0;
  for (const auto& p : panels) {
    rows.push_back(static_cast<int>(p.samples.size()));
    stats.emplace_back();
    for (const auto& [name, values] : p.samples) {
      Stats st;
      for (double x : values)
        if (finite(x)) st.v.push_back(x);
      st.legend = name + ": no samples";
      if (!st.v.empty()) {
        st.median = metrics::quantile(st.v, 0.5);
        st.legend = name + ": median " + num(st.median, 2) + ", p99 " + num(metrics::quantile(st.v, 0.99), 2) + " (" +
                    std::to_string(st.v.size()) + " frames)";
      }
      longest = std::max(longest, st.legend.size());
      stats.back().push_back(std::move(st));
    }
  }
  const Layout lay = layout(rows, per_row, longest);
  std::ostringstream s;
  s << open_svg(lay.w, lay.h, title);
  for (std::size_t pi = 0; pi < panels.size(); ++pi) {
    const HistPanel& p = panels[pi];
    const std::vector<Stats>& ps = stats[pi];
    std::vector<double> all;
    for (const Stats& st : ps) all.insert(all.end(), st.v.begin(), st.v.end());
    double top = all.empty() ? 1 : metrics::quantile(all, 0.995);
    if (!(top > 0)) top = all.empty() ? 1 : std::max(1e-9, *std::max_element(all.begin(), all.end()));
    const double xstep = nice_step(top);
    top = std::max(xstep, std::ceil(top / xstep - 1e-9) * xstep);  // bins end on a tick
    const double bw = top / bins;
    std::vector<std::vector<double>> share(ps.size(), std::vector<double>(static_cast<std::size_t>(bins), 0.0));
    bool clipped = false;
    double ymax = 0;
    for (std::size_t k = 0; k < ps.size(); ++k) {
      for (double x : ps[k].v) {
        int b = static_cast<int>(std::floor(std::max(0.0, x) / bw));
        if (b >= bins) clipped = true;
        b = std::clamp(b, 0, bins - 1);
        share[k][static_cast<std::size_t>(b)] += 1.0 / static_cast<double>(ps[k].v.size());
      }
      for (double v : share[k]) ymax = std::max(ymax, v);
    }
    const double ystep = nice_step(ymax);
    const double y1 = std::max(ystep, std::ceil(ymax / ystep - 1e-9) * ystep);
    const Frame f{0, top, y1, lay.corner[pi].first, lay.corner[pi].second, lay.plot_w()};
    axes(s, f, ystep, p.title, p.x_label + (clipped ? " (the last bin holds everything above)" : ""), "share of frames");
    for (double x = 0; x <= top + xstep * 1e-6; x += xstep) x_tick(s, f, x, tick_text(x, xstep));
    for (std::size_t k = 0; k < ps.size(); ++k) {
      const char* col = kColors[k % 8];
      std::ostringstream d;
      d << "M" << num(f.px(0)) << " " << num(f.py(0));
      for (int b = 0; b < bins; ++b) {
        const double h = share[k][static_cast<std::size_t>(b)];
        d << "L" << num(f.px(b * bw)) << " " << num(f.py(h)) << "L" << num(f.px((b + 1) * bw)) << " " << num(f.py(h));
      }
      d << "L" << num(f.px(top)) << " " << num(f.py(0)) << "Z";
      s << "<path d=\"" << d.str() << "\" fill=\"" << col << "\" fill-opacity=\"0.12\" stroke=\"" << col
        << "\" stroke-width=\"1.4\"/>";
      if (!ps[k].v.empty()) {
        const double xx = f.px(std::min(ps[k].median, top));
        s << "<line x1=\"" << num(xx) << "\" y1=\"" << f.top << "\" x2=\"" << num(xx) << "\" y2=\"" << f.top + f.h
          << "\" stroke=\"" << col << "\" stroke-dasharray=\"4,3\"><title>" << esc(p.samples[k].first) << " median "
          << num(ps[k].median, 3) << "</title></line>";
      }
      legend(s, f, static_cast<int>(k), ps[k].legend, false);
    }
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace gf::cli::plot
