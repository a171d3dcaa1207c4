#include "workers/sim/pivoting_scene.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>

#include "core/tasks/pivoting_rules.h"

namespace btrl::sim {

namespace piv = tasks::pivoting;

// Everything Bullet; rebuilt on every Reset (see the header for why).
struct PivotingScene::Bullet {
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::unique_ptr<btBoxShape> table_shape, wall_shape, box_shape;
  std::unique_ptr<btSphereShape> finger_shape;
  std::unique_ptr<btRigidBody> table, wall, box, finger;

  ~Bullet() {
    for (btRigidBody* b : {finger.get(), box.get(), wall.get(), table.get()}) {
      if (b != nullptr && world != nullptr) world->removeRigidBody(b);
    }
  }
};

namespace {

std::unique_ptr<btRigidBody> MakeBody(btCollisionShape* shape, double mass, btVector3 origin,
                                      double friction) {
  btVector3 inertia(0, 0, 0);
  if (mass > 0) shape->calculateLocalInertia(mass, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
  info.m_startWorldTransform.setIdentity();
  info.m_startWorldTransform.setOrigin(origin);
  info.m_friction = friction;
  info.m_restitution = 0;
  info.m_linearDamping = 0;
  info.m_angularDamping = 0;
  return std::make_unique<btRigidBody>(info);
}

}  // namespace

PivotingScene::PivotingScene(PivotingPhysics physics) : physics_(physics) {
  Reset(piv::kBoxLengths[8], piv::BoxMass(piv::kBoxLengths[8]), {piv::kStartX, piv::kStartZ});
}

PivotingScene::~PivotingScene() = default;

void PivotingScene::Reset(double length, double mass, robot::Vec2 finger) {
  bullet_.reset();
  auto b = std::make_unique<Bullet>();
  b->config = std::make_unique<btDefaultCollisionConfiguration>();
  b->dispatcher = std::make_unique<btCollisionDispatcher>(b->config.get());
  b->broadphase = std::make_unique<btDbvtBroadphase>();
  b->solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  b->world = std::make_unique<btDiscreteDynamicsWorld>(b->dispatcher.get(), b->broadphase.get(),
                                                       b->solver.get(), b->config.get());
  b->world->setGravity(btVector3(0, 0, -9.81));
  b->world->getSolverInfo().m_numIterations = physics_.solver_iterations;

  // Table: top face at z = 0. Wall: face at x = kWallX.
  b->table_shape = std::make_unique<btBoxShape>(btVector3(1.0, 0.5, 0.05));
  b->table_shape->setMargin(physics_.margin);
  b->table = MakeBody(b->table_shape.get(), 0, btVector3(0.2, 0, -0.05), physics_.table_friction);
  b->wall_shape = std::make_unique<btBoxShape>(btVector3(0.05, 0.5, 0.5));
  b->wall_shape->setMargin(physics_.margin);
  b->wall = MakeBody(b->wall_shape.get(), 0, btVector3(piv::kWallX + 0.05, 0, 0.5),
                     physics_.wall_friction);

  // The box, flat, 0.1 mm from the wall so it starts without penetration. btBoxShape keeps its
  // outer extents when the margin changes (the margin rounds the corners inside them).
  b->box_shape = std::make_unique<btBoxShape>(
      btVector3(length / 2, piv::kBoxDepth / 2, piv::kBoxHeight / 2));
  b->box_shape->setMargin(physics_.margin);
  b->box = MakeBody(b->box_shape.get(), mass,
                    btVector3(piv::kWallX - 1e-4 - length / 2, 0, piv::kBoxHeight / 2),
                    physics_.box_friction);
  b->box->setLinearFactor(btVector3(1, 0, 1));
  b->box->setAngularFactor(btVector3(0, 1, 0));
  b->box->setActivationState(DISABLE_DEACTIVATION);

  b->finger_shape = std::make_unique<btSphereShape>(piv::kFingerRadius);
  b->finger = MakeBody(b->finger_shape.get(), physics_.finger_mass, btVector3(finger.x, 0, finger.z),
                       physics_.finger_friction);
  b->finger->setLinearFactor(btVector3(1, 0, 1));
  b->finger->setAngularFactor(btVector3(0, 0, 0));
  b->finger->setActivationState(DISABLE_DEACTIVATION);
  b->finger->setFlags(b->finger->getFlags() | BT_DISABLE_WORLD_GRAVITY);

  for (btRigidBody* body : {b->table.get(), b->wall.get(), b->box.get(), b->finger.get()}) {
    b->world->addRigidBody(body);
  }
  b->finger->setGravity(btVector3(0, 0, 0));  // gravity-compensated end-effector
  bullet_ = std::move(b);

  command_ = robot::CartesianCommand{.goal = finger};
  force_ = {};
  micros_ = 0;
}

void PivotingScene::Step() {
  btRigidBody& f = *bullet_->finger;
  const btVector3 p = f.getCenterOfMassPosition();
  const btVector3 v = f.getLinearVelocity();
  const double m = physics_.finger_mass;
  auto axis = [&](double goal, double x, double vel, double k) {
    const double force = k * (goal - x) - 2.0 * std::sqrt(k * m) * vel;
    return std::clamp(force, -physics_.max_control_force, physics_.max_control_force);
  };
  f.applyCentralForce(btVector3(axis(command_.goal.x, p.x(), v.x(), command_.stiffness.x), 0,
                                axis(command_.goal.z, p.z(), v.z(), command_.stiffness.z)));
  bullet_->world->stepSimulation(physics_.dt, 0);
  micros_ += static_cast<int64_t>(std::llround(physics_.dt * 1e6));
  MeasureContactForce();
}

void PivotingScene::MeasureContactForce() {
  btVector3 impulse(0, 0, 0);
  btDispatcher* d = bullet_->world->getDispatcher();
  const btCollisionObject* finger = bullet_->finger.get();
  for (int i = 0; i < d->getNumManifolds(); ++i) {
    const btPersistentManifold* m = d->getManifoldByIndexInternal(i);
    double sign = 0;
    if (m->getBody0() == finger) sign = 1;   // impulses act on body 0 along +normal (on B)
    if (m->getBody1() == finger) sign = -1;
    if (sign == 0) continue;
    for (int j = 0; j < m->getNumContacts(); ++j) {
      const btManifoldPoint& pt = m->getContactPoint(j);
      impulse += sign * (pt.m_normalWorldOnB * pt.getAppliedImpulse() +
                         pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                         pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2);
    }
  }
  const double a = physics_.dt / (physics_.force_filter_tau + physics_.dt);
  force_.x += a * (impulse.x() / physics_.dt - force_.x);
  force_.z += a * (impulse.z() / physics_.dt - force_.z);
}

double PivotingScene::box_tilt() const {
  // The box's local x axis is (cos t, 0, -sin t) after a turn t about y; its far end (local -x,
  // away from the wall) rises for t > 0.
  const btVector3 ax = bullet_->box->getWorldTransform().getBasis().getColumn(0);
  return std::atan2(-ax.z(), ax.x());
}

robot::Vec2 PivotingScene::box_centre() const {
  const btVector3 c = bullet_->box->getCenterOfMassPosition();
  return {c.x(), c.z()};
}

StatusOr<robot::RobotState> PivotingScene::State() { return Measure(); }

robot::RobotState PivotingScene::Measure() const {
  const btRigidBody& f = *bullet_->finger;
  robot::RobotState s;
  s.position = {f.getCenterOfMassPosition().x(), f.getCenterOfMassPosition().z()};
  s.velocity = {f.getLinearVelocity().x(), f.getLinearVelocity().z()};
  s.force = force_;
  s.stamp_micros = micros_;
  return s;
}

Status PivotingScene::Command(const robot::CartesianCommand& command) {
  command_ = command;
  return Status::Ok();
}

void PivotingScene::Stop() {
  const btVector3 p = bullet_->finger->getCenterOfMassPosition();
  command_.goal = {p.x(), p.z()};
}

}  // namespace btrl::sim
