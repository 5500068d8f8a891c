// CommandPolicy on scripted label streams (30 fps timestamps from the one-node harness): vote, refractory,
// blocking, step cap, watchdog — each with the exact command sequence and the frame (time) of every change.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "node_runner.hpp"
#include "test_env.hpp"

using namespace gf;
using gf::testing::NodeRunner;

namespace {

// "" = a rejected frame (no hand).
std::vector<Command> feed(NodeRunner& r, const std::vector<std::string>& labels, double score = 1.0) {
  std::vector<Command> out;
  for (auto& l : labels) {
    Gesture g;
    if (l.empty()) {
      g.rejected = true;
      g.reason = "no_skin";
    } else {
      g.label = l;
      g.score = score;
    }
    r.push("GESTURE", g);
    EXPECT_TRUE(r.run().is_ok());
    out.push_back(r.last<Command>("COMMAND"));
  }
  return out;
}

std::vector<std::string> repeat(const std::string& l, int n) { return std::vector<std::string>(static_cast<std::size_t>(n), l); }
std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct Change {
  std::size_t frame;
  std::string action, reason;
  bool operator==(const Change& o) const { return frame == o.frame && action == o.action && reason == o.reason; }
};
std::ostream& operator<<(std::ostream& os, const Change& c) { return os << "{" << c.frame << ", " << c.action << ", " << c.reason << "}"; }

// The frames where the command changed (and frame 0).
std::vector<Change> changes(const std::vector<Command>& cmds) {
  std::vector<Change> c;
  for (std::size_t i = 0; i < cmds.size(); ++i)
    if (i == 0 || cmds[i].action != cmds[i - 1].action || cmds[i].steps != cmds[i - 1].steps)
      c.push_back({i, cmds[i].action, cmds[i].reason});
  return c;
}

std::unique_ptr<NodeRunner> policy(const std::string& params) {
  test::load_plugins();
  auto r = std::make_unique<NodeRunner>("CommandPolicy", params);
  EXPECT_TRUE(r->ok()) << r->error();
  return r;
}

}  // namespace

TEST(CommandPolicy, VoteNeedsNOfTheLastMFrames) {
  auto r = policy("{commands: {'1': forward, '2': stop}, vote_n: 3, vote_window: 5}");
  // 1 1 _ 1 -> the third "1" in a window of four frames; then "2" must win three of the last five.
  const auto cmds = feed(*r, {"1", "1", "", "1", "1", "2", "2", "1", "2", "2"});
  EXPECT_EQ(changes(cmds), (std::vector<Change>{{0, "stop", "hold"},
                                                 {3, "forward", "gesture 1 (3 of 4 frames)"},
                                                 {8, "stop", "gesture 2 (3 of 5 frames)"}}));
  // Below min_score a gesture does not count.
  auto q = policy("{commands: {'1': forward}, min_score: 0.6}");
  EXPECT_EQ(changes(feed(*q, repeat("1", 5), 0.5)), (std::vector<Change>{{0, "stop", "hold"}}));
}

TEST(CommandPolicy, RefractoryIntervalAfterAnAcceptedGesture) {
  auto r = policy("{commands: {'L': turn_left, 'R': turn_right}, refractory: 3.0}");
  const auto cmds = feed(*r, cat({"L"}, repeat("R", 100)));
  // Accepted at t = 0; "R" from t = 1/30 is suppressed until t = 3.0 s = frame 90.
  EXPECT_EQ(changes(cmds), (std::vector<Change>{{0, "turn_left", "gesture L (1 of 1 frames)"},
                                                 {90, "turn_right", "gesture R (1 of 1 frames)"}}));
  EXPECT_EQ(cmds[1].reason, "hold; suppressed R: refractory (3.0 s left)");
  EXPECT_EQ(cmds[89].reason, "hold; suppressed R: refractory (0.0 s left)");
  EXPECT_EQ(cmds[91].reason, "hold");
}

TEST(CommandPolicy, AfterSitDownOnlyStandUp) {
  auto r = policy("{commands: {sit: sit_down, stand: stand_up, walk: forward, left: turn_left}, "
                  "only_after: {sit_down: [stand_up]}}");
  const auto cmds = feed(*r, {"sit", "walk", "left", "stand", "walk"});
  EXPECT_EQ(changes(cmds), (std::vector<Change>{{0, "sit_down", "gesture sit (1 of 1 frames)"},
                                                 {3, "stand_up", "gesture stand (1 of 1 frames)"},
                                                 {4, "forward", "gesture walk (1 of 1 frames)"}}));
  EXPECT_EQ(cmds[1].reason, "hold; suppressed walk: blocked: after sit_down only stand_up");
  EXPECT_EQ(cmds[2].reason, "hold; suppressed left: blocked: after sit_down only stand_up");
}

TEST(CommandPolicy, WalksAreCappedAtMaxStepsThenStop) {
  auto r = policy("{commands: {w: forward, s: {action: forward, steps: 4}, x: stop}, max_steps: 16, step_period: 0.5}");
  // 16 steps x 0.5 s: the walk accepted at t = 0 expires at t = 8.0 s = frame 240.
  const auto cmds = feed(*r, cat({"w"}, repeat("", 250)));
  EXPECT_EQ(cmds[0].steps, 16);
  EXPECT_EQ(changes(cmds), (std::vector<Change>{{0, "forward", "gesture w (1 of 1 frames)"}, {240, "stop", "step_cap: 16 steps done"}}));
  // A command asking for fewer steps keeps its own count: 4 steps -> 2.0 s.
  auto q = policy("{commands: {s: {action: forward, steps: 4}, x: stop}, max_steps: 16}");
  // Holding the gesture up does not walk on past the cap: it must be lowered (frame 71) before it counts again.
  const auto c2 = feed(*q, cat(cat({"s"}, repeat("s", 70)), {"", "s"}));
  EXPECT_EQ(changes(c2), (std::vector<Change>{{0, "forward", "gesture s (1 of 1 frames)"},
                                               {60, "stop", "step_cap: 4 steps done"},
                                               {72, "forward", "gesture s (1 of 1 frames)"}}));
  EXPECT_EQ(c2[61].reason, "hold; suppressed s: walk done (step cap): lower the hand first");
}

TEST(CommandPolicy, WatchdogStopsAMotionWhenNoGestureIsSeen) {
  auto r = policy("{commands: {f: forward, x: stop}, watchdog: 2.0}");
  // Forward at t = 0, then no hand: stop at t = 2.0 s = frame 60. A stop is not a motion: nothing more expires.
  const auto cmds = feed(*r, cat({"f"}, repeat("", 100)));
  EXPECT_EQ(changes(cmds), (std::vector<Change>{{0, "forward", "gesture f (1 of 1 frames)"},
                                                 {60, "stop", "watchdog: no gesture for 2.0 s"}}));
  // A recognised gesture (even one without a command) keeps the motion alive.
  auto q = policy("{commands: {f: forward}, watchdog: 1.0}");
  const auto c2 = feed(*q, cat(cat({"f"}, repeat("other", 40)), repeat("", 40)));
  EXPECT_EQ(changes(c2), (std::vector<Change>{{0, "forward", "gesture f (1 of 1 frames)"},
                                               {70, "stop", "watchdog: no gesture for 1.0 s"}}));
  EXPECT_EQ(c2[5].reason, "hold; suppressed other: no command for this gesture");
}

TEST(CommandPolicy, ParamErrorsNameTheEntry) {
  test::load_plugins();
  NodeRunner a("CommandPolicy", "{commands: {'1': fly}}");
  EXPECT_EQ(a.error().substr(a.error().find("commands:")),
            "commands: 1: unknown action 'fly' (backward, forward, sit_down, stand_up, stop, turn_back, turn_left, turn_right)");
  NodeRunner b("CommandPolicy", "{commands: {'1': forward}, vote_n: 4, vote_window: 2}");
  EXPECT_NE(b.error().find("vote_n must not exceed vote_window"), std::string::npos) << b.error();
  NodeRunner c("CommandPolicy", "{}");
  EXPECT_NE(c.error().find("commands: map at least one gesture label to an action"), std::string::npos) << c.error();
  NodeRunner d("CommandPolicy", "{commands: {'1': {action: forward, speed: 2}}}");
  EXPECT_NE(d.error().find("commands: 1: unknown key 'speed' (action, linear, angular, steps)"), std::string::npos) << d.error();
}
