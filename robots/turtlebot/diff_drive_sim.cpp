#include "diff_drive_sim.hpp"

#include <algorithm>
#include <cmath>

#include <btBulletDynamicsCommon.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace gf::robots {

namespace {
double approach(double cur, double target, double max_delta) {
  if (target > cur) return std::min(target, cur + max_delta);
  return std::max(target, cur - max_delta);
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
  v_ = approach(v_, tv, p_.accel_linear * dt);
  w_ = approach(w_, tw, p_.accel_angular * dt);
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
  while (t_ + dt <= t + 1e-12) step();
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
  if (steps_ % std::max(1, p_.rate / 20) == 0) {
    track_truth_.push_back(truth());
    track_odom_.push_back(odom_);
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

bool write_trajectory_plot(const std::string& path, const std::vector<Pose2>& truth, const std::vector<Pose2>& odom,
                           const std::string& title) {
  const int W = 800, H = 800, M = 60;
  double x0 = -0.5, x1 = 0.5, y0 = -0.5, y1 = 0.5;
  for (const auto* tr : {&truth, &odom})
    for (const auto& p : *tr) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double span = std::max(x1 - x0, y1 - y0) * 1.1, cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const double k = (W - 2 * M) / span;
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(W / 2 + (x - cx) * k)), static_cast<int>(std::lround(H / 2 - (y - cy) * k)));
  };
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const double step = span > 8 ? 2.0 : span > 3 ? 1.0 : span > 1.2 ? 0.5 : 0.1;
  for (double g = std::floor((cx - span / 2) / step) * step; g <= cx + span / 2; g += step) {
    cv::line(img, px(g, cy - span), px(g, cy + span), cv::Scalar(228, 228, 228), 1);
    cv::putText(img, cv::format("%.1f", g), px(g, cy - span / 2) + cv::Point(2, -4), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  }
  for (double g = std::floor((cy - span / 2) / step) * step; g <= cy + span / 2; g += step) {
    cv::line(img, px(cx - span, g), px(cx + span, g), cv::Scalar(228, 228, 228), 1);
    cv::putText(img, cv::format("%.1f", g), px(cx - span / 2, g) + cv::Point(4, -2), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  }
  auto draw = [&](const std::vector<Pose2>& tr, const cv::Scalar& c, int thick) {
    for (std::size_t i = 1; i < tr.size(); ++i) cv::line(img, px(tr[i - 1].x, tr[i - 1].y), px(tr[i].x, tr[i].y), c, thick, cv::LINE_AA);
  };
  draw(odom, cv::Scalar(40, 40, 220), 1);
  draw(truth, cv::Scalar(200, 90, 20), 2);
  if (!truth.empty()) {
    cv::circle(img, px(truth.front().x, truth.front().y), 7, cv::Scalar(60, 170, 60), cv::FILLED, cv::LINE_AA);
    const Pose2& e = truth.back();
    const cv::Point a = px(e.x, e.y), b = px(e.x + 0.15 * span / 4 * std::cos(e.theta), e.y + 0.15 * span / 4 * std::sin(e.theta));
    cv::arrowedLine(img, a, b, cv::Scalar(0, 0, 0), 2, cv::LINE_AA, 0, 0.4);
  }
  cv::putText(img, title, {M, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, "ground truth", {M, H - 38}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(200, 90, 20), 1, cv::LINE_AA);
  cv::putText(img, "odometry (wheel encoders)", {M, H - 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(40, 40, 220), 1, cv::LINE_AA);
  cv::putText(img, cv::format("grid %.1f m; start = green dot, end = arrow", step), {W - 330, H - 18}, cv::FONT_HERSHEY_SIMPLEX,
              0.45, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  try {
    return cv::imwrite(path, img);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace gf::robots
