#pragma once
/// \file kinematics_math.hpp
/// The arithmetic under EigenKinematics: sin and cos inlined (two angles at a time), joint
/// motions classed by axis, rotations by a coordinate axis as a mix of two columns.

#include <taskmatrix/core/robot_description.hpp>
#include <taskmatrix/core/state.hpp>

#include <Eigen/Geometry>

#include <cmath>

namespace taskmatrix {

namespace detail {
/// sin and cos of `x` together, inlined, to within an ulp or two: Cephes' polynomials on
/// [-pi/4, pi/4] after a three-part reduction by pi/4 (exact enough for joint angles; beyond
/// |x| = 1e5, and for other scalars, std::sin and std::cos).
EIGEN_ALWAYS_INLINE void sin_cos(double x, double& s, double& c) noexcept {
  const double ax = x < 0 ? -x : x;
  if (!(ax < 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  long j = static_cast<long>(ax * 1.27323954473516268615);  // 4 / pi
  j += j & 1;
  const double y = static_cast<double>(j);
  j &= 7;
  const double z =
      ((ax - y * 7.85398125648498535156e-1) - y * 3.77489470793079817668e-8) - y * 2.69515142907905952645e-15;
  const double zz = z * z;
  const double z2 = zz * zz, z4 = z2 * z2;  // Estrin's scheme: a shorter dependency chain than Horner's
  const double ps = z + z * zz *
                            ((8.33333333332211858878e-3 * zz - 1.66666666666666307295e-1) +
                             z2 * (2.75573136213857245213e-6 * zz - 1.98412698295895385996e-4) +
                             z4 * (1.58962301576546568060e-10 * zz - 2.50507477628578072866e-8));
  const double pc = 1.0 - 0.5 * zz +
                    z2 * ((-1.38888888888730564116e-3 * zz + 4.16666666666665929218e-2) +
                          z2 * (-2.75573141792967388112e-7 * zz + 2.48015872888517045348e-5) +
                          z4 * (-1.13585365213876817300e-11 * zz + 2.08757008419747316778e-9));
  double sv, cv;
  if (j & 2) {  // octants 2 and 6: sin is the cosine polynomial
    sv = pc;
    cv = -ps;
  } else {
    sv = ps;
    cv = pc;
  }
  if (j > 3) {
    sv = -sv;
    cv = -cv;
  }
  s = x < 0 ? -sv : sv;
  c = cv;
}
template <class S>
void sin_cos(S x, S& s, S& c) noexcept {
  s = std::sin(x);
  c = std::cos(x);
}

/// sin_cos of `count` angles `x`, two at a time in SSE2-sized packets (the same operations as
/// sin_cos, so the same bits), into `s` and `c`.
inline void sin_cos_n(const double* x, double* s, double* c, int count) noexcept {
  int k = 0;
  for (; k + 1 < count; k += 2) {
    const double a0 = x[k] < 0 ? -x[k] : x[k], a1 = x[k + 1] < 0 ? -x[k + 1] : x[k + 1];
    if (!(a0 < 1e5 && a1 < 1e5)) {
      sin_cos(x[k], s[k], c[k]);
      sin_cos(x[k + 1], s[k + 1], c[k + 1]);
      continue;
    }
    long j0 = static_cast<long>(a0 * 1.27323954473516268615), j1 = static_cast<long>(a1 * 1.27323954473516268615);
    j0 += j0 & 1;
    j1 += j1 & 1;
    const Eigen::Array2d ax(a0, a1), y(static_cast<double>(j0), static_cast<double>(j1));
    const Eigen::Array2d z =
        ((ax - y * 7.85398125648498535156e-1) - y * 3.77489470793079817668e-8) - y * 2.69515142907905952645e-15;
    const Eigen::Array2d zz = z * z, z2 = zz * zz, z4 = z2 * z2;
    const Eigen::Array2d ps = z + z * zz *
                                      ((8.33333333332211858878e-3 * zz - 1.66666666666666307295e-1) +
                                       z2 * (2.75573136213857245213e-6 * zz - 1.98412698295895385996e-4) +
                                       z4 * (1.58962301576546568060e-10 * zz - 2.50507477628578072866e-8));
    const Eigen::Array2d pc = 1.0 - 0.5 * zz +
                              z2 * ((-1.38888888888730564116e-3 * zz + 4.16666666666665929218e-2) +
                                    z2 * (-2.75573141792967388112e-7 * zz + 2.48015872888517045348e-5) +
                                    z4 * (-1.13585365213876817300e-11 * zz + 2.08757008419747316778e-9));
    const long j[2] = {j0 & 7, j1 & 7};
    for (int i = 0; i < 2; ++i) {
      double sv = (j[i] & 2) ? pc(i) : ps(i), cv = (j[i] & 2) ? -ps(i) : pc(i);
      if (j[i] > 3) {
        sv = -sv;
        cv = -cv;
      }
      s[k + i] = x[k + i] < 0 ? -sv : sv;
      c[k + i] = cv;
    }
  }
  if (k < count) sin_cos(x[k], s[k], c[k]);
}
template <class S>
void sin_cos_n(const S* x, S* s, S* c, int count) noexcept {
  for (int k = 0; k < count; ++k) sin_cos(x[k], s[k], c[k]);
}

/// How a joint moves its child: fixed, turning about +-x, +-y, +-z, about another axis, sliding.
enum class JointMotion : int { fixed, turn_x, turn_y, turn_z, turn_axis, slide };

/// The motion of `joint`, and the sign of its axis when it is a coordinate axis.
inline JointMotion joint_motion(const JointDescription& joint, double& sign) noexcept {
  sign = 1;
  if (joint.type == JointType::fixed || joint.index < 0) return JointMotion::fixed;
  if (joint.type == JointType::prismatic) return JointMotion::slide;
  const Eigen::Vector3d& a = joint.axis;
  for (int k = 0; k < 3; ++k) {
    if (a((k + 1) % 3) == 0 && a((k + 2) % 3) == 0 && (a(k) == 1 || a(k) == -1)) {
      sign = a(k);
      return static_cast<JointMotion>(static_cast<int>(JointMotion::turn_x) + k);
    }
  }
  return JointMotion::turn_axis;
}

/// The rotation by the angle of cosine `c` and sine `s` about the unit `axis` (Rodrigues).
template <class S>
Eigen::Matrix<S, 3, 3> rodrigues(const Eigen::Matrix<S, 3, 1>& axis, S c, S s) noexcept {
  const Eigen::Matrix<S, 3, 1> u = axis * (S(1) - c);
  Eigen::Matrix<S, 3, 3> turn;
  turn << c + u.x() * axis.x(), u.x() * axis.y() - s * axis.z(), u.x() * axis.z() + s * axis.y(),
      u.y() * axis.x() + s * axis.z(), c + u.y() * axis.y(), u.y() * axis.z() - s * axis.x(),
      u.z() * axis.x() - s * axis.y(), u.z() * axis.y() + s * axis.x(), c + u.z() * axis.z();
  return turn;
}

/// rotation = rotation * (the joint's rotation by `angle`), in place: a coordinate axis mixes two
/// columns; another axis multiplies by Rodrigues' matrix.
template <class S>
EIGEN_ALWAYS_INLINE void apply_turn(JointMotion motion, S sign, const Eigen::Matrix<S, 3, 1>& axis, S angle,
                                    Eigen::Matrix<S, 3, 3>& rotation) noexcept {
  S s, c;
  sin_cos(angle, s, c);
  s *= sign;
  int a = 0, b = 1;  // the columns mixed: turning about z mixes x and y
  switch (motion) {
    case JointMotion::turn_x:
      a = 1;
      b = 2;
      break;
    case JointMotion::turn_y:
      a = 2;
      b = 0;
      break;
    case JointMotion::turn_z:
      break;
    default: {
      rotation = (rotation * rodrigues(axis, c, s)).eval();
      return;
    }
  }
  const Eigen::Matrix<S, 3, 1> ca = rotation.col(a), cb = rotation.col(b);
  rotation.col(a) = c * ca + s * cb;
  rotation.col(b) = c * cb - s * ca;
}

/// The root link's world rotation and position for `base` (no trigonometry when yaw is 0).
template <class S>
inline void base_frame(const BasePose& base, double height, Eigen::Matrix<S, 3, 3>& rotation,
                       Eigen::Matrix<S, 3, 1>& position) noexcept {
  rotation.setIdentity();
  if (base.yaw != 0) {
    const double c = std::cos(base.yaw), s = std::sin(base.yaw);
    rotation(0, 0) = static_cast<S>(c);
    rotation(0, 1) = static_cast<S>(-s);
    rotation(1, 0) = static_cast<S>(s);
    rotation(1, 1) = static_cast<S>(c);
  }
  position << static_cast<S>(base.x), static_cast<S>(base.y), static_cast<S>(height);
}
/// When `rotation` turns about one coordinate axis only (as a one-angle URDF rpy does), the two
/// columns a product by it mixes, such that rotation(a, a) = rotation(b, b) = c and
/// rotation(b, a) = -rotation(a, b) = s: then a product by it is column a' = c a + s b,
/// b' = c b - s a, with the same bits as the full product. Otherwise -1, -1.
template <class Matrix>
void coordinate_turn(const Matrix& rotation, int& a, int& b) noexcept {
  a = b = -1;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;  // about x: columns y and z mix
    if (rotation(k, k) == 1 && rotation(k, i) == 0 && rotation(k, j) == 0 && rotation(i, k) == 0 &&
        rotation(j, k) == 0 && rotation(i, i) == rotation(j, j) && rotation(j, i) == -rotation(i, j)) {
      a = i;
      b = j;
      return;
    }
  }
}

/// f's rotation = f's rotation * (a turn mixing columns a and b, with cosine c and sine s).
template <class S>
EIGEN_ALWAYS_INLINE void mix_columns(S* r, int a, int b, S c, S s) noexcept {
  S* x = r + 3 * a;
  S* y = r + 3 * b;
  for (int i = 0; i < 3; ++i) {
    const S u = x[i], v = y[i];
    x[i] = c * u + s * v;
    y[i] = c * v - s * u;
  }
}
}  // namespace detail

}  // namespace taskmatrix
