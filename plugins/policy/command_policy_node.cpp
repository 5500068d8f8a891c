#include "command_policy_node.hpp"

#include <algorithm>
#include <cstdio>

#include "gf/log.hpp"

namespace gf {

namespace {
const std::set<std::string> kActions = {"forward", "backward", "turn_left", "turn_right",
                                        "stop",    "turn_back", "sit_down", "stand_up"};
std::string actions_list() {
  std::string s;
  for (auto& a : kActions) s += (s.empty() ? "" : ", ") + a;
  return s;
}
std::string secs(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f s", s);
  return b;
}
}  // namespace

const ParamSchema<CommandPolicyParams>& CommandPolicyParams::schema() {
  static const auto s = ParamSchema<CommandPolicyParams>::build([](auto& d) {
    using P = CommandPolicyParams;
    d.field(&P::commands, "commands", "gesture label -> action, or -> {action, linear, angular, steps}");
    d.field(&P::min_score, "min_score", "a gesture below this score does not count").range(0, 1);
    d.field(&P::vote_n, "vote_n", "frames of the window that must show the gesture").range(1, 1000);
    d.field(&P::vote_window, "vote_window", "the last this many frames (the current one included)").range(1, 1000);
    d.field(&P::refractory, "refractory", "seconds after an accepted gesture during which frames are not acted on").range(0, 3600);
    d.field(&P::only_after, "only_after", "action -> list of the actions accepted after it (P1: {sit_down: [stand_up]})");
    d.field(&P::max_steps, "max_steps", "walking commands carry at most this many steps (0 = no cap)").range(0, 100000);
    d.field(&P::step_period, "step_period", "seconds per step, for when a capped walk ends").above(0).at_most(60);
    d.field(&P::watchdog, "watchdog", "stop a motion after this many seconds without a recognised gesture (0 = off)").range(0, 3600);
  });
  return s;
}

NodeSpec CommandPolicyNode::spec() {
  NodeSpec s;
  s.type = "CommandPolicy";
  s.summary = "Gestures -> robot commands: vote, refractory interval, blocking rules, step cap, no-hand watchdog";
  s.doc = "Maps gesture labels to commands (forward, backward, turn_left, turn_right, stop, turn_back, sit_down, "
          "stand_up). A gesture counts after vote_n of the last vote_window frames; after an accepted one, frames "
          "are not acted on for `refractory` s; only_after blocks commands (P1: after sit_down only stand_up); "
          "walks carry at most max_steps steps and stop after steps x step_period; the watchdog stops a motion "
          "when no gesture is recognised for `watchdog` s. Emits the active command on every frame, with why.";
  s.input(kGesture).output(kCommand).params_from(CommandPolicyParams::schema());
  s.example =
      "- id: policy\n  type: CommandPolicy\n  params:\n    commands: {\"1\": forward, \"2\": backward, \"3\": turn_left, "
      "\"4\": turn_right, \"5\": stop}\n    vote_n: 3\n    vote_window: 5\n    watchdog: 2.0\n"
      "  inputs: {GESTURE: gesture}\n  outputs: {COMMAND: command}";
  return s;
}

bool CommandPolicyNode::is_motion(const std::string& a) {
  return a == "forward" || a == "backward" || a == "turn_left" || a == "turn_right" || a == "turn_back";
}

Status CommandPolicyNode::open(const Params& p) {
  const CommandPolicyParams cfg = CommandPolicyParams::schema().read(p);
  const YAML::Node& m = cfg.commands;
  if (m.size() == 0) return Status::error("commands: map at least one gesture label to an action (" + actions_list() + ")");
  for (auto it = m.begin(); it != m.end(); ++it) {
    const std::string label = it->first.Scalar();
    const YAML::Node v = it->second;
    Command c;
    try {
      if (v.IsScalar()) {
        c.action = v.Scalar();
      } else if (v.IsMap()) {
        for (auto f = v.begin(); f != v.end(); ++f) {
          const std::string k = f->first.Scalar();
          if (k == "action") c.action = f->second.as<std::string>();
          else if (k == "linear") c.linear = f->second.as<double>();
          else if (k == "angular") c.angular = f->second.as<double>();
          else if (k == "steps") c.steps = f->second.as<int>();
          else return Status::error("commands: " + label + ": unknown key '" + k + "' (action, linear, angular, steps)");
        }
      } else {
        return Status::error("commands: " + label + ": expected an action or {action, linear, angular, steps}");
      }
    } catch (const YAML::Exception& e) {
      return Status::error("commands: " + label + ": " + e.msg);
    }
    if (!kActions.count(c.action))
      return Status::error("commands: " + label + ": unknown action '" + c.action + "' (" + actions_list() + ")");
    commands_[label] = c;
  }
  const YAML::Node& oa = cfg.only_after;
  for (auto it = oa.begin(); it != oa.end(); ++it) {
    const std::string a = it->first.Scalar();
    if (!kActions.count(a)) return Status::error("only_after: unknown action '" + a + "' (" + actions_list() + ")");
    // A copy: `it->second` lives in a proxy that dies with the expression (ASan: stack-use-after-scope when a
    // range-for iterated it directly).
    const YAML::Node list = it->second;
    if (!list.IsSequence()) return Status::error("only_after: " + a + ": expected a list of actions");
    for (const auto& b : list) {
      if (!kActions.count(b.Scalar()))
        return Status::error("only_after: " + a + ": unknown action '" + b.Scalar() + "' (" + actions_list() + ")");
      only_after_[a].insert(b.Scalar());
    }
  }
  min_score_ = cfg.min_score;
  vote_n_ = cfg.vote_n;
  vote_window_ = cfg.vote_window;
  if (vote_n_ > vote_window_) return Status::error("vote_n must not exceed vote_window");
  refractory_ = cfg.refractory;
  max_steps_ = cfg.max_steps;
  step_period_ = cfg.step_period;
  watchdog_ = cfg.watchdog;
  active_.action = "stop";
  return Status::ok();
}

void CommandPolicyNode::suppressed(const std::string& label, const std::string& why, std::string& reason) {
  if (reason == "hold") reason = "hold; suppressed " + label + ": " + why;  // a change on this frame says why instead
  const std::string key = label + "|" + why.substr(0, why.find(" ("));
  if (key != last_suppressed_) log().info("policy: suppressed gesture {} -> {}", label, why);
  last_suppressed_ = key;
}

Status CommandPolicyNode::process(ProcessContext& ctx) {
  const Gesture& g = ctx.in(kGesture);
  const double t = ctx.timestamp();
  const bool counts = !g.rejected && g.score >= min_score_ && !g.label.empty();
  if (!g.rejected) last_seen_ = t;
  window_.push_back(counts ? g.label : std::string());
  while (static_cast<int>(window_.size()) > vote_window_) window_.pop_front();
  std::string reason = "hold";

  // Expiries first: a capped walk that is done, a motion nobody is steering.
  if (walking_ && t >= walk_until_ - 1e-9) {
    reason = "step_cap: " + std::to_string(active_.steps) + " steps done";
    log().info("policy: {} expired -> stop ({})", active_.action, reason);
    active_ = Command{"stop", 0, 0, 0, {}};
    walking_ = false;
    rearm_ = walk_label_;
  }
  if (watchdog_ > 0 && is_motion(active_.action) && t - last_seen_ >= watchdog_ - 1e-9) {
    reason = "watchdog: no gesture for " + secs(t - last_seen_);
    log().info("policy: {} expired -> stop ({})", active_.action, reason);
    active_ = Command{"stop", 0, 0, 0, {}};
    walking_ = false;
  }

  if (!rearm_.empty() && (!counts || g.label != rearm_)) rearm_.clear();
  if (counts && g.label == rearm_) {
    suppressed(g.label, "walk done (step cap): lower the hand first", reason);
  } else if (counts) {
    const auto votes = std::count(window_.begin(), window_.end(), g.label);
    if (votes >= vote_n_) {
      auto it = commands_.find(g.label);
      if (it == commands_.end()) {
        suppressed(g.label, "no command for this gesture", reason);
      } else {
        Command c = it->second;
        const bool walk = c.action == "forward" || c.action == "backward";
        if (walk && max_steps_ > 0) c.steps = c.steps > 0 ? std::min(c.steps, max_steps_) : max_steps_;
        const bool same = c.action == active_.action && c.linear == active_.linear && c.angular == active_.angular;
        if (same) {
          last_suppressed_.clear();
        } else if (t < refractory_until_ - 1e-9) {
          suppressed(g.label, "refractory (" + secs(refractory_until_ - t) + " left)", reason);
        } else if (auto b = only_after_.find(active_.action); b != only_after_.end() && !b->second.count(c.action)) {
          std::string allowed;
          for (auto& a : b->second) allowed += (allowed.empty() ? "" : ", ") + a;
          suppressed(g.label, "blocked: after " + active_.action + " only " + allowed, reason);
        } else {
          reason = "gesture " + g.label + " (" + std::to_string(votes) + " of " + std::to_string(window_.size()) + " frames)";
          log().info("policy: accepted {} -> {} ({})", g.label, c.action, reason);
          active_ = c;
          refractory_until_ = t + refractory_;
          walking_ = walk && c.steps > 0 && max_steps_ > 0;
          walk_until_ = t + c.steps * step_period_;
          walk_label_ = g.label;
          last_suppressed_.clear();
        }
      }
    }
  }
  Command out = active_;
  out.reason = reason;
  ctx.emit(kCommand, std::move(out));
  return Status::ok();
}

}  // namespace gf
