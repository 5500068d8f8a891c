#include "gesture_smoother_node.hpp"

#include <map>

namespace gf::robust {

const ParamSchema<SmootherParams>& SmootherParams::schema() {
  static const auto s = ParamSchema<SmootherParams>::build([](auto& d) {
    d.field(&SmootherParams::window, "window", "frames voting").range(1, 1000);
    d.field(&SmootherParams::enter, "enter", "votes a new label needs to take over").range(1, 1000);
    d.field(&SmootherParams::keep, "keep", "votes the held label needs to stay").range(1, 1000);
  });
  return s;
}

Gesture GestureSmoother::push(const Gesture& g) {
  window_.push_back(g);
  if (static_cast<int>(window_.size()) > p_.window) window_.pop_front();
  std::map<std::string, std::pair<int, double>> votes;  // label -> (votes, score sum)
  for (auto& w : window_)
    if (!w.rejected) {
      auto& v = votes[w.label];
      v.first += 1;
      v.second += w.score;
    }
  std::string best;
  int best_n = 0;
  for (auto& [label, v] : votes)
    if (v.first > best_n) best = label, best_n = v.first;
  const int held_n = votes.count(held_) ? votes[held_].first : 0;
  if (held_.empty() || held_n < p_.keep || (best != held_ && best_n >= p_.enter && best_n > held_n))
    held_ = best_n >= p_.enter ? best : (held_n >= p_.keep ? held_ : std::string());
  Gesture out;
  if (held_.empty()) {
    out.rejected = true;
    out.reason = g.rejected && !g.reason.empty() ? g.reason : "unstable";
    out.label = g.label;
    return out;
  }
  const auto& v = votes[held_];
  out.label = held_;
  out.score = static_cast<double>(v.first) / p_.window * (v.second / v.first);
  return out;
}

NodeSpec GestureSmootherNode::spec() {
  NodeSpec s;
  s.type = "GestureSmoother";
  s.summary = "robust video: vote over a window of frames with hysteresis, one clean change instead of flicker";
  s.doc = "The held gesture changes when another label has at least `enter` of the last `window` votes and stays while it "
          "has at least `keep`; otherwise the frame is rejected (unstable, or the upstream reason). For video, not for "
          "datasets of unrelated images. See docs/robust.md.";
  s.input(kIn).output(kOut).params_from(SmootherParams::schema());
  s.example = "- id: smooth\n  type: GestureSmoother\n  params: {window: 9, enter: 6, keep: 3}\n"
              "  inputs: {GESTURE: gesture}\n  outputs: {GESTURE: stable}";
  return s;
}

Status GestureSmootherNode::open(const Params& params) {
  const SmootherParams p = SmootherParams::schema().read(params);
  if (p.enter > p.window) return Status::error("param 'enter' (" + std::to_string(p.enter) + ") exceeds 'window' (" + std::to_string(p.window) + ")");
  if (p.keep > p.enter) return Status::error("param 'keep' (" + std::to_string(p.keep) + ") exceeds 'enter' (" + std::to_string(p.enter) + "): no hysteresis");
  s_.emplace(p);
  return Status::ok();
}

Status GestureSmootherNode::process(ProcessContext& ctx) {
  ctx.emit(kOut, s_->push(ctx.in(kIn)));
  return Status::ok();
}

}  // namespace gf::robust
