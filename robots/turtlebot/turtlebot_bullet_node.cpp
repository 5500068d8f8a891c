#include "turtlebot_bullet_node.hpp"

#include <algorithm>
#include <cmath>

#include "gf/command.hpp"
#include "gf/log.hpp"
#include "sim_diverged.hpp"

namespace gf {

const ParamSchema<TurtlebotBulletParams>& TurtlebotBulletParams::schema() {
  static const auto s = ParamSchema<TurtlebotBulletParams>::build([](auto& d) {
    using P = TurtlebotBulletParams;
    robots::declare_twist_limits<P>(d, "no fresh command for this long: brake to a stop (s; at most 0.5)");
    d.field(&P::accel_linear, "accel_linear", "smoother acceleration limit while speeding up, m/s^2").above(0).at_most(50);
    d.field(&P::accel_angular, "accel_angular", "smoother angular acceleration limit while speeding up, rad/s^2").above(0).at_most(200);
    d.field(&P::brake_linear, "brake_linear", "deceleration while slowing down or stopping, m/s^2").above(0).at_most(50);
    d.field(&P::brake_angular, "brake_angular", "angular deceleration while slowing down or stopping, rad/s^2").above(0).at_most(200);
    d.field(&P::friction, "friction", "wheel-ground friction coefficient").above(0).at_most(5);
    d.field(&P::rate, "rate", "simulation steps per second").range(60, 10000);
    d.field(&P::trajectory, "trajectory", "top-down plot of the run, written at the end (.png; empty = none)").output();
    robots::declare_robot_video_params<P>(d);
  });
  return s;
}

namespace {
// The worst-case stop, from max_linear / max_angular: the timeout, then braking to zero.
std::string stop_deadline_error(const TurtlebotBulletParams& c) {
  const double t_lin = c.command_timeout + c.max_linear / c.brake_linear;
  const double t_ang = c.command_timeout + c.max_angular / c.brake_angular;
  if (std::max(t_lin, t_ang) <= robots::kStopDeadline + 1e-9) return {};
  const bool lin = t_lin >= t_ang;
  return cv::format("the robot would stop %.2f s after the last command (command_timeout %g + %s %g / %s %g), over the "
                    "%.1f s deadline: lower command_timeout or %s, or raise %s",
                    std::max(t_lin, t_ang), c.command_timeout, lin ? "max_linear" : "max_angular", lin ? c.max_linear : c.max_angular,
                    lin ? "brake_linear" : "brake_angular", lin ? c.brake_linear : c.brake_angular, robots::kStopDeadline,
                    lin ? "max_linear" : "max_angular", lin ? "brake_linear" : "brake_angular");
}
}  // namespace

NodeSpec TurtlebotBulletNode::spec() {
  NodeSpec s;
  s.type = "TurtlebotBullet";
  s.summary = "Robot backend: a TurtleBot 2 (Kobuki) diff-drive robot simulated in Bullet, driven by commands";
  s.doc = "Chassis, two motorised wheels, two casters, on a ground plane; (v, w) through a velocity smoother with "
          "speed/acceleration limits and a command timeout. forward/backward = +-linear_speed, turn_left/right = "
          "+-angular_speed, turn_back = a half turn, anything else stops. The simulation follows the stream's "
          "timestamps. Publishes ground truth and wheel odometry; writes a trajectory plot at the end.";
  robots::add_speed_rules(s, TurtlebotBulletParams::schema());
  s.rule("command_timeout", "command_timeout + max(max_linear / brake_linear, max_angular / brake_angular) <= 0.5 s (the worst-case stop)",
         [](const Params& p) { return stop_deadline_error(TurtlebotBulletParams::schema().read(p)); });
  s.input(kCommand).output(kState).output(kView).params_from(TurtlebotBulletParams::schema());
  s.blocking_io = true;
  s.example =
      "- id: robot\n  type: TurtlebotBullet\n  params: {trajectory: out/p2_turtlebot/trajectory.png}\n"
      "  inputs: {COMMAND: command}\n  outputs: {STATE: robot_state}";
  return s;
}

Status TurtlebotBulletNode::open(const Params& p) {
  const TurtlebotBulletParams cfg = TurtlebotBulletParams::schema().read(p);
  if (const std::string e = spec().rule_error(p); !e.empty()) return Status::error(e);
  limits_ = cfg.limits();
  v_ = cfg.linear_speed;
  w_ = cfg.angular_speed;
  dp_.max_linear = cfg.max_linear;
  dp_.max_angular = cfg.max_angular;
  dp_.accel_linear = cfg.accel_linear;
  dp_.accel_angular = cfg.accel_angular;
  dp_.brake_linear = cfg.brake_linear;
  dp_.brake_angular = cfg.brake_angular;
  dp_.command_timeout = cfg.command_timeout;
  dp_.friction = cfg.friction;
  dp_.rate = cfg.rate;
  trajectory_ = cfg.trajectory;
  sim_ = std::make_unique<robots::DiffDriveSim>(dp_);
  view_ = cfg.view;
  video_size_ = cfg.video_size();
  if (!cfg.robot_video.empty() && !video_.open(cfg.robot_video, cfg.video_fps, video_size_))
    return Status::error("robot_video: cannot write " + cfg.robot_video);
  return Status::ok();
}

cv::Mat TurtlebotBulletNode::render() const {
  cv::Mat img(video_size_, CV_8UC3);
  const auto tr = sim_->truth();
  robots::Camera cam;
  cam.target = {tr.x, tr.y, 0.08};
  cam.distance = 1.6;
  cam.azimuth = 0.9;
  cam.elevation = 0.5;
  robots::render_scene(img, sim_->primitives(), cam);
  robots::draw_caption(img, {cv::format("TurtlebotBullet  t %.2f s", sim_->time()), "command: " + (action_.empty() ? std::string("-") : action_),
                             cv::format("v %.2f m/s   w %.2f rad/s", sim_->speed(), sim_->turn_rate()),
                             cv::format("x %.2f  y %.2f m   heading %.0f deg", tr.x, tr.y, tr.theta * 180 / M_PI)});
  return img;
}

// Steps the simulation to t, writing a video frame at every 1/fps of simulated time on the way.
void TurtlebotBulletNode::capture_until(double t) {
  while (video_.is_open() && video_.next() <= t + 1e-9) {
    sim_->advance_to(video_.next());
    video_.write(render());
  }
  sim_->advance_to(t);
}

Status TurtlebotBulletNode::process(ProcessContext& ctx) {
  const Command& c = ctx.in(kCommand);
  if (!started_) {
    t0_ = ctx.timestamp();  // the simulation clock starts at the first command
    started_ = true;
  }
  const double t = ctx.timestamp() - t0_;
  capture_until(t);
  if (sim_->diverged())
    return Status::error(robots::diverged_error(t));
  // Commands stopped coming for longer than the timeout (a stalled or crashed vision side): the smoother braked.
  if (started_ && t - last_command_ > dp_.command_timeout + 1e-9 && was_moving_) {
    if (sim_->still_since() >= 0)
      log().info("turtlebot: no command from {:.2f} s to {:.2f} s: standing still from {:.2f} s ({:.2f} s later)", last_command_, t,
                 sim_->still_since(), sim_->still_since() - last_command_);
    else
      log().warn("turtlebot: no command from {:.2f} s to {:.2f} s and still moving", last_command_, t);
  }
  last_command_ = t;
  const double heading = sim_->truth().theta;
  if (c.action != action_) {
    if (!action_.empty() || c.action != "stop") log().info("turtlebot: t {:.2f} s: {} ({})", t, c.action, c.reason);
    action_ = c.action;
    turn_back_from_.reset();
    if (c.action == "turn_back") {
      turn_back_from_ = heading;
      turned_ = 0;
      last_heading_ = heading;
    }
  }
  auto [v, w] = twist_of(c, v_, w_, limits_);
  if ((marks_.empty() && c.action != "stop") || (!marks_.empty() && c.action != marks_.back().action))
    marks_.push_back({t, c.action, v, c.action == "turn_back" ? (c.angular != 0 ? c.angular : w_) : w,
                      c.action == "turn_back" ? M_PI : 0.0});
  if (c.action == "turn_back" && turn_back_from_) {
    turned_ += std::remainder(heading - last_heading_, 2 * M_PI);
    last_heading_ = heading;
    // Braking from w takes w^2 / (2 a) radians: start it early so the half turn ends at pi.
    const double tw = std::min(c.angular != 0 ? std::abs(c.angular) : w_, limits_.max_angular);
    const double brake = tw * tw / (2 * dp_.brake_angular);
    if (turned_ < M_PI - brake) w = tw;
  }
  sim_->command(v, w, t);
  was_moving_ = v != 0 || w != 0 || sim_->still_since() < 0;
  RobotState s;
  const auto tr = sim_->truth();
  const auto od = sim_->odometry();
  s.x = tr.x;
  s.y = tr.y;
  s.theta = tr.theta;
  s.v = sim_->speed();
  s.w = sim_->turn_rate();
  s.odom_x = od.x;
  s.odom_y = od.y;
  s.odom_theta = od.theta;
  s.mode = c.action;
  ctx.emit(kState, std::move(s));
  Frame view;
  view.source = "TurtlebotBullet";
  if (view_) view.bgr = render();
  ctx.emit(kView, std::move(view));
  return Status::ok();
}

Status TurtlebotBulletNode::close() {
  if (!sim_) return Status::ok();
  // Let the robot brake to a stop (the command timeout), then report.
  const double end = sim_->time() + dp_.command_timeout + std::max(dp_.max_linear / dp_.brake_linear, dp_.max_angular / dp_.brake_angular) + 1.0;
  capture_until(end);
  if (sim_->diverged()) log().error("turtlebot: {}: the robot is marked failed", robots::kDivergedReason);
  else if (started_ && sim_->still_since() >= 0)
    log().info("turtlebot: the last command at {:.2f} s; standing still from {:.2f} s ({:.2f} s later)", last_command_,
               std::max(sim_->still_since(), last_command_), std::max(0.0, sim_->still_since() - last_command_));
  const auto tr = sim_->truth();
  const auto od = sim_->odometry();
  const double err = std::hypot(tr.x - od.x, tr.y - od.y);
  log().info("turtlebot: {:.1f} s simulated, {:.2f} m travelled, final pose ({:.3f}, {:.3f}, {:.1f} deg), odometry error {:.3f} m",
             sim_->time(), sim_->distance(), tr.x, tr.y, tr.theta * 180 / M_PI, err);
  if (video_.is_open()) {
    video_.close();
    log().info("turtlebot: robot video written");
  }
  if (!trajectory_.empty()) {
    const std::string title = "TurtlebotBullet: " + std::to_string(static_cast<int>(std::lround(sim_->time()))) + " s, " +
                              cv::format("%.2f m", sim_->distance());
    if (!robots::write_trajectory_plot(trajectory_, sim_->truth_track(), sim_->odom_track(), title, marks_))
      return Status::error("trajectory: cannot write " + trajectory_);
    log().info("turtlebot: trajectory plot {}", trajectory_);
  }
  return Status::ok();
}

}  // namespace gf
