#include "nao_bullet_node.hpp"

#include <cmath>
#include <filesystem>

#include "gf/log.hpp"
#include "nao_view.hpp"
#include "sim_diverged.hpp"

namespace gf {

namespace nao = robots::nao;

const ParamSchema<NaoBulletParams>& NaoBulletParams::schema() {
  static const auto s = ParamSchema<NaoBulletParams>::build([](auto& d) {
    using P = NaoBulletParams;
    d.field(&P::model, "model", "robot description (.yaml, docs/nao.md); empty = the built-in NAO V5");
    d.field(&P::max_steps, "max_steps", "a walk takes at most this many steps (P1: 16)").range(1, 100);
    d.field(&P::step_length, "step_length", "m between successive footprints").range(0.01, 0.08);
    d.field(&P::step_time, "step_time", "s per step, single + double support").range(0.3, 1.5);
    d.field(&P::rate, "rate", "physics steps per second (control runs at 100 Hz)").range(200, 2000);
    d.field(&P::iterations, "iterations", "constraint solver iterations per physics step").range(10, 500);
    d.field(&P::friction, "friction", "ground friction coefficient").above(0).at_most(5);
    d.field(&P::footprints, "footprints", "top-down plot of every footprint and the torso's path, written at the end (.png; empty = none)").output();
    robots::declare_robot_video_params<P>(d);
    d.field(&P::finish, "finish", "at the end, simulated seconds allowed to finish the motion under way").range(0, 600);
    d.field(&P::command_timeout, "command_timeout",
            "no command for this long during a walk or turn: stand (s; at most 0.5). The end of input stands at once")
        .above(0)
        .at_most(0.5);
  });
  return s;
}

NodeSpec NaoBulletNode::spec() {
  NodeSpec s;
  s.type = "NaoBullet";
  s.summary = "Robot backend: a NAO V5 humanoid simulated in Bullet that balances, walks, turns, sits and stands on commands";
  s.doc = "A free btMultiBody NAO (26 joints, position motors with the real torque limits) on a ground plane. Walks by "
          "footstep plan -> ZMP preview control -> leg IK, turns 90/180 degrees by stepping, sits into a crouched "
          "rest and stands up by keyframes; a new command ends the running motion at its next safe phase. Detects "
          "falls. Follows the stream's timestamps. Publishes the torso pose, motion, phase, steps and fallen; writes "
          "a footprint plot and a robot video at the end.";
  s.input(kCommand).output(kState).output(kView).params_from(NaoBulletParams::schema());
  s.blocking_io = true;
  s.example =
      "- id: robot\n  type: NaoBullet\n  params: {footprints: out/p1_nao/footprints.png, robot_video: out/p1_nao/robot.avi}\n"
      "  inputs: {COMMAND: command}\n  outputs: {STATE: robot_state}";
  return s;
}

Status NaoBulletNode::open(const Params& p) {
  cfg_ = NaoBulletParams::schema().read(p);
  nao::Model model;
  try {
    model = nao::load_model(cfg_.model);
  } catch (const nao::ModelError& e) {
    return Status::error(std::string("model: ") + e.what());
  }
  nao::SimParams sp;
  sp.rate = cfg_.rate;
  sp.iterations = cfg_.iterations;
  sp.friction = cfg_.friction;
  nao::MotionParams mp;
  mp.max_steps = cfg_.max_steps;
  mp.gait.step_length = cfg_.step_length;
  mp.gait.step_time = cfg_.step_time;
  try {
    robot_ = std::make_unique<nao::NaoRobot>(model, sp, mp);
  } catch (const std::exception& e) {
    return Status::error(std::string("model: ") + e.what());
  }
  if (!cfg_.robot_video.empty()) {
    if (!video_.open(cfg_.robot_video, cfg_.video_fps, cfg_.video_size())) return Status::error("robot_video: cannot write " + cfg_.robot_video);
    // A frame whenever the simulation's clock passes the next one due (control ticks are 10 ms apart).
    robot_->on_tick = [this](const nao::NaoRobot& r) {
      if (r.time() + 1e-9 >= video_.next()) video_.write(nao::render_frame(r, cfg_.video_size(), nao::follow_camera(r.status())));
    };
  }
  return Status::ok();
}

namespace {
std::string motion_of(const std::string& action) {
  if (action == "forward") return "walk_forward";
  if (action == "backward") return "walk_backward";
  if (action == "stop") return "stand";
  return action;  // turn_left, turn_right, turn_back, sit_down, stand_up
}
}  // namespace

Status NaoBulletNode::process(ProcessContext& ctx) {
  const Command& c = ctx.in(kCommand);
  if (!started_) {
    t0_ = ctx.timestamp();  // the simulation clock starts at the first command
    started_ = true;
  }
  const double now = ctx.timestamp() - t0_;
  // Commands stopped coming for longer than the timeout (a stall upstream): the walk was told to stand then.
  if (now - last_command_ > cfg_.command_timeout && locomotion()) {
    robot_->advance_to(last_command_ + cfg_.command_timeout);
    stop_locomotion(robot_->time(), "no command for command_timeout");
  }
  robot_->advance_to(now);
  if (robot_->sim().diverged())
    return Status::error(robots::diverged_error(now));
  last_command_ = now;
  const bool fresh = c.reason.rfind("hold", 0) != 0 || (c.action != last_action_ && !last_action_.empty());
  const bool first_stop = last_action_.empty() && c.action == "stop";
  if (fresh && !first_stop && !(c.action == "stop" && c.reason.rfind("step_cap", 0) == 0)) {
    const std::string motion = motion_of(c.action);
    std::string why;
    try {
      if (robot_->request(motion, c.steps, &why)) {
        log().info("nao: t {:.2f} s: {} ({})", robot_->time(), motion, c.reason);
      } else {
        log().info("nao: t {:.2f} s: {} refused: {} ({})", robot_->time(), motion, why, c.reason);
      }
    } catch (const std::invalid_argument&) {
      log().warn("nao: t {:.2f} s: '{}' is not a NAO motion; ignored", robot_->time(), c.action);
    }
  }
  last_action_ = c.action;
  const nao::NaoStatus st = robot_->status();
  RobotState s;
  s.x = st.x;
  s.y = st.y;
  s.z = st.z;
  s.theta = st.heading;
  s.odom_x = st.x;
  s.odom_y = st.y;
  s.odom_theta = st.heading;
  s.mode = st.motion;
  s.phase = st.phase;
  s.steps = st.steps;
  s.fallen = st.fallen;
  ctx.emit(kState, std::move(s));
  Frame view;
  view.source = "NaoBullet";
  if (cfg_.view) view.bgr = nao::render_frame(*robot_, cfg_.video_size(), nao::follow_camera(st));
  ctx.emit(kView, std::move(view));
  return Status::ok();
}

bool NaoBulletNode::locomotion() const {
  const std::string m = robot_->status().motion;
  return m.rfind("walk_", 0) == 0 || m.rfind("turn_", 0) == 0;
}

void NaoBulletNode::stop_locomotion(double at, const char* why) {
  std::string refused;
  const std::string under_way = robot_->status().motion;
  if (robot_->request("stand", 0, &refused))
    log().info("nao: t {:.2f} s: stand ({}; the {} ends at its next safe phase)", at, why, under_way);
  else
    log().warn("nao: t {:.2f} s: stand refused: {} ({})", at, refused, why);
}

Status NaoBulletNode::close() {
  if (!robot_) return Status::ok();
  if (locomotion()) stop_locomotion(robot_->time(), "end of input");
  if (robot_->sim().diverged()) log().error("nao: {}: the robot is marked failed", robots::kDivergedReason);
  const bool done = robot_->settle(cfg_.finish);
  if (!done) log().warn("nao: the motion under way did not finish within {:.0f} s", cfg_.finish);
  robot_->advance_to(robot_->time() + 0.5);
  for (const auto& r : robot_->records()) {
    if (r.motion == "stand" && r.t_end == r.t_start) continue;
    log().info("nao: {} at {:.2f} s -> {:.2f} s: {} steps{}, moved {:.3f} m, turned {:.1f} deg{}{}", r.motion, r.t_start, r.t_end,
               r.steps_taken, r.steps_requested > 0 ? " of " + std::to_string(r.steps_requested) + " planned" : "",
               std::hypot(r.x1 - r.x0, r.y1 - r.y0), std::remainder(r.heading1 - r.heading0, 2 * M_PI) * 180 / M_PI,
               r.preempted ? ", cut short by the next command" : "", r.fell ? ", FELL" : "");
  }
  const nao::NaoStatus st = robot_->status();
  log().info("nao: {:.1f} s simulated, {} steps, final pose ({:.3f}, {:.3f}, {:.1f} deg), {}", robot_->time(), st.steps, st.x, st.y,
             st.heading * 180 / M_PI, st.fallen ? "FALLEN (" + st.fall_reason + ")" : "standing" );
  if (video_.is_open()) {
    video_.close();
    log().info("nao: robot video {}", cfg_.robot_video);
  }
  if (!cfg_.footprints.empty()) {
    std::error_code ec;
    const auto dir = std::filesystem::path(cfg_.footprints).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    const std::string title = cv::format("NaoBullet: %.0f s, %d steps, %s", robot_->time(), st.steps, st.fallen ? "fell" : "no falls");
    if (!nao::write_footprint_plot(cfg_.footprints, *robot_, title)) return Status::error("footprints: cannot write " + cfg_.footprints);
    log().info("nao: footprint plot {}", cfg_.footprints);
  }
  return Status::ok();
}

}  // namespace gf
