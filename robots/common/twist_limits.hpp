#pragma once
// The speed limits every wheeled backend shares (TurtlebotBullet, RosTwistPublisher, Ros2TwistPublisher): no
// command gets past max_linear/max_angular (gf/command.hpp clamps a command's own speeds to them), the limits
// themselves cannot be set above the Kobuki's datasheet (0.7 m/s, pi rad/s), and a speed param above its limit
// is a validation error (NodeSpec::rule), not a silent clamp. Header-only and C++17, for the ROS 1 plugin.
#include <cstdio>
#include <string>
#include <type_traits>

#include "gf/command.hpp"
#include "gf/node.hpp"
#include "gf/param_schema.hpp"

namespace gf::robots {

/// The Kobuki's datasheet limits: the highest max_linear / max_angular a param may give.
constexpr double kKobukiMaxLinear = 0.7, kKobukiMaxAngular = 3.1416;
/// Within this long of the last command the robot is told to stop (command_timeout's upper bound; twist_mux's
/// per-source timeout).
constexpr double kStopDeadline = 0.5;

struct TwistLimitParams {
  double linear_speed = 0.2, angular_speed = 1.0;
  double max_linear = kKobukiMaxLinear, max_angular = kKobukiMaxAngular;
  double command_timeout = 0.3;
  TwistLimits limits() const { return {max_linear, max_angular}; }
};

inline std::string fmt_num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

/// The speeds, their limits and the command timeout, with their ranges.
template <class P, class D>
void declare_twist_limits(D& d, const char* timeout_doc) {
  static_assert(std::is_base_of_v<TwistLimitParams, P>);
  d.field(static_cast<double P::*>(&P::linear_speed), "linear_speed", "m/s for forward/backward (at most max_linear)")
      .range(0, kKobukiMaxLinear);
  d.field(static_cast<double P::*>(&P::angular_speed), "angular_speed", "rad/s for the turns (at most max_angular)")
      .range(0, kKobukiMaxAngular);
  d.field(static_cast<double P::*>(&P::max_linear), "max_linear",
          "speed limit: no command (its own linear included) drives faster, m/s (the Kobuki's: 0.7)")
      .above(0)
      .at_most(kKobukiMaxLinear);
  d.field(static_cast<double P::*>(&P::max_angular), "max_angular",
          "turn-rate limit: no command (its own angular included) turns faster, rad/s (the Kobuki's: pi)")
      .above(0)
      .at_most(kKobukiMaxAngular);
  d.field(static_cast<double P::*>(&P::command_timeout), "command_timeout", timeout_doc).above(0).at_most(kStopDeadline);
}

/// linear_speed within max_linear, angular_speed within max_angular: "" or the error.
inline std::string speed_within_limit(double speed, double limit, const char* limit_name) {
  if (speed <= limit) return {};
  return fmt_num(speed) + " is above " + limit_name + " " + fmt_num(limit) + " (raise " + limit_name +
         ", up to the robot's own limit, or lower the speed)";
}

/// Adds the two speed-vs-limit rules to a spec whose params schema is `schema`.
template <class P>
void add_speed_rules(NodeSpec& s, const ParamSchema<P>& schema) {
  s.rule("linear_speed", "linear_speed <= max_linear", [&schema](const Params& p) {
    const P c = schema.read(p);
    return speed_within_limit(c.linear_speed, c.max_linear, "max_linear");
  });
  s.rule("angular_speed", "angular_speed <= max_angular", [&schema](const Params& p) {
    const P c = schema.read(p);
    return speed_within_limit(c.angular_speed, c.max_angular, "max_angular");
  });
}

}  // namespace gf::robots
