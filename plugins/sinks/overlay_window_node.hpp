#pragma once
// OverlayWindow — shows the annotated frames live in a window (cv::imshow); `q` or Esc stops the graph. Where
// there is no display (no DISPLAY or WAYLAND_DISPLAY, or the window cannot be created) it says so once and lets
// the frames pass without showing them, so the same pipeline runs headless.
//
// Inputs:  FRAME (Frame); MASK, REGIONS, FEATURES, GESTURE, COMMAND, SIDE (all optional)
// Params:  title string = "gestureflow", show_truth bool = true
//
//   - id: window
//     type: OverlayWindow
//     inputs: {FRAME: frames, GESTURE: gesture}
#include "gf/param_schema.hpp"
#include "overlay_draw.hpp"

namespace gf {

struct OverlayWindowParams {
  std::string title = "gestureflow";
  bool show_truth = true;
  static const ParamSchema<OverlayWindowParams>& schema();
};

class OverlayWindowNode : public Node {
 public:
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;

 private:
  std::string title_;
  bool show_truth_ = true, enabled_ = false;
  FpsMeter meter_;
};

}  // namespace gf
