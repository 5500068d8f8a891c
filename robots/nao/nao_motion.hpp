#pragma once
// The NAO's motion engine on the simulated robot (nao_sim.hpp): one motion at a time, control at 100 Hz.
//   stand                 hold the crouched stance, feet where they are
//   walk_forward(n)       n steps (n <= 16 by default) by the gait (nao_gait.hpp); walk_backward(n) likewise
//   turn_left/turn_right  90 degrees by stepping; turn_back: 180 degrees
//   sit_down / stand_up   keyframe motions: down to a crouched rest (`sit`) and back up to the stance
// Preemption: a new motion requested while one runs ends the running one at its next safe phase (a walk or turn
// finishes the step under way and closes its stance; a keyframe motion finishes), then starts. Only the latest
// request waits. Fall detection (torso height, tilt, any link but the feet on the ground) sets `fallen`; a fallen
// robot ignores motions until reset().
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nao_gait.hpp"
#include "nao_sim.hpp"

namespace gf::robots::nao {

struct MotionParams {
  GaitParams gait;
  int control_rate = 100;       ///< Hz
  int max_steps = 16;           ///< a walk request is capped at this many steps
  double fall_height = 0.22;      ///< torso origin below this (m) = fallen
  double sit_fall_height = 0.18;  ///< ... while sitting down, sitting and standing up (the crouch is at 0.23 m)
  double fall_tilt = 0.70;        ///< torso tilt beyond this (rad, 40 degrees) = fallen
  /// Ankle feedback on the torso's measured pitch and roll (rad of ankle per rad of tilt) on the feet that carry
  /// weight: a forward lean presses the toes down. In a development experiment 0.5 raised the forward shove a
  /// standing robot survives from 0.60 to 0.65 m/s (docs/nao.md).
  double pitch_gain = 0.5, roll_gain = 0.5;
  /// ... and on the tilt rates (rad per rad/s). Off: the 100 Hz difference of sub-degree tilts is noise, and
  /// 0.02-0.03 made walks fall under mass and friction changes.
  double rate_gain = 0;
};

/// A motion the engine ran, for logs and tests.
struct MotionRecord {
  std::string motion;     ///< stand, walk_forward, walk_backward, turn_left, turn_right, turn_back, sit_down, stand_up
  int steps_requested = 0;
  double t_request = 0, t_start = 0, t_end = -1;
  int steps_taken = 0;    ///< foot touchdowns counted from contacts
  bool preempted = false; ///< cut short by a later request
  double x0 = 0, y0 = 0, heading0 = 0, x1 = 0, y1 = 0, heading1 = 0;
  bool fell = false;
};

/// A foot touchdown (for the footprint plot).
struct Touchdown {
  double t = 0, x = 0, y = 0, yaw = 0;
  bool left = true;
  int motion = -1;  ///< index into records()
};

struct NaoStatus {
  double x = 0, y = 0, z = 0, heading = 0;  ///< torso origin, yaw
  double com_x = 0, com_y = 0, com_z = 0;
  double tilt = 0;
  std::string motion = "stand", phase = "standing";
  int steps = 0;   ///< touchdowns since start (all motions)
  bool fallen = false;
  std::string fall_reason;
};

class NaoRobot {
 public:
  explicit NaoRobot(const Model& model, const SimParams& sp = {}, const MotionParams& mp = {});
  ~NaoRobot();

  /// Requests a motion (names as above; `steps` for walks, 0 = max_steps). Unknown names throw
  /// std::invalid_argument. Returns false when ignored (fallen, or sitting and not stand_up), with the reason.
  bool request(const std::string& motion, int steps = 0, std::string* why = nullptr);
  /// Steps physics and control until the clock reaches t (s).
  void advance_to(double t);
  /// Runs until the current and requested motions are done (or `limit` s pass). Returns false on the limit.
  bool settle(double limit = 60);
  bool idle() const;
  double time() const { return sim_->time(); }
  NaoStatus status() const;
  const std::vector<MotionRecord>& records() const { return records_; }
  const std::vector<Touchdown>& touchdowns() const { return touchdowns_; }
  /// Torso path every 50 ms (x, y, heading), for plots.
  struct PathPoint {
    double t, x, y, heading;
  };
  const std::vector<PathPoint>& path() const { return path_; }
  NaoSim& sim() { return *sim_; }
  const NaoSim& sim() const { return *sim_; }
  const MotionParams& params() const { return mp_; }
  /// Back on its feet at the origin (after a fall).
  void reset();
  /// Called after every control tick (for video capture).
  std::function<void(const NaoRobot&)> on_tick;

 private:
  enum class Mode { Stand, Gait, Keyframes, Sitting };
  void control_tick();
  void begin(const std::string& motion, int steps, double t_request);
  void finish_current();
  void hold_stance(std::vector<double>& q);
  void legs_for(Pose3& torso, const Foot2& left, double left_lift, const Foot2& right, double right_lift,
                std::vector<double>& q);
  void feedback(std::vector<double>& q, int support);
  void check_fall();                 // a fall (fall_of_pose) or a diverged simulation: fallen
  std::string fall_of_pose() const;  // why the pose is a fall, or ""
  void count_touchdowns();
  Foot2 foot_at(const std::vector<double>& q, bool left) const;  ///< a foot's place for joint angles q
  Foot2 foot_now(bool left) const;                                 ///< ... for the simulated robot's angles

  Model model_;
  MotionParams mp_;
  std::unique_ptr<NaoSim> sim_;
  LegChain legl_, legr_;
  std::vector<double> stand_q_, q_prev_, q_cmd_;
  std::vector<double> q_step_, qd_step_;  ///< one physics step's targets (kept: no allocation per step)
  double torso_height_ = 0.3;   ///< torso origin above the soles in the stance
  Vec3 com_in_torso_{0, 0, 0};  ///< stance CoM in the torso frame
  Mode mode_ = Mode::Stand;
  std::string motion_ = "stand";
  std::unique_ptr<Gait> gait_;
  Foot2 plan_left_, plan_right_;  ///< where the engine has put the feet (its own frame = the world at start)
  double plan_com_x_ = 0, plan_com_y_ = 0;
  // Keyframes
  struct Key {
    std::vector<double> q;
    double duration;
  };
  std::vector<Key> keys_;
  std::size_t key_ = 0;
  double key_t_ = 0;
  std::vector<double> key_from_;
  bool sitting_ = false;
  // Requests
  struct Request {
    std::string motion;
    int steps;
    double t;
  };
  std::optional<Request> pending_;
  bool stopping_ = false;
  // Bookkeeping
  std::vector<MotionRecord> records_;
  std::vector<Touchdown> touchdowns_;
  std::vector<PathPoint> path_;
  long long path_every_ = 1;  // the path keeps a point every 5 control ticks x this (doubles past 20,000 points)
  int steps_total_ = 0;
  bool foot_air_[2] = {false, false};
  bool fallen_ = false;
  std::string fall_reason_;
  long long physics_steps_ = 0;
  int substeps_ = 5;
  double last_pitch_ = 0, last_roll_ = 0;
};

/// Torso pitch and roll (rad) of a rotation (yaw removed).
void tilt_of(const Mat3& R, double& pitch, double& roll);

}  // namespace gf::robots::nao
