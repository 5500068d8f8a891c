#pragma once
// OverlayImage — the annotated frame (the same drawing as OverlayWriter: mask, contour, hull, fingertips, box,
// gesture, truth, command, and SIDE beside it) as a FRAME output, with an optional title bar above it, so several
// overlays can be tiled by Mosaic into one video.
//
// Inputs:  FRAME (Frame); MASK, REGIONS, FEATURES, GESTURE, COMMAND, SIDE (all optional)
// Outputs: FRAME (Frame): the annotated image (its label copied, no truth mask)
// Params:  title string = "" (a bar above the image; empty = none), show_truth bool = true
//
//   - id: p2_view
//     type: OverlayImage
//     params: {title: "P2 -> TurtleBot"}
//     inputs: {FRAME: frames, MASK: p2.hand, GESTURE: p2.gesture, SIDE: tb_view}
//     outputs: {FRAME: p2_image}
#include "gf/param_schema.hpp"
#include "overlay_draw.hpp"

namespace gf {

struct OverlayImageParams {
  std::string title;
  bool show_truth = true;
  static const ParamSchema<OverlayImageParams>& schema();
};

class OverlayImageNode : public Node {
 public:
  static constexpr Out<Frame> kOut{"FRAME", "the annotated image"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  OverlayImageParams cfg_;
  FpsMeter meter_;
};

// Mosaic — tiles up to four images (e.g. OverlayImage outputs) into one: `columns` per row, each tile scaled to
// the same width, rows stacked; the result scaled to `width`. Missing optional inputs leave no gap.
//
// Inputs:  A (Frame); B, C, D (Frame, optional)
// Outputs: FRAME (Frame): the tiled image (A's source and label)
// Params:  columns int [1, 4] = 1, width int [0, 8192] = 0 (0 = the tiles' natural width)
//
//   - id: mosaic
//     type: Mosaic
//     params: {columns: 1, width: 1280}
//     inputs: {A: p2_image, B: p1_image}
//     outputs: {FRAME: both}
struct MosaicParams {
  int columns = 1;
  int width = 0;
  static const ParamSchema<MosaicParams>& schema();
};

class MosaicNode : public Node {
 public:
  static constexpr In<Frame> kA{"A", "first tile"};
  static constexpr In<Frame> kB = optional_in<Frame>("B", "second tile");
  static constexpr In<Frame> kC = optional_in<Frame>("C", "third tile");
  static constexpr In<Frame> kD = optional_in<Frame>("D", "fourth tile");
  static constexpr Out<Frame> kOut{"FRAME", "the tiled image"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  MosaicParams cfg_;
};

/// Tiles `tiles` (CV_8UC3; empty ones skipped): `columns` per row, each scaled to the widest tile's width (rows
/// padded with black to the row's tallest tile), then the whole scaled to `width` (0 = as is). Exposed for tests.
cv::Mat tile_images(const std::vector<cv::Mat>& tiles, int columns, int width);

}  // namespace gf
