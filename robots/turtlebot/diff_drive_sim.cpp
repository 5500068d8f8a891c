#include "diff_drive_sim.hpp"

#include <algorithm>
#include <cmath>

#include <btBulletDynamicsCommon.h>
#include <opencv2/imgproc.hpp>

#include "gf/media.hpp"

namespace gf::robots {

namespace {
double approach(double cur, double target, double max_delta) {
  if (target > cur) return std::min(target, cur + max_delta);
  return std::max(target, cur - max_delta);
}
// Towards target: at `accel` while the speed grows in magnitude, at `brake` while it shrinks (through zero too).
double smooth(double cur, double target, double accel, double brake, double dt) {
  const bool slowing = (cur > 0 && target < cur) || (cur < 0 && target > cur);
  if (!slowing) return approach(cur, target, accel * dt);
  const double stop_at = std::abs(target) < std::abs(cur) && target * cur >= 0 ? target : 0.0;
  const double next = approach(cur, stop_at, brake * dt);
  return next == stop_at && stop_at != target ? approach(next, target, accel * dt) : next;
}
double yaw_of(const btTransform& tr) {
  btScalar yaw, pitch, roll;
  tr.getBasis().getEulerYPR(yaw, pitch, roll);
  return yaw;
}
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

void VelocitySmoother::command(double v, double w, double t) {
  tv_ = v;
  tw_ = w;
  last_ = t;
}

void VelocitySmoother::step(double dt, double now, double& v, double& w) {
  double tv = std::clamp(tv_, -p_.max_linear, p_.max_linear), tw = std::clamp(tw_, -p_.max_angular, p_.max_angular);
  if (timed_out(now)) tv = tw = 0;
  v_ = smooth(v_, tv, p_.accel_linear, p_.brake_linear, dt);
  w_ = smooth(w_, tw, p_.accel_angular, p_.brake_angular, dt);
  v = v_;
  w = w_;
}

struct DiffDriveSim::World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> joints;
  btRigidBody *chassis = nullptr, *left = nullptr, *right = nullptr;
  btHingeConstraint *left_motor = nullptr, *right_motor = nullptr;

  btRigidBody* body(btCollisionShape* s, double mass, const btVector3& at, double friction) {
    // Bullet's default 4 cm margin is larger than a 3.5 cm wheel: keep the contact geometry at the true radius.
    if (s->getShapeType() != SPHERE_SHAPE_PROXYTYPE) s->setMargin(0.001f);
    shapes.emplace_back(s);
    btVector3 inertia(0, 0, 0);
    if (mass > 0) s->calculateLocalInertia(mass, inertia);
    states.push_back(std::make_unique<btDefaultMotionState>(btTransform(btQuaternion::getIdentity(), at)));
    btRigidBody::btRigidBodyConstructionInfo ci(mass, states.back().get(), s, inertia);
    ci.m_friction = friction;
    ci.m_rollingFriction = 0;
    ci.m_restitution = 0;
    bodies.push_back(std::make_unique<btRigidBody>(ci));
    btRigidBody* b = bodies.back().get();
    b->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(b);
    return b;
  }
  ~World() {
    for (auto& j : joints) world.removeConstraint(j.get());
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
};

DiffDriveSim::DiffDriveSim(const DiffDriveParams& p) : p_(p), smoother_(p), w_(std::make_unique<World>()) {
  World& w = *w_;
  w.world.setGravity(btVector3(0, 0, -9.81));
  w.world.getSolverInfo().m_numIterations = 50;
  w.body(new btStaticPlaneShape(btVector3(0, 0, 1), 0), 0, btVector3(0, 0, 0), p.friction);
  const double zc = p.clearance + p.body_height / 2;  // chassis centre height
  w.chassis = w.body(new btCylinderShapeZ(btVector3(p.body_radius, p.body_radius, p.body_height / 2)), p.body_mass,
                     btVector3(0, 0, zc), 0.0);
  const double half = p.wheel_separation / 2;
  auto wheel = [&](double y, btHingeConstraint*& motor) {
    // The collision shape is a sphere of the wheel's radius: with the hinge it rolls like a wheel with one contact
    // point, where a flat cylinder's two edge contacts scrub when the robot turns on the spot (6% short of the
    // commanded angle in a first version).
    btRigidBody* b = w.body(new btSphereShape(p.wheel_radius), p.wheel_mass, btVector3(0, y, p.wheel_radius), p.friction);
    auto* h = new btHingeConstraint(*w.chassis, *b, btVector3(0, y, p.wheel_radius - zc), btVector3(0, 0, 0),
                                    btVector3(0, 1, 0), btVector3(0, 1, 0));
    w.joints.emplace_back(h);
    w.world.addConstraint(h, true);
    motor = h;
    return b;
  };
  w.left = wheel(half, w.left_motor);
  w.right = wheel(-half, w.right_motor);
  for (double x : {p.caster_front, p.caster_back}) {
    btRigidBody* c = w.body(new btSphereShape(p.caster_radius), 0.05, btVector3(x, 0, p.caster_radius), 0.0);
    btTransform fa(btQuaternion::getIdentity(), btVector3(x, 0, p.caster_radius - zc)), fb;
    fb.setIdentity();
    auto* j = new btFixedConstraint(*w.chassis, *c, fa, fb);
    w.joints.emplace_back(j);
    w.world.addConstraint(j, true);
  }
  // Settle on the ground before the first command.
  for (int i = 0; i < p.rate / 2; ++i) w.world.stepSimulation(1.0 / p.rate, 0, 1.0 / p.rate);
  const Pose2 t0 = truth();
  odom_ = {0, t0.x, t0.y, t0.theta};
  track_truth_.push_back(truth());
  track_odom_.push_back(odom_);
}

DiffDriveSim::~DiffDriveSim() = default;

void DiffDriveSim::command(double v, double w, double t) { smoother_.command(v, w, t); }

void DiffDriveSim::advance_to(double t) {
  const double dt = 1.0 / p_.rate;
  while (t_ + dt <= t + 1e-12 && !diverged_) step();
  if (diverged_ && t > t_) t_ = t;  // a failed robot's clock still follows the stream
}

void DiffDriveSim::step() {
  World& w = *w_;
  const double dt = 1.0 / p_.rate;
  smoother_.step(dt, t_ + dt, sv_, sw_);
  const double half = p_.wheel_separation / 2;
  // Wheel spin about +y (the hinge axis): positive rolls the robot forward.
  const double wl = (sv_ - sw_ * half) / p_.wheel_radius, wr = (sv_ + sw_ * half) / p_.wheel_radius;
  const double impulse = p_.wheel_torque * dt;
  w.left_motor->enableAngularMotor(true, static_cast<btScalar>(-wl), static_cast<btScalar>(impulse));
  w.right_motor->enableAngularMotor(true, static_cast<btScalar>(-wr), static_cast<btScalar>(impulse));
  const btVector3 p0 = w.chassis->getCenterOfMassPosition();
  w.world.stepSimulation(static_cast<btScalar>(dt), 0, static_cast<btScalar>(dt));
  t_ += dt;
  ++steps_;
  const btVector3 p1 = w.chassis->getCenterOfMassPosition();
  dist_ += std::hypot(p1.x() - p0.x(), p1.y() - p0.y());
  // Encoders: each wheel's spin relative to the chassis, about the axle.
  const btVector3 axle = w.chassis->getWorldTransform().getBasis() * btVector3(0, 1, 0);
  const btVector3 wc = w.chassis->getAngularVelocity();
  const double sl = (w.left->getAngularVelocity() - wc).dot(axle) * dt, sr = (w.right->getAngularVelocity() - wc).dot(axle) * dt;
  const double ds = p_.wheel_radius * (sl + sr) / 2, dth = p_.wheel_radius * (sr - sl) / p_.wheel_separation;
  odom_.x += ds * std::cos(odom_.theta + dth / 2);
  odom_.y += ds * std::sin(odom_.theta + dth / 2);
  odom_.theta = wrap(odom_.theta + dth);
  odom_.t = t_;
  const btVector3 v1 = w.chassis->getLinearVelocity(), w1 = w.chassis->getAngularVelocity();
  if (!std::isfinite(p1.x()) || !std::isfinite(p1.y()) || !std::isfinite(p1.z()) || !std::isfinite(v1.length2()) ||
      !std::isfinite(w1.length2()))
    diverged_ = true;
  const bool still = sv_ == 0 && sw_ == 0 && std::abs(speed()) < 0.005 && std::abs(turn_rate()) < 0.02;
  if (!still) still_since_ = -1;
  else if (still_since_ < 0) still_since_ = t_;
  if (steps_ % (std::max(1, p_.rate / 20) * track_every_) == 0) {
    track_truth_.push_back(truth());
    track_odom_.push_back(odom_);
    // Bounded memory on a run of any length: past the cap, every other pose goes and the interval doubles.
    if (track_truth_.size() >= kTrackCap) {
      for (auto* t : {&track_truth_, &track_odom_}) {
        std::size_t k = 0;
        for (std::size_t i = 0; i < t->size(); i += 2) (*t)[k++] = (*t)[i];
        t->resize(k);
      }
      track_every_ *= 2;
    }
  }
}

std::vector<Primitive> DiffDriveSim::primitives() const {
  std::vector<Primitive> out;
  auto pose_of = [](const btRigidBody* b, Primitive& p) {
    const btTransform& t = b->getCenterOfMassTransform();
    const btMatrix3x3& m = t.getBasis();
    p.R = cv::Matx33d(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]);
    p.p = cv::Vec3d(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z());
  };
  Primitive body;
  body.kind = Primitive::Cylinder;
  body.size = {p_.body_radius, p_.body_height, 2};
  body.color = cv::Scalar(70, 70, 75);  // the Kobuki's dark shell
  pose_of(w_->chassis, body);
  out.push_back(body);
  Primitive top = body;  // the TurtleBot's plate, lighter, and a marker at the front
  top.size = {p_.body_radius * 0.96, 0.008, 2};
  top.p = body.p + body.R * cv::Vec3d(0, 0, p_.body_height / 2 + 0.004);
  top.color = cv::Scalar(200, 200, 200);
  out.push_back(top);
  Primitive nose;
  nose.kind = Primitive::Box;
  nose.size = {0.05, 0.10, 0.012};
  nose.R = body.R;
  nose.p = body.p + body.R * cv::Vec3d(p_.body_radius * 0.7, 0, p_.body_height / 2 + 0.012);
  nose.color = cv::Scalar(40, 140, 230);
  out.push_back(nose);
  for (const btRigidBody* w : {w_->left, w_->right}) {
    Primitive wheel;
    wheel.kind = Primitive::Cylinder;
    wheel.size = {p_.wheel_radius, 0.02, 1};
    wheel.color = cv::Scalar(30, 30, 30);
    pose_of(w, wheel);
    // The wheel's collider is a sphere: draw the chassis-aligned disc it stands for.
    wheel.R = body.R;
    out.push_back(wheel);
  }
  return out;
}

Pose2 DiffDriveSim::truth() const {
  const btTransform tr = w_->chassis->getCenterOfMassTransform();
  return {t_, tr.getOrigin().x(), tr.getOrigin().y(), yaw_of(tr)};
}
Pose2 DiffDriveSim::odometry() const { return odom_; }
double DiffDriveSim::speed() const {
  const btVector3 fwd = w_->chassis->getWorldTransform().getBasis() * btVector3(1, 0, 0);
  return w_->chassis->getLinearVelocity().dot(fwd);
}
double DiffDriveSim::turn_rate() const { return w_->chassis->getAngularVelocity().z(); }

std::vector<Pose2> commanded_path(const std::vector<CommandMark>& commands, double t_end, double dt) {
  std::vector<Pose2> out;
  Pose2 p;
  out.push_back(p);
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const CommandMark& c = commands[i];
    const double until = i + 1 < commands.size() ? commands[i + 1].t : t_end;
    double turned = 0;
    for (double t = std::max(c.t, p.t); t < until; t += dt) {
      const double h = std::min(dt, until - t);
      double w = c.w;
      if (c.max_turn > 0 && std::abs(turned) >= c.max_turn) w = 0;
      p.x += c.v * std::cos(p.theta) * h;
      p.y += c.v * std::sin(p.theta) * h;
      p.theta += w * h;
      turned += w * h;
      p.t = t + h;
      out.push_back(p);
    }
  }
  return out;
}

bool write_trajectory_plot(const std::string& path, const std::vector<Pose2>& truth, const std::vector<Pose2>& odom,
                           const std::string& title, const std::vector<CommandMark>& commands) {
  // A square plot area with the axes' ticks and labels in the margins, and a panel on the right for the legend
  // and the command list.
  const int P = 640, L = 70, T = 50, B = 60, R = 320;
  const int W = L + P + R, H = T + P + B;
  const double t_end = truth.empty() ? 0 : truth.back().t;
  const std::vector<Pose2> planned = commanded_path(commands, t_end);
  double x0 = -0.5, x1 = 0.5, y0 = -0.5, y1 = 0.5;
  for (const auto* tr : {&truth, &odom, &planned})
    for (const auto& p : *tr) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double span = std::max(x1 - x0, y1 - y0) * 1.12, cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const double k = P / span, left = cx - span / 2, bottom = cy - span / 2;
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(L + (x - left) * k)), static_cast<int>(std::lround(T + P - (y - bottom) * k)));
  };
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar grid(230, 230, 230), ink(60, 60, 60);
  const double step = span > 8 ? 2.0 : span > 3 ? 1.0 : span > 1.2 ? 0.5 : span > 0.6 ? 0.2 : 0.1;
  auto text = [&](const std::string& s, cv::Point at, double scale, const cv::Scalar& c, int thick = 1) {
    cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, c, thick, cv::LINE_AA);
  };
  auto width_of = [](const std::string& s, double scale) {
    int base = 0;
    return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base).width;
  };
  for (double g = std::ceil(left / step) * step; g <= left + span + 1e-9; g += step) {
    const cv::Point a = px(g, bottom), b = px(g, bottom + span);
    cv::line(img, a, b, grid, 1);
    cv::line(img, a, a + cv::Point(0, 5), ink, 1);
    const std::string s = cv::format("%.1f", std::abs(g) < 1e-9 ? 0.0 : g);
    text(s, a + cv::Point(-width_of(s, 0.42) / 2, 20), 0.42, ink);
  }
  for (double g = std::ceil(bottom / step) * step; g <= bottom + span + 1e-9; g += step) {
    const cv::Point a = px(left, g), b = px(left + span, g);
    cv::line(img, a, b, grid, 1);
    cv::line(img, a, a - cv::Point(5, 0), ink, 1);
    const std::string s = cv::format("%.1f", std::abs(g) < 1e-9 ? 0.0 : g);
    text(s, a + cv::Point(-10 - width_of(s, 0.42), 5), 0.42, ink);
  }
  cv::rectangle(img, {L, T}, {L + P, T + P}, ink, 1);
  text("x (m)", {L + P / 2 - 20, T + P + 48}, 0.5, ink);
  text("y", {12, T + P / 2 - 8}, 0.5, ink);
  text("(m)", {8, T + P / 2 + 12}, 0.5, ink);
  // The lines: the ground truth (wide, light), the commanded path over it (dashed grey), the odometry on top (thin).
  const cv::Scalar c_plan(110, 110, 110), c_truth(235, 170, 110), c_odom(40, 40, 200);
  auto draw = [&](const std::vector<Pose2>& tr, const cv::Scalar& c, int thick) {
    for (std::size_t i = 1; i < tr.size(); ++i) cv::line(img, px(tr[i - 1].x, tr[i - 1].y), px(tr[i].x, tr[i].y), c, thick, cv::LINE_AA);
  };
  draw(truth, c_truth, 7);
  // Dashes of about 8 px, whatever the path's sampling.
  double run = 0;
  for (std::size_t i = 1; i < planned.size(); ++i) {
    const cv::Point a = px(planned[i - 1].x, planned[i - 1].y), b = px(planned[i].x, planned[i].y);
    if (std::fmod(run, 16.0) < 8.0) cv::line(img, a, b, c_plan, 2, cv::LINE_AA);
    run += std::hypot(b.x - a.x, b.y - a.y);
  }
  draw(odom, c_odom, 1);
  if (!truth.empty()) {
    cv::circle(img, px(truth.front().x, truth.front().y), 13, cv::Scalar(60, 170, 60), 3, cv::LINE_AA);
    const Pose2& e = truth.back();
    const double len = 0.06 * span;
    cv::arrowedLine(img, px(e.x, e.y), px(e.x + len * std::cos(e.theta), e.y + len * std::sin(e.theta)), cv::Scalar(0, 0, 0), 2,
                    cv::LINE_AA, 0, 0.35);
  }
  // A numbered marker where each command began, on the true path.
  auto pose_at = [&](double t) {
    if (truth.empty()) return Pose2{};
    auto it = std::lower_bound(truth.begin(), truth.end(), t, [](const Pose2& p, double v) { return p.t < v; });
    return it == truth.end() ? truth.back() : *it;
  };
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const Pose2 p = pose_at(commands[i].t);
    const cv::Point at = px(p.x, p.y);
    cv::circle(img, at, 9, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
    cv::circle(img, at, 9, ink, 1, cv::LINE_AA);
    const std::string n = std::to_string(i + 1);
    text(n, at + cv::Point(-width_of(n, 0.38) / 2, 5), 0.38, ink);
  }
  // The panel: title, legend, commands.
  const int X = L + P + 20;
  text(title, {L, 30}, 0.6, cv::Scalar(0, 0, 0));
  int y = T + 10;
  auto legend = [&](const cv::Scalar& c, int thick, const std::string& what) {
    cv::line(img, {X, y}, {X + 30, y}, c, thick, cv::LINE_AA);
    text(what, {X + 40, y + 5}, 0.45, ink);
    y += 24;
  };
  legend(c_truth, 7, "ground truth");
  legend(c_odom, 1, "odometry (wheel encoders)");
  legend(c_plan, 2, "commanded path (ideal robot)");
  cv::circle(img, {X + 15, y}, 8, cv::Scalar(60, 170, 60), 3, cv::LINE_AA);
  text("start; arrow: end, heading", {X + 40, y + 5}, 0.45, ink);
  y += 34;
  if (!commands.empty()) {
    text("commands (t: action)", {X, y}, 0.5, cv::Scalar(0, 0, 0));
    y += 22;
    for (std::size_t i = 0; i < commands.size() && y < H - 10; ++i, y += 20)
      text(cv::format("%zu  %.1f s: %s", i + 1, commands[i].t, commands[i].action.c_str()), {X, y}, 0.42, ink);
  }
  text(cv::format("grid %.1f m", step), {L + P - 80, T + P + 48}, 0.42, ink);
  try {
    return media::write(path, img);  // cv::imwrite, imgcodecs loaded on first use
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace gf::robots
