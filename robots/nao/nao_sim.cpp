#include "nao_sim.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

namespace gf::robots::nao {

namespace {
constexpr int kGround = 1, kRobot = 2;

btVector3 bt(const Vec3& v) { return btVector3(static_cast<btScalar>(v[0]), static_cast<btScalar>(v[1]), static_cast<btScalar>(v[2])); }
Vec3 vec(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btMatrix3x3 bt(const Mat3& m) {
  return btMatrix3x3(static_cast<btScalar>(m(0, 0)), static_cast<btScalar>(m(0, 1)), static_cast<btScalar>(m(0, 2)),
                     static_cast<btScalar>(m(1, 0)), static_cast<btScalar>(m(1, 1)), static_cast<btScalar>(m(1, 2)),
                     static_cast<btScalar>(m(2, 0)), static_cast<btScalar>(m(2, 1)), static_cast<btScalar>(m(2, 2)));
}
Mat3 mat(const btMatrix3x3& m) {
  return {m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]};
}

btCollisionShape* make_shape(const Shape& s) {
  btCollisionShape* c = nullptr;
  switch (s.kind) {
    case Shape::Box: c = new btBoxShape(bt(s.box * 0.5)); break;
    case Shape::Capsule: {
      const auto r = static_cast<btScalar>(s.radius), h = static_cast<btScalar>(s.length);
      if (s.axis == 0) c = new btCapsuleShapeX(r, h);
      else if (s.axis == 1) c = new btCapsuleShape(r, h);
      else c = new btCapsuleShapeZ(r, h);
      break;
    }
    case Shape::Sphere: c = new btSphereShape(static_cast<btScalar>(s.radius)); break;
  }
  if (s.kind == Shape::Box) c->setMargin(0.001f);
  return c;
}
}  // namespace

struct NaoSim::World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::unique_ptr<btBoxShape> ground_shape;
  std::unique_ptr<btCollisionObject> ground;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::vector<btMultiBodyJointMotor*> motors;  ///< per link (index 0 unused)
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;

  void clear_robot() {
    for (auto& c : constraints) world.removeMultiBodyConstraint(c.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    if (body) world.removeMultiBody(body.get());
    constraints.clear();
    colliders.clear();
    shapes.clear();
    motors.clear();
    body.reset();
  }
  ~World() {
    clear_robot();
    if (ground) world.removeCollisionObject(ground.get());
  }
};

NaoSim::NaoSim(const Model& model, const SimParams& p, const std::string& posture)
    : model_(model), p_(p), w_(std::make_unique<World>()) {
  // One value per motor: every joint of a shared motor (HipYawPitch) follows the first joint that names it.
  std::map<std::string, std::size_t> first;
  motor_source_.resize(model_.links.size(), 0);
  for (std::size_t i = 1; i < model_.links.size(); ++i) motor_source_[i] = first.emplace(model_.links[i].motor, i).first->second;
  World& w = *w_;
  w.world.setGravity(btVector3(0, 0, -9.81f));
  w.world.getSolverInfo().m_numIterations = p_.iterations;
  w.world.getSolverInfo().m_leastSquaresResidualThreshold = static_cast<btScalar>(p_.residual);
  w.ground_shape = std::make_unique<btBoxShape>(btVector3(50, 50, 0.5f));
  w.ground_shape->setMargin(0.001f);
  w.ground = std::make_unique<btCollisionObject>();
  w.ground->setCollisionShape(w.ground_shape.get());
  w.ground->setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.5f)));
  w.ground->setFriction(static_cast<btScalar>(p_.friction));
  w.ground->setRestitution(0);
  w.world.addCollisionObject(w.ground.get(), kGround, kRobot);
  build(posture, 0, 0, 0);
}

NaoSim::~NaoSim() = default;

void NaoSim::reset(double x, double y, double yaw, const std::string& posture) {
  w_->clear_robot();
  diverged_ = false;
  build(posture, x, y, yaw);
}

void NaoSim::build(const std::string& posture, double x, double y, double yaw) {
  World& w = *w_;
  const std::size_t n = model_.links.size();
  auto scale = [&](std::size_t i) { return p_.mass_scale.size() == n ? p_.mass_scale[i] : 1.0; };
  const Link& base = model_.links[0];
  w.body = std::make_unique<btMultiBody>(static_cast<int>(n - 1), static_cast<btScalar>(base.mass * scale(0)),
                                         bt(base.inertia * scale(0)), false, false);
  btMultiBody* mb = w.body.get();
  for (std::size_t i = 1; i < n; ++i) {
    const Link& l = model_.links[i];
    const Link& parent = model_.links[static_cast<std::size_t>(l.parent_index)];
    mb->setupRevolute(static_cast<int>(i - 1), static_cast<btScalar>(l.mass * scale(i)), bt(l.inertia * scale(i)),
                      l.parent_index - 1, btQuaternion::getIdentity(), bt(l.axis), bt(l.origin - parent.shape.at),
                      bt(l.shape.at), true);
  }
  mb->finalizeMultiDof();
  mb->setHasSelfCollision(false);
  mb->setCanSleep(false);

  // Place it: feet flat on the ground, facing `yaw`.
  const std::vector<double> q = model_.posture(posture);
  const auto fk = forward_kinematics(model_, q);
  double low = 1e9;
  for (std::size_t i = 0; i < n; ++i) {
    const Shape& s = model_.links[i].shape;
    if (!s.collide) continue;
    const double half = s.kind == Shape::Box ? s.box[2] / 2 : s.radius;
    low = std::min(low, (fk[i] * s.at)[2] - half);
  }
  const Pose3 torso{rot_z(yaw), Vec3(x, y, -low)};
  const Vec3 com0 = torso * base.shape.at;
  mb->setBasePos(bt(com0));
  btQuaternion rot;
  bt(torso.R).getRotation(rot);
  mb->setWorldToBaseRot(rot.inverse());
  for (std::size_t i = 1; i < n; ++i) mb->setJointPos(static_cast<int>(i - 1), static_cast<btScalar>(q[i]));
  w.world.addMultiBody(mb);

  // A collider on every link (a motor whose link and parent have none is never solved).
  for (std::size_t i = 0; i < n; ++i) {
    const Link& l = model_.links[i];
    w.shapes.emplace_back(make_shape(l.shape));
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb, static_cast<int>(i) - 1);
    col->setCollisionShape(w.shapes.back().get());
    col->setFriction(1);
    col->setRestitution(0);
    const Pose3 at = torso * fk[i] * Pose3{Mat3::eye(), l.shape.at};
    col->setWorldTransform(btTransform(bt(at.R), bt(at.p)));
    w.world.addCollisionObject(col.get(), kRobot, l.shape.collide ? kGround : 0);
    if (i == 0) mb->setBaseCollider(col.get());
    else mb->getLink(static_cast<int>(i) - 1).m_collider = col.get();
    w.colliders.push_back(std::move(col));
  }
  mb->forwardKinematics(w.scratch_q, w.scratch_m);
  mb->updateCollisionObjectWorldTransforms(w.scratch_q, w.scratch_m);

  // Motors and limits.
  w.motors.assign(n, nullptr);
  const double dt = 1.0 / p_.rate;
  for (std::size_t i = 1; i < n; ++i) {
    const Link& l = model_.links[i];
    auto* m = new btMultiBodyJointMotor(mb, static_cast<int>(i - 1), 0, static_cast<btScalar>(l.effort * dt));
    m->setPositionTarget(static_cast<btScalar>(q[i]), static_cast<btScalar>(p_.kp));
    m->setVelocityTarget(0, static_cast<btScalar>(p_.kd));
    w.constraints.emplace_back(m);
    w.world.addMultiBodyConstraint(m);
    w.motors[i] = m;
    if (p_.limits) {
    auto* lim = new btMultiBodyJointLimitConstraint(mb, static_cast<int>(i - 1), static_cast<btScalar>(l.lo),
                                                    static_cast<btScalar>(l.hi));
    w.constraints.emplace_back(lim);
    w.world.addMultiBodyConstraint(lim);
    }
  }
  target_ = q;
  target_vel_.assign(n, 0.0);
  contact_.assign(n, false);
}

void NaoSim::set_targets(const std::vector<double>& q, const std::vector<double>& qd) {
  const std::size_t n = model_.links.size();
  for (std::size_t i = 1; i < n && i < q.size(); ++i) {
    const Link& l = model_.links[i];
    const std::size_t src = motor_source_[i];
    target_[i] = std::clamp(q[src], l.lo, l.hi);
    target_vel_[i] = src < qd.size() ? std::clamp(qd[src], -l.velocity, l.velocity) : 0.0;
  }
}

void NaoSim::step() {
  World& w = *w_;
  for (std::size_t i = 1; i < w.motors.size(); ++i) {
    w.motors[i]->setPositionTarget(static_cast<btScalar>(target_[i]), static_cast<btScalar>(p_.kp));
    w.motors[i]->setVelocityTarget(static_cast<btScalar>(target_vel_[i]), static_cast<btScalar>(p_.kd));
  }
  t_ += 1.0 / p_.rate;
  if (diverged_) return;
  const auto dt = static_cast<btScalar>(1.0 / p_.rate);
  w.world.stepSimulation(dt, 0, dt);
  const btMultiBody& mb = *w.body;
  auto finite = [](const btVector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); };
  bool ok = finite(mb.getBasePos()) && finite(mb.getBaseVel()) && finite(mb.getBaseOmega());
  for (int i = 0; ok && i < mb.getNumLinks(); ++i) ok = std::isfinite(mb.getJointPos(i)) && std::isfinite(mb.getJointVel(i));
  if (!ok) {
    diverged_ = true;
    return;
  }
  read_contacts();
}

void NaoSim::read_contacts() {
  std::fill(contact_.begin(), contact_.end(), false);
  btCollisionDispatcher& d = w_->dispatcher;
  for (int i = 0; i < d.getNumManifolds(); ++i) {
    btPersistentManifold* m = d.getManifoldByIndexInternal(i);
    bool touching = false;
    for (int c = 0; c < m->getNumContacts(); ++c) touching = touching || m->getContactPoint(c).getDistance() < 0.002f;
    if (!touching) continue;
    for (const btCollisionObject* o : {m->getBody0(), m->getBody1()}) {
      if (auto* col = btMultiBodyLinkCollider::upcast(const_cast<btCollisionObject*>(o)))
        contact_[static_cast<std::size_t>(col->m_link + 1)] = true;
    }
  }
}

std::vector<double> NaoSim::joint_positions() const {
  std::vector<double> q(model_.links.size(), 0.0);
  for (std::size_t i = 1; i < q.size(); ++i) q[i] = w_->body->getJointPos(static_cast<int>(i - 1));
  return q;
}

Pose3 NaoSim::base_pose() const {
  const btMultiBody* mb = w_->body.get();
  const Mat3 R = mat(btMatrix3x3(mb->getWorldToBaseRot().inverse()));
  const Vec3 com = vec(mb->getBasePos());
  return {R, com - R * model_.links[0].shape.at};
}

void NaoSim::push(const Vec3& dv) { w_->body->setBaseVel(w_->body->getBaseVel() + bt(dv)); }

Vec3 NaoSim::base_velocity() const { return vec(w_->body->getBaseVel()); }

Vec3 NaoSim::centre_of_mass() const {
  Vec3 c{0, 0, 0};
  double total = 0;
  const std::size_t n = model_.links.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double m = (i == 0 ? w_->body->getBaseMass() : w_->body->getLink(static_cast<int>(i - 1)).m_mass);
    c += m * link_pose(static_cast<int>(i)).p;
    total += m;
  }
  return c * (1.0 / total);
}

double NaoSim::tilt() const {
  const Pose3 b = base_pose();
  return std::acos(std::clamp(b.R(2, 2), -1.0, 1.0));
}

Pose3 NaoSim::link_pose(int link) const {
  const btTransform& t = w_->colliders[static_cast<std::size_t>(link)]->getWorldTransform();
  return {mat(t.getBasis()), vec(t.getOrigin())};
}

std::vector<DrawShape> NaoSim::shapes() const {
  std::vector<DrawShape> out;
  for (std::size_t i = 0; i < model_.links.size(); ++i)
    out.push_back({link_pose(static_cast<int>(i)), model_.links[i].shape, static_cast<int>(i)});
  return out;
}

}  // namespace gf::robots::nao
