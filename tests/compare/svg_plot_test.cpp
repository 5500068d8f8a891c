// The bench's SVG charts: data lands where the axes say, round ticks, escaped text, no non-finite coordinates.
#include "svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace gf::cli::plot;

namespace {
int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}
}  // namespace

TEST(SvgPlot, NiceStepsAreOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(nice_step(10), 2);
  EXPECT_DOUBLE_EQ(nice_step(7), 1);
  EXPECT_DOUBLE_EQ(nice_step(2), 0.5);
  EXPECT_NEAR(nice_step(0.03), 0.005, 1e-12);
  EXPECT_DOUBLE_EQ(nice_step(400), 100);
  EXPECT_DOUBLE_EQ(nice_step(0), 1);
  EXPECT_DOUBLE_EQ(nice_step(std::numeric_limits<double>::quiet_NaN()), 1);
}

TEST(SvgPlot, ALineChartPutsItsPointsOnItsAxes) {
  // One panel: its plot area starts 58 px in and 60 px down (title 30 + panel title 30), 308 x 200 px. x runs 0..2
  // (ticks every 0.5), y 0..10 (ticks every 2): (0,0) is the bottom-left corner, (2,10) the top-right one.
  LinePanel p{"a<b", "x", "y", {{"one & two", {0, 1, 2}, {0, 5, 10}, {}, {}, false}}, {}, 0, ""};
  const std::string svg = line_chart_svg("title", {p});
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_NE(svg.find("points=\"58.0,260.0 212.0,160.0 366.0,60.0 \""), std::string::npos) << svg;
  EXPECT_NE(svg.find(">a&lt;b</text>"), std::string::npos);
  EXPECT_NE(svg.find(">one &amp; two</text>"), std::string::npos);
  for (const char* tick : {">0.5</text>", ">1.5</text>", ">8</text>", ">10</text>"}) EXPECT_NE(svg.find(tick), std::string::npos) << tick;
  EXPECT_EQ(count(svg, "<polyline"), 1);
  EXPECT_EQ(count(svg, "<circle"), 3);
}

TEST(SvgPlot, WhiskersGuidesAndGivenTicksAreDrawnAndNonFinitePointsLeftOut) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LinePanel p{"p", "threads", "x", {{"s", {0, 1, 2}, {1, nan, 1.8}, {0.9, 0, 1.7}, {1.1, 0, 1.9}, true}}, {{0, "0"}, {1, "1"}, {2, "2"}},
              1.7, "target"};
  const std::string svg = line_chart_svg("t", {p, p, p, p});  // 4 panels: two rows of 3 and 1
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
  EXPECT_EQ(count(svg, "<circle"), 8);  // 2 finite points per panel
  EXPECT_EQ(count(svg, "stroke-dasharray=\"5,3\""), 8);  // each dashed line and its legend swatch
  EXPECT_EQ(count(svg, ">target</text>"), 4);
  EXPECT_NE(svg.find("width=\"1140\""), std::string::npos);  // 3 panels wide
}

TEST(SvgPlot, AHistogramGivesEachSeriesItsShareMedianAndP99) {
  std::vector<double> a, b;
  for (int i = 1; i <= 1000; ++i) a.push_back(i % 10);
  b = a;
  b.push_back(1e6);  // far out: into the last bin, which says so
  HistPanel p{"h", "ms", {{"a", a}, {"b", b}}};
  const std::string svg = histogram_svg("t", {p}, 10);
  EXPECT_NE(svg.find(">a: median 4.50, p99 9.00 (1000 frames)</text>"), std::string::npos) << svg;
  EXPECT_NE(svg.find("(1001 frames)"), std::string::npos);
  EXPECT_NE(svg.find("the last bin holds everything above"), std::string::npos);
  EXPECT_EQ(count(svg, "<path"), 2);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  HistPanel empty{"e", "ms", {{"none", {}}}};
  const std::string e = histogram_svg("t", {empty});
  EXPECT_NE(e.find(">none: no samples</text>"), std::string::npos);
  EXPECT_EQ(e.find("nan"), std::string::npos);
}

TEST(SvgPlot, PanelsWidenToFitTheirLongestLegendLine) {
  const std::string name(100, 'n');
  LinePanel p{"p", "x", "y", {{name, {0, 1}, {0, 1}, {}, {}, false}}, {}, 0, ""};
  const std::string svg = line_chart_svg("t", {p, p});
  // 2 panels of 58 (axis) + 24 (swatch) + 100 characters at 6.2 px + 16 = 718 px each.
  EXPECT_NE(svg.find("width=\"1436\""), std::string::npos) << svg.substr(0, 200);
  HistPanel h{"h", "ms", {{name, {1, 2, 3}}}};
  const std::string hs = histogram_svg("t", {h});
  // "<name>: median 2.00, p99 2.98 (3 frames)": 134 characters, 830 px.
  EXPECT_NE(hs.find(">" + name + ": median 2.00, p99 2.98 (3 frames)</text>"), std::string::npos);
  EXPECT_NE(hs.find("width=\"928\""), std::string::npos) << hs.substr(0, 200);
}
