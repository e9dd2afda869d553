#pragma once
/// \file bvh.hpp
/// Motion capture in the BVH format (Biovision Hierarchy, the standard text format of capture
/// systems and animation tools): a skeleton of joints with offsets and rotation channels, and the
/// frames that drive them. io::read_bvh reads one; retarget_bvh (motion/retarget.hpp) turns one
/// into a robot's trajectory set.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <string>
#include <vector>

namespace taskmatrix {

/// One channel of a BVH joint: a translation or a rotation (in degrees) about one axis of the
/// joint's frame.
enum class BvhChannel { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

/// The BVH spelling of a channel (`Zrotation`).
inline const char* bvh_channel_name(BvhChannel channel) noexcept {
  switch (channel) {
    case BvhChannel::x_position:
      return "Xposition";
    case BvhChannel::y_position:
      return "Yposition";
    case BvhChannel::z_position:
      return "Zposition";
    case BvhChannel::x_rotation:
      return "Xrotation";
    case BvhChannel::y_rotation:
      return "Yrotation";
    case BvhChannel::z_rotation:
      return "Zrotation";
  }
  return "?";
}

/// One joint of a BVH skeleton (an `End Site` is not a joint: it is the end offset of its parent).
struct BvhJoint {
  std::string name;                  ///< its name, unique in the file (`RightForeArm`)
  int parent = -1;                   ///< index of its parent joint, -1 for the root
  Eigen::Vector3d offset{0, 0, 0};   ///< its origin in the parent's frame, in the file's length unit
  std::vector<BvhChannel> channels;  ///< its channels, in the order the frames give them
  int first_channel = 0;             ///< index of its first channel in a frame
  int line = 0;                      ///< the line of its ROOT or JOINT keyword
};

/// A BVH file read whole: the skeleton, the frame period and every frame's channel values.
struct BvhMotion {
  std::string file;              ///< the file it was read from (for messages)
  std::vector<BvhJoint> joints;  ///< joints in file order; the root first
  double frame_time = 0;         ///< seconds between frames (> 0)
  int channel_count = 0;         ///< channels per frame (the sum over the joints)
  /// Every frame's values, frame after frame: frame `f`'s channel `c` is values[f * channel_count + c].
  std::vector<double> values;

  /// Number of frames.
  std::size_t frames() const noexcept {
    return channel_count > 0 ? values.size() / static_cast<std::size_t>(channel_count) : 0;
  }
  /// The clip's length in seconds: (frames - 1) periods.
  double duration() const noexcept { return frames() > 1 ? static_cast<double>(frames() - 1) * frame_time : 0.0; }
  /// The index of the joint called `name`, or -1.
  int find(const std::string& name) const noexcept {
    for (std::size_t i = 0; i < joints.size(); ++i)
      if (joints[i].name == name) return static_cast<int>(i);
    return -1;
  }
  /// Joint `joint`'s rotation in frame `frame`, relative to its parent's frame: the product of its
  /// rotation channels in the order it lists them (the BVH convention), identity without any.
  Eigen::Matrix3d local_rotation(std::size_t frame, int joint) const noexcept {
    return rotation_of(joints[static_cast<std::size_t>(joint)],
                       values.data() + frame * static_cast<std::size_t>(channel_count));
  }
  /// `joint`'s rotation for one frame's channel values `row` (channel_count of them), as
  /// local_rotation(). Allocation-free.
  static Eigen::Matrix3d rotation_of(const BvhJoint& joint, const double* row) noexcept {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const double angle = row[joint.first_channel + static_cast<int>(c)] * 3.14159265358979323846 / 180.0;
      switch (joint.channels[c]) {
        case BvhChannel::x_rotation:
          rotation = rotation * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX());
          break;
        case BvhChannel::y_rotation:
          rotation = rotation * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY());
          break;
        case BvhChannel::z_rotation:
          rotation = rotation * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ());
          break;
        default:
          break;
      }
    }
    return rotation;
  }
};

}  // namespace taskmatrix
