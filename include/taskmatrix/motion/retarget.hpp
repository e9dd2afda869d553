#pragma once
/// \file retarget.hpp
/// Motion capture onto a robot (paper V, "motions originating from motion capture"): a BvhMapping
/// says which BVH joint drives which robot joints, about which axes of the BVH joint's frame, with
/// what offsets; retarget_bvh() samples the clip through it, keeps every position inside the
/// joint limits, and retimes the result to the velocity, acceleration and (given inverse dynamics)
/// effort limits. The result is an ordinary trajectory set: canned tasks play it, it mirrors.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/motion/bvh.hpp>
#include <taskmatrix/motion/retiming.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace taskmatrix {

/// The most way-points one retargeted trajectory may have (a 10-minute clip at 30 fps, every
/// frame): past it, sample the clip (`every`) or cut it.
inline constexpr std::size_t max_retarget_waypoints = 20000;

/// One BVH joint driving one to three robot joints.
struct BvhJointMap {
  std::string bvh;              ///< the BVH joint's name
  std::vector<int> joints;      ///< the robot joints it drives (joint-vector indices), 1 to 3
  std::vector<int> axes;        ///< per robot joint: the BVH frame axis, 0 = x, 1 = y, 2 = z (distinct)
  std::vector<double> signs;    ///< per robot joint: +1 or -1 (a `-x` axis)
  std::vector<double> offsets;  ///< per robot joint: added to the angle, radians
  int line = 0;                 ///< its line in the mapping file (0: built in C++)
};

/// What to do with a captured position outside a robot joint's limits.
enum class OutOfLimits {
  clamp,   ///< hold it at the limit (a human's range exceeds most robots'); counted in the result
  refuse,  ///< refuse the clip, naming the frame and the joint
};

/// How a BVH clip becomes a trajectory set of robot `R` (io::read_bvh_mapping reads one from XML).
template <class R>
struct BvhMapping {
  std::string name;                                    ///< the trajectory set's name (`wave`)
  std::string file;                                    ///< the mapping file, for messages (empty: built in C++)
  int line = 0;                                        ///< the line of its root element in that file
  ChainSet chains;                                     ///< the chains the set drives: each joint mapped or held
  std::vector<BvhJointMap> maps;                       ///< the mapped joints
  std::vector<std::pair<int, double>> holds;           ///< joints held at a position over the clip
  Interpolation interpolation = Interpolation::cubic;  ///< how the sampled frames are joined
  Boundary boundary = Boundary::rest;                  ///< periodic: the clip must end where it starts
  int every = 1;                                       ///< use every n-th frame as a way-point (the last always)
  OutOfLimits out_of_limits = OutOfLimits::clamp;      ///< positions past a limit
};

/// What retarget_bvh() made, and what it had to change.
template <class R>
struct RetargetResult {
  TrajectorySet<R> motion;  ///< the retargeted, retimed trajectory set
  double factor = 1;        ///< how many times slower than captured (>= 1), to keep the limits
  std::string limiting;     ///< which limit set the factor ("velocity of r_elbow"), empty if none
  std::size_t clamped = 0;  ///< way-point positions held at a joint limit
  double worst_excess = 0;  ///< the largest amount a captured position passed a limit, radians
  std::string worst_joint;  ///< the joint where it did
};

namespace detail {

// `angle` in [-pi, pi].
inline double wrap_angle(double angle) noexcept { return std::remainder(angle, 2 * 3.14159265358979323846); }
// `angle` plus the multiple of 2 pi that brings it nearest `previous`.
inline double unwrap_near(double angle, double previous) noexcept { return previous + wrap_angle(angle - previous); }

// Angles (about the map's signed axes, offsets not added) whose product R_a0 R_a1 R_a2 is
// `rotation`; of the two solutions the one nearest `previous` (or nearest zero for the first frame).
inline std::array<double, 3> map_angles(const BvhJointMap& map, const Eigen::Matrix3d& rotation,
                                        const std::array<double, 3>* previous) {
  std::array<double, 3> out{0, 0, 0};
  if (map.joints.size() == 1) {  // the twist of the rotation about the axis
    const Eigen::Quaterniond q(rotation);
    const double along = q.vec()(map.axes[0]);
    out[0] = map.signs[0] * wrap_angle(2 * std::atan2(along, q.w()));
    if (previous) out[0] = unwrap_near(out[0], (*previous)[0]);
    return out;
  }
  int axes[3] = {map.axes[0], map.axes[1], map.joints.size() == 3 ? map.axes[2] : 3 - map.axes[0] - map.axes[1]};
  const Eigen::Vector3d first = rotation.eulerAngles(axes[0], axes[1], axes[2]);
  const double pi = 3.14159265358979323846;
  const Eigen::Vector3d second(first[0] + pi, pi - first[1], first[2] + pi);  // the same rotation
  auto cost = [&](const Eigen::Vector3d& candidate) {
    double c = 0;
    for (std::size_t k = 0; k < map.joints.size(); ++k) {
      const double value = map.signs[k] * candidate[static_cast<Eigen::Index>(k)];
      c += std::abs(wrap_angle(value - (previous ? (*previous)[k] : 0.0)));
    }
    return c;
  };
  const Eigen::Vector3d& best = cost(first) <= cost(second) ? first : second;
  for (std::size_t k = 0; k < map.joints.size(); ++k) {
    const double value = map.signs[k] * best[static_cast<Eigen::Index>(k)];
    out[k] = previous ? unwrap_near(value, (*previous)[k]) : wrap_angle(value);
  }
  return out;
}

// What is wrong with `mapping`'s structure for `model` (empty when nothing), and the line of the
// map at fault (0: the mapping as a whole).
template <class R>
std::string mapping_problem(const RobotModel<R>& model, const BvhMapping<R>& mapping, int& line) {
  std::vector<int> seen;
  auto name_of = [&](int joint) { return "'" + model.joint_names[static_cast<std::size_t>(joint)] + "'"; };
  auto claim = [&](int joint) -> std::string {
    if (joint < 0 || joint >= model.dof()) return "joint index " + std::to_string(joint) + " is not the robot's";
    if (std::find(seen.begin(), seen.end(), joint) != seen.end()) return "joint " + name_of(joint) + " is driven twice";
    if (!(model.chains.chains_of_joint(joint) & mapping.chains).size())
      return "joint " + name_of(joint) + " is not in the mapping's chains";
    seen.push_back(joint);
    return {};
  };
  for (const BvhJointMap& map : mapping.maps) {
    line = map.line;
    const std::size_t n = map.joints.size();
    if (n < 1 || n > 3) return "a map drives one to three robot joints, not " + std::to_string(n);
    if (map.axes.size() != n || map.signs.size() != n || map.offsets.size() != n)
      return "a map needs one axis, sign and offset per robot joint";
    for (std::size_t k = 0; k < n; ++k) {
      if (map.axes[k] < 0 || map.axes[k] > 2) return "an axis is x, y or z";
      if (std::abs(map.signs[k]) != 1.0) return "a sign is +1 or -1";
      if (!std::isfinite(map.offsets[k])) return "an offset must be finite";
      for (std::size_t l = 0; l < k; ++l)
        if (map.axes[l] == map.axes[k]) return "the axes of one map must differ (an Euler decomposition)";
      const std::string problem = claim(map.joints[k]);
      if (!problem.empty()) return problem;
    }
  }
  line = 0;
  for (const auto& hold : mapping.holds) {
    const std::string problem = claim(hold.first);
    if (!problem.empty()) return problem;
    if (!(hold.second >= model.lower(hold.first) && hold.second <= model.upper(hold.first)))
      return "joint " + name_of(hold.first) + " is held outside its limits";
  }
  std::string missing;
  mapping.chains.for_each([&](ChainId id) {
    for (int joint : model.chains[id].joints)
      if (std::find(seen.begin(), seen.end(), joint) == seen.end() && missing.empty())
        missing = "joint " + name_of(joint) + " of chain '" + model.chains[id].name +
                  "' is neither mapped nor held: map it from a BVH joint, or add <hold joint=... position=...>";
  });
  if (missing.empty() && mapping.maps.empty()) return "the mapping maps no BVH joint: add a <map>";
  return missing;
}

// A ModelError for a mapping built in C++; a LoadError at the map's line (`line`), or at the
// mapping's root element (line 0), for one read from a file.
template <class R>
[[noreturn]] void retarget_fail(const BvhMapping<R>& mapping, int line, const std::string& message) {
  if (mapping.file.empty()) throw ModelError(message);
  throw LoadError(mapping.file, line > 0 ? line : mapping.line, line > 0 ? "map" : "bvh-mapping", message);
}

// Builds the trajectory, and where its spline swings past a limit between way-points (a clip
// clamped at a limit overshoots it), pulls the way-points of that stretch inside by the overshoot
// and builds it again; after 30 rounds, falls back to straight lines between the way-points
// (stop-at-waypoints), which stay inside. Samples as densely as retiming checks.
template <class R>
JointTrajectory<R> trajectory_inside_limits(const RobotModel<R>& model, const BvhMapping<R>& mapping,
                                            const std::vector<int>& joints, const std::vector<double>& times,
                                            typename JointTrajectory<R>::Matrix positions, int samples) {
  const Eigen::Index last = positions.cols() - 1;
  for (int round = 0; round < 30; ++round) {
    JointTrajectory<R> trajectory(mapping.chains, joints, times, positions, mapping.interpolation, mapping.boundary);
    JointVector<R> q = model.constant(0), qd = q, qdd = q;
    bool inside = true;
    for (std::size_t s = 0; s + 1 < times.size(); ++s) {
      std::vector<double> over(joints.size(), 0.0), under(joints.size(), 0.0);
      for (int k = 0; k <= samples; ++k) {
        trajectory.evaluate(times[s] + (times[s + 1] - times[s]) * k / samples, q, qd, qdd);
        for (std::size_t j = 0; j < joints.size(); ++j) {
          over[j] = std::max(over[j], static_cast<double>(q(joints[j]) - model.upper(joints[j])));
          under[j] = std::max(under[j], static_cast<double>(model.lower(joints[j]) - q(joints[j])));
        }
      }
      for (std::size_t j = 0; j < joints.size(); ++j) {
        if (over[j] <= 0 && under[j] <= 0) continue;
        inside = false;
        const auto row = static_cast<Eigen::Index>(j);
        for (const Eigen::Index c : {static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(s + 1)}) {
          auto& p = positions(row, c);
          p = static_cast<robot_scalar<R>>(static_cast<double>(p) - 1.5 * over[j] + 1.5 * under[j]);
          p = std::clamp(p, model.lower(joints[j]), model.upper(joints[j]));
          if (mapping.boundary == Boundary::periodic && (c == 0 || c == last)) positions(row, c == 0 ? last : 0) = p;
        }
      }
    }
    if (inside) return trajectory;
  }
  return JointTrajectory<R>(mapping.chains, joints, times, positions, Interpolation::stop_at_waypoints,
                            mapping.boundary);
}

}  // namespace detail

/// A mapping bound to one skeleton: turns a frame's channel values into robot joint positions,
/// frame after frame (unwrapped from the previous one). Made once (it checks the mapping and finds
/// its BVH joints, which may throw); map() is allocation-free, for a live stream.
template <class R>
class BvhFrameMapper {
public:
  /// Binds `mapping` to `skeleton`'s joints (its frames are not used). Throws LoadError at the
  /// mapping file's line (ModelError for a mapping built in C++) when the mapping does not fit
  /// `model` or names a joint the skeleton lacks.
  BvhFrameMapper(const RobotModel<R>& model, const BvhMotion& skeleton, const BvhMapping<R>& mapping)
      : mapping_(mapping) {
    int line = 0;
    const std::string problem = detail::mapping_problem(model, mapping, line);
    if (!problem.empty()) detail::retarget_fail(mapping, line, problem);
    for (const BvhJointMap& map : mapping.maps) {
      const int index = skeleton.find(map.bvh);
      if (index < 0)
        detail::retarget_fail(mapping, map.line,
                              "the capture " + skeleton.file + " has no joint '" + map.bvh + "' (its root is '" +
                                  (skeleton.joints.empty() ? std::string() : skeleton.joints[0].name) +
                                  "'): name one of its joints");
      bvh_joints_.push_back(skeleton.joints[static_cast<std::size_t>(index)]);
      joints_.insert(joints_.end(), map.joints.begin(), map.joints.end());
    }
    for (const auto& hold : mapping.holds) joints_.push_back(hold.first);
    channel_count_ = skeleton.channel_count;
    previous_.resize(mapping.maps.size());
  }

  /// The robot joints it gives positions for: the mapped ones in map order, then the held ones.
  const std::vector<int>& joints() const noexcept { return joints_; }
  /// The mapping.
  const BvhMapping<R>& mapping() const noexcept { return mapping_; }
  /// The channels a frame has (the skeleton's).
  int channel_count() const noexcept { return channel_count_; }

  /// The positions of joints() (radians, not clamped to limits) for one frame's channel values
  /// `row`, into `out` (joints().size() values). Each angle is unwrapped to the nearest of its
  /// previous frame's since the last reset(). Allocation-free.
  void map(const double* row, double* out) noexcept {
    std::size_t at = 0;
    for (std::size_t m = 0; m < mapping_.maps.size(); ++m) {
      const BvhJointMap& map = mapping_.maps[m];
      const std::array<double, 3> angles =
          detail::map_angles(map, BvhMotion::rotation_of(bvh_joints_[m], row), started_ ? &previous_[m] : nullptr);
      previous_[m] = angles;
      for (std::size_t k = 0; k < map.joints.size(); ++k) out[at++] = angles[k] + map.offsets[k];
    }
    for (const auto& hold : mapping_.holds) out[at++] = hold.second;
    started_ = true;
  }
  /// Forgets the previous frame (the next map() starts a new clip).
  void reset() noexcept { started_ = false; }

private:
  BvhMapping<R> mapping_;
  std::vector<BvhJoint> bvh_joints_;
  std::vector<int> joints_;
  int channel_count_ = 0;
  std::vector<std::array<double, 3>> previous_;
  bool started_ = false;
};

/// Retargets `clip` onto `model` through `mapping`, then retimes it with retime_to_limits()
/// (joints outside the set held at `context`; efforts checked when `inverse_dynamics` is given).
/// Each way-point is a frame (every `mapping.every`-th, and the last); a mapped joint's position is
/// its angle about the map's axis plus its offset, unwrapped from frame to frame; positions past a
/// limit are clamped or refused (mapping.out_of_limits), and where the spline through clamped
/// way-points would swing past the limit, those way-points are pulled in until it does not.
/// Throws LoadError at the mapping file's line (ModelError for a mapping built in C++) when a BVH
/// joint is missing, the clip has fewer than two frames or more way-points than
/// max_retarget_waypoints, a periodic clip does not end where it starts, or a position is refused.
template <class R>
RetargetResult<R> retarget_bvh(const RobotModel<R>& model, const BvhMotion& clip, const BvhMapping<R>& mapping,
                               const JointVector<R>& context,
                               const InverseDynamicsFunction<R>& inverse_dynamics = nullptr,
                               const RetimingOptions& retiming = {}) {
  BvhFrameMapper<R> mapper(model, clip, mapping);
  if (clip.frames() < 2)
    detail::retarget_fail(mapping, 0, "the capture " + clip.file + " has one frame: a motion needs two or more");
  if (mapping.every < 1) detail::retarget_fail(mapping, 0, "'every' must be 1 or more");
  std::vector<std::size_t> frames;
  for (std::size_t f = 0; f < clip.frames(); f += static_cast<std::size_t>(mapping.every)) frames.push_back(f);
  if (frames.back() != clip.frames() - 1) frames.push_back(clip.frames() - 1);
  if (frames.size() > max_retarget_waypoints)
    detail::retarget_fail(mapping, 0,
                          "the clip gives " + std::to_string(frames.size()) + " way-points, more than " +
                              std::to_string(max_retarget_waypoints) + " (the limit): sample it with every=\"" +
                              std::to_string((clip.frames() + max_retarget_waypoints - 1) / max_retarget_waypoints) +
                              "\" or more, or cut it into parts");

  const std::vector<int>& joints = mapper.joints();
  using Matrix = typename JointTrajectory<R>::Matrix;
  Matrix positions(static_cast<Eigen::Index>(joints.size()), static_cast<Eigen::Index>(frames.size()));
  std::vector<double> times, values(joints.size());
  RetargetResult<R> result;
  for (std::size_t column = 0; column < frames.size(); ++column) {
    const std::size_t frame = frames[column];
    times.push_back(static_cast<double>(frame) * clip.frame_time);
    mapper.map(clip.values.data() + frame * static_cast<std::size_t>(clip.channel_count), values.data());
    std::size_t row = 0;
    for (const BvhJointMap& map : mapping.maps) {
      for (std::size_t k = 0; k < map.joints.size(); ++k, ++row) {
        const int joint = map.joints[k];
        double value = values[row];
        const double lower = static_cast<double>(model.lower(joint)), upper = static_cast<double>(model.upper(joint));
        const double excess = std::max(lower - value, value - upper);
        if (excess > 0) {
          const std::string& name = model.joint_names[static_cast<std::size_t>(joint)];
          if (mapping.out_of_limits == OutOfLimits::refuse)
            detail::retarget_fail(mapping, map.line,
                                  "frame " + std::to_string(frame + 1) + " of " + clip.file + " puts joint '" + name +
                                      "' at " + std::to_string(value) + ", outside its limits [" +
                                      std::to_string(lower) + ", " + std::to_string(upper) +
                                      "]: correct the map's offset or sign, or let it clamp (out-of-limits=\"clamp\")");
          ++result.clamped;
          if (excess > result.worst_excess) {
            result.worst_excess = excess;
            result.worst_joint = name;
          }
          value = std::clamp(value, lower, upper);
        }
        positions(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(column)) =
            static_cast<robot_scalar<R>>(value);
      }
    }
    for (; row < joints.size(); ++row)  // the held joints
      positions(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(column)) =
          static_cast<robot_scalar<R>>(values[row]);
  }
  if (mapping.boundary == Boundary::periodic) {
    const Eigen::Index last = positions.cols() - 1;
    for (Eigen::Index row = 0; row < positions.rows(); ++row) {
      const double gap = std::abs(static_cast<double>(positions(row, last) - positions(row, 0)));
      if (gap > 0.05)
        detail::retarget_fail(mapping, 0,
                              "the clip is periodic but joint '" +
                                  model.joint_names[static_cast<std::size_t>(joints[static_cast<std::size_t>(row)])] +
                                  "' ends " + std::to_string(gap) +
                                  " rad from where it starts (more than 0.05): trim the capture to whole periods, "
                                  "or make it boundary=\"rest\"");
      positions(row, last) = positions(row, 0);  // the small gap closed, as the trajectory needs
    }
  }
  try {
    JointTrajectory<R> trajectory = detail::trajectory_inside_limits(
        model, mapping, joints, times, std::move(positions), retiming.samples_per_segment);
    std::vector<JointTrajectory<R>> trajectories;
    trajectories.push_back(std::move(trajectory));
    const TrajectorySet<R> captured(mapping.name, std::move(trajectories));
    RetimingResult<R> retimed = retime_to_limits(model, captured, context, inverse_dynamics, retiming);
    result.motion = std::move(retimed.motion);
    result.factor = retimed.factor;
    result.limiting = std::move(retimed.limiting);
  } catch (const ModelError& error) {
    detail::retarget_fail(mapping, 0, std::string("the retargeted motion: ") + error.what());
  }
  return result;
}

}  // namespace taskmatrix
