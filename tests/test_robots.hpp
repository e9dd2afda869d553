#pragma once
// The robots every robot-generic test runs on, loaded once per test executable.

// In the executables that link taskmatrix_demo_instances (its usage requirement defines this), the
// templates for these robots are compiled once there and declared extern here, before any use.
#ifdef TASKMATRIX_DEMO_INSTANCES
#include <taskmatrix_demo/instances.hpp>
#endif

#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>

#include <dualarm/dualarm.hpp>
#include <humanoid26/humanoid26.hpp>

#include <string>

namespace taskmatrix::test {

using robots::DualArm;
using robots::Humanoid26;

/// The robot's model, loaded from its files once.
template <class R>
const RobotModel<R>& model() {
  static const RobotModel<R> loaded = io::load_robot_model<R>();
  return loaded;
}

/// A posture file of the robot (`rest.xml`, `wave-posture.xml`, ...).
template <class R>
Posture<R> posture(const std::string& file) {
  return io::read_posture(model<R>(), io::robots_directory() + "/" + std::string(R::name) + "/postures/" + file);
}

/// A full joint vector at the posture in `file` (other joints at zero): `posture_vector<R>("rest.xml")`.
template <class R>
JointVector<R> posture_vector(const std::string& file) {
  const auto p = posture<R>(file);
  JointVector<R> q = model<R>().constant(0);
  p.apply_to(q);
  return q;
}

/// A deterministic pseudo-random configuration strictly inside the limits.
template <class R, class Rng>
JointVector<R> random_configuration(const RobotModel<R>& m, Rng& rng) {
  JointVector<R> q = m.constant(0);
  for (int i = 0; i < m.dof(); ++i) {
    const double lo = std::isfinite(m.lower(i)) ? m.lower(i) : -3.14159;
    const double hi = std::isfinite(m.upper(i)) ? m.upper(i) : 3.14159;
    const double u = static_cast<double>(rng() % 1000003) / 1000003.0;
    q(i) = lo + u * (hi - lo);
  }
  return q;
}

}  // namespace taskmatrix::test

/// The robots of robots/, for TEMPLATE_TEST_CASE.
#define TASKMATRIX_TEST_ROBOTS ::taskmatrix::robots::Humanoid26, ::taskmatrix::robots::DualArm
