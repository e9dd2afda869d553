#pragma once
/// \file posture.hpp
/// A named joint-space posture over some chains, and its mirror image.

#include <taskmatrix/core/robot_model.hpp>

#include <string>
#include <vector>

namespace taskmatrix {

/// Target positions for the joints of some chains (`wave-ready` for the right arm).
template <class R>
struct Posture {
  std::string name;         ///< posture name
  ChainSet chains;          ///< the chains it covers
  std::vector<int> joints;  ///< the joints it sets, in joint-vector indices
  JointVector<R> position;  ///< full-size vector; only the entries of `joints` are meaningful

  /// Sets the posture's joints in the full joint vector `q`; other entries are left as they are.
  template <class Derived>
  void apply_to(Eigen::MatrixBase<Derived>& q) const {
    for (int joint : joints) q(joint) = position(joint);
  }
};

/// The same posture on the mirrored chains (a right-arm posture becomes a left-arm one).
/// Throws ModelError when a chain has no mirror image.
template <class R>
Posture<R> mirror_posture(const RobotModel<R>& model, const Posture<R>& posture) {
  Posture<R> out;
  out.name = posture.name;
  out.chains = model.mirror.mirror_chains(model.chains, posture.chains);
  out.position = posture.position;
  model.mirror.apply(posture.joints, posture.position, out.position);
  for (int joint : posture.joints) out.joints.push_back(model.mirror.partner(joint));
  return out;
}

/// Builds a posture from joint values by name; throws ModelError on an unknown joint.
template <class R>
Posture<R> make_posture(const RobotModel<R>& model, std::string name, ChainSet chains,
                        const std::vector<std::pair<std::string, double>>& values) {
  Posture<R> posture;
  posture.name = std::move(name);
  posture.chains = chains;
  posture.position = model.constant(0);
  for (const auto& [joint, value] : values) {
    const int index = model.joint_index(joint);
    posture.joints.push_back(index);
    posture.position(index) = static_cast<robot_scalar<R>>(value);
  }
  return posture;
}

}  // namespace taskmatrix
