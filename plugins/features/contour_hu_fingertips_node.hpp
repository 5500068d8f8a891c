#pragma once
// ContourHuFingertips — pipeline P1's features (NAO paper, feature extraction): the 7 Hu moments of the hand's
// outer contour — boundary moments, every contour pixel of unit mass, as the paper, normalised for a curve
// (eta_pq = mu_pq / mu00^(p+q+1), so they do not change with the hand's size) — optionally log-scaled
// (-sign(h) log10|h|), and the number of fingertips: contour points of high k-cosine curvature (the angle between
// p[i-k] - p[i] and p[i+k] - p[i] below `angle_max`), convex (the chord p[i-k]..p[i+k] has its midpoint inside the
// hand), one per run of such points, confirmed by a convex-hull vertex within `hull_tolerance`, and not on the
// wrist side (below the centroid) nor on the image border. A single raised finger is a tip like any other, which
// convexity-defect counters (that count the gaps between fingers) miss. The wrist side is everything more than
// `wrist_margin` of the hand's box height below its centroid: a thumb held out sideways has its tip near the
// centroid's height (the forearm pulls the centroid down), so "below the centroid" alone would drop it.
//
// Feature vector: hu1..hu7, fingertips (named); points = the fingertips.
//
// Inputs:  REGIONS (HandRegions, with the contour)
// Outputs: FEATURES (Features)
// Params:  moments boundary|region = boundary, log bool = true, k_ratio double (0, 0.5] = 0.05 (k as a share
//          of the contour length), angle_max double (0, 180) = 60 (degrees), hull_tolerance double [0, 1] = 0.04
//          (share of the box diagonal), wrist_margin double [0, 1] = 0.15
//
//   - id: features
//     type: ContourHuFingertips
//     inputs: {REGIONS: regions}
//     outputs: {FEATURES: features}
#include <array>

#include "gf/image_pool.hpp"
#include "gf/param_schema.hpp"

namespace gf {

struct HuTipParams {
  std::string moments = "boundary";  // boundary (the contour's pixels) | region (the polygon it encloses)
  bool log = true;
  double k_ratio = 0.05, angle_max_deg = 60, hull_tolerance = 0.04;
  double wrist_margin = 0.15;  // tips may lie this share of the box height below the centroid, not lower
  bool boundary() const { return moments == "boundary"; }
  static const ParamSchema<HuTipParams>& schema();  ///< the node's params: these members, declared once
};

/// The 7 Hu moments of a contour: of its pixels (boundary) or of the polygon it encloses (region).
std::array<double, 7> contour_hu(const std::vector<cv::Point>& contour, bool boundary);
/// The contour without the points inside runs of equal unit steps (|dx|, |dy| <= 1, as a traced contour steps): the
/// corners. Filled (cv::fillPoly, LINE_8) they give the same pixels as the whole contour: a run of equal unit steps
/// is one polygon edge with the same exact fixed-point slope, advanced row by row to the same x, and one line over
/// the same pixels. Longer steps are kept as they are (their slopes are not exact in fixed point).
std::vector<cv::Point> contour_corners(const std::vector<cv::Point>& contour);
/// The vertices of the contour's convex hull (those of cv::convexHull of every point, which keeps no point lying on an
/// edge), computed from each row's two end points. `box`: the contour's bounding rectangle.
std::vector<cv::Point> hull_vertices(const std::vector<cv::Point>& contour, const cv::Rect& box);
/// Which pixels a contour of unit steps (a traced one) covers filled as cv::drawContours(FILLED, LINE_8) fills it: its
/// own pixels and those it encloses (even-odd), without drawing it. Per row of its box it keeps the contour's pixels
/// and the x of each edge that leaves the row downwards (an edge counts on its upper row, at its upper end); a pixel
/// is covered when it is one of its row's contour pixels or an odd number of those crossings lie to its left. The
/// work is two passes over the points, then a few reads a query, where a raster costs the whole box.
class FilledContour {
 public:
  /// False (and nothing usable) when a step is longer than one pixel: fill such a contour instead.
  bool build(const std::vector<cv::Point>& c, const cv::Rect& box);
  bool contains(cv::Point p) const;

 private:
  cv::Rect box_;
  std::vector<int> pix_at_, pix_, cross_at_, cross_;  // per row: offsets into the xs of its pixels and crossings
  std::vector<int> pix_fill_, cross_fill_;            // scratch of build()
};

/// What fingertips() keeps between calls when its caller keeps this (the node does): no heap traffic once warm.
struct FingertipScratch {
  cv::Mat raster;        ///< the filled contour of one with longer steps (its top-left part)
  FilledContour rows;    ///< a traced contour's row crossings
  std::vector<double> cosv;
};
/// The fingertips of a hand contour (image coordinates). The convexity test reads a FilledContour; `raster`: a buffer
/// kept between calls for a contour with longer steps, filled instead (its top-left part, the contour's bounding box,
/// holds it filled after such a call).
std::vector<cv::Point2f> fingertips(const std::vector<cv::Point>& contour, const cv::Point2d& centroid,
                                    const cv::Size& image, const HuTipParams& p, cv::Mat* raster = nullptr,
                                    FingertipScratch* scratch = nullptr);
/// The whole step.
Features contour_hu_fingertips(const HandRegions& regions, const HuTipParams& p, cv::Mat* raster = nullptr,
                               FingertipScratch* scratch = nullptr);

class ContourHuFingertipsNode : public Node {
 public:
  static constexpr In<HandRegions> kRegions{"REGIONS", "the hand region with its contour (RegionGateP1, or RegionGateP2 with contour: true)"};
  static constexpr Out<Features> kFeatures{"FEATURES", "hu1..hu7, fingertips"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  HuTipParams p_;
  FingertipScratch scratch_;  // kept between frames
};

}  // namespace gf
