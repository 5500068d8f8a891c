#pragma once
// The overlay drawn by OverlayWriter and OverlayWindow: mask outline, hand contour, convex hull, fingertips,
// bounding box, recognized gesture and score (or the reason it was rejected), ground truth, robot command, fps.
#include <string>

#include <opencv2/core.hpp>

#include "gf/node.hpp"

namespace gf {

struct OverlayInputs {
  const Frame* frame = nullptr;
  const Mask* mask = nullptr;
  const HandRegions* regions = nullptr;
  const Features* features = nullptr;
  const Gesture* gesture = nullptr;
  const Command* command = nullptr;
  const Frame* side = nullptr;  ///< drawn beside the overlay, scaled to its height (e.g. a robot backend's VIEW)
  double fps = 0;
  bool show_truth = true;
};

/// The annotated image (a new buffer; the frame is not touched).
cv::Mat draw_overlay(const OverlayInputs& in);
/// Paints the outline of `mask`'s non-zero pixels into `img` (same size): the pixels within t/2 outside the edge
/// and within t - t/2 inside it (a t-pixel band, as a contour line t pixels thick would cover).
void mask_outline(cv::Mat& img, const cv::Mat& mask, int t, const cv::Scalar& color = cv::Scalar(0, 220, 0));

/// A mask's on pixels (non-zero) as bits, 8 a byte: what the overlay draws of a mask (its outline, the truth's
/// contours) from an eighth of its memory. compare holds its gallery's candidates this way until it knows which it
/// shows. `bits` is rows x ceil(cols / 8) bytes; bit b of byte x of a row is pixel 8x + b.
struct PackedMask {
  cv::Mat bits;
  cv::Size size;
};
/// `mask` must be CV_8UC1 (any step: a ROI is fine).
PackedMask pack_mask(const cv::Mat& mask);
/// The mask again: 255 where it was non-zero, 0 elsewhere (a new buffer; empty for an empty PackedMask).
cv::Mat unpack_mask(const PackedMask& p);

/// The overlay ports, shared by both overlay nodes (typed constants, gf/port.hpp).
struct OverlayPorts {
  static constexpr In<Frame> kFrame{"FRAME", "the frame to annotate"};
  static constexpr In<Mask> kMask = optional_in<Mask>("MASK", "skin mask: outline in green");
  static constexpr In<HandRegions> kRegions =
      optional_in<HandRegions>("REGIONS", "hand regions: contour (yellow), hull (cyan), box (blue)");
  static constexpr In<Features> kFeatures = optional_in<Features>("FEATURES", "features: their keypoints (fingertips) as red dots");
  static constexpr In<Gesture> kGesture = optional_in<Gesture>("GESTURE", "the recognized gesture and score, or the rejection reason");
  static constexpr In<Command> kCommand = optional_in<Command>("COMMAND", "the robot command");
  static constexpr In<Frame> kSide =
      optional_in<Frame>("SIDE", "an image put beside the overlay at its height: a robot backend's VIEW (its param view: true)");
};
void add_overlay_ports(NodeSpec& s);
/// Collects the connected overlay inputs of a process() call.
OverlayInputs overlay_inputs(const ProcessContext& ctx);

/// A display to open windows on: DISPLAY or WAYLAND_DISPLAY is set.
bool display_available();
/// cv::imshow of `img` in window `title`, then polls the keyboard: true when q, Q or Esc was pressed (the caller
/// stops the graph). Through gf/media.hpp (highgui loads on the first call). Throws cv::Exception when no window can
/// be created, gf::media::MediaUnavailable when the window module is missing.
bool show_in_window(const std::string& title, const cv::Mat& img);

/// Frames per second from frame timestamps (smoothed).
class FpsMeter {
 public:
  double tick(double timestamp);

 private:
  double last_ = -1, fps_ = 0;
};

}  // namespace gf
