#pragma once
// GestureSmoother — a stable gesture on video (robust pipeline): a vote over the last `window` frames with
// hysteresis. The held gesture changes only when another label has at least `enter` of the window's votes, and is
// kept while it has at least `keep`; with no held gesture, or when the held one falls under `keep` and no label
// reaches `enter`, the frame is rejected (unstable). A rejected frame votes for nothing. Score = the held label's
// share of the window times its mean score there. So a live stream gives one clean change instead of flicker.
// Not for datasets of unrelated images (each frame is its own scene there).
//
// Inputs:  GESTURE (Gesture)
// Outputs: GESTURE (Gesture)
#include <deque>

#include "gf/param_schema.hpp"

namespace gf::robust {

struct SmootherParams {
  int window = 9, enter = 6, keep = 3;
  static const ParamSchema<SmootherParams>& schema();
};

class GestureSmoother {
 public:
  explicit GestureSmoother(SmootherParams p) : p_(p) {}
  Gesture push(const Gesture& g);

 private:
  SmootherParams p_;
  std::deque<Gesture> window_;
  std::string held_;
};

class GestureSmootherNode : public Node {
 public:
  static constexpr In<Gesture> kIn{"GESTURE", "per-frame gesture"};
  static constexpr Out<Gesture> kOut{"GESTURE", "the smoothed gesture, or a rejection (unstable)"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  std::optional<GestureSmoother> s_;
};

}  // namespace gf::robust
