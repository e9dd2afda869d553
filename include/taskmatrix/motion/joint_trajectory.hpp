#pragma once
/// \file joint_trajectory.hpp
/// Joint-space trajectories over some joints: splines through timed way-points, with position,
/// velocity and acceleration at any time, time scaling and mirroring.

#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/mirror.hpp>
#include <taskmatrix/core/robot_model.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace taskmatrix {

/// How way-points are joined.
enum class Interpolation {
  cubic,              ///< C2 cubic spline; zero velocity at the ends (clamped) or periodic
  quintic,            ///< C2 quintic segments; zero velocity and acceleration at the ends (rest to rest)
  stop_at_waypoints,  ///< quintic rest-to-rest per segment: follows the straight joint-space
                      ///< lines between way-points exactly (for planned, collision-checked paths)
};

/// What happens at the ends of the trajectory.
enum class Boundary {
  rest,      ///< starts and ends at rest
  periodic,  ///< the last way-point equals the first and the motion repeats smoothly
};

/// The quintic rest-to-rest profile on [0, 1]: 0 to 1 with zero rate and acceleration at both ends.
inline double quintic_ease(double u) noexcept { return u * u * u * (10 - 15 * u + 6 * u * u); }
/// The derivative of quintic_ease with respect to u.
inline double quintic_ease_rate(double u) noexcept { return 30 * u * u * (1 - u) * (1 - u); }

/// A trajectory of some joints of robot `R`, immutable once built. evaluate() is allocation-free.
template <class R>
class JointTrajectory {
public:
  /// The robot's scalar.
  using scalar = robot_scalar<R>;
  /// Way-point positions: one column per way-point, one row per joint of the trajectory.
  using Matrix = Eigen::Matrix<scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// An empty trajectory (no joints, zero duration).
  JointTrajectory() = default;

  /// Builds the spline. `joints` are joint-vector indices; `times` strictly increase from 0;
  /// `positions` has joints.size() rows and times.size() columns. Throws ModelError on bad input.
  JointTrajectory(ChainSet chains, std::vector<int> joints, std::vector<double> times, Matrix positions,
                  Interpolation interpolation = Interpolation::cubic, Boundary boundary = Boundary::rest)
      : chains_(chains),
        joints_(std::move(joints)),
        times_(std::move(times)),
        positions_(std::move(positions)),
        interpolation_(interpolation),
        boundary_(boundary) {
    const auto n = static_cast<Eigen::Index>(joints_.size());
    const auto k = static_cast<Eigen::Index>(times_.size());
    if (k < 2) throw ModelError("a trajectory needs at least two way-points");
    if (positions_.rows() != n || positions_.cols() != k)
      throw ModelError("trajectory positions must be " + std::to_string(n) + " x " + std::to_string(k));
    if (times_.front() != 0.0) throw ModelError("a trajectory's first way-point must be at time 0");
    for (std::size_t i = 1; i < times_.size(); ++i)
      if (!(times_[i] > times_[i - 1])) throw ModelError("trajectory way-point times must strictly increase");
    if (!positions_.allFinite()) throw ModelError("trajectory positions must be finite");
    if (boundary_ == Boundary::periodic &&
        (positions_.col(0) - positions_.col(k - 1)).cwiseAbs().maxCoeff() > scalar(1e-9))
      throw ModelError("a periodic trajectory must end where it starts");
    compute_knot_derivatives();
    // Way-points far closer in time than their positions are apart overflow the spline (6 dp / h^2).
    for (std::size_t s = 0; s + 1 < times_.size(); ++s)
      for (Eigen::Index j = 0; j < n; ++j)
        for (double u : {0.0, 0.25, 0.5, 0.75, 1.0}) {
          scalar p, v, a;
          evaluate_segment(j, s, times_[s + 1] - times_[s], u, p, v, a);
          if (!std::isfinite(static_cast<double>(p)) || !std::isfinite(static_cast<double>(v)) ||
              !std::isfinite(static_cast<double>(a)))
            throw ModelError(
                "trajectory way-points " + std::to_string(s + 1) + " and " + std::to_string(s + 2) +
                " are too close in time for their positions: the motion's velocity or acceleration is not finite");
        }
  }

  /// The chains the trajectory drives.
  ChainSet chains() const noexcept { return chains_; }
  /// The joints it drives (joint-vector indices), in row order.
  const std::vector<int>& joints() const noexcept { return joints_; }
  /// Way-point times.
  const std::vector<double>& times() const noexcept { return times_; }
  /// Way-point positions (joints x way-points).
  const Matrix& positions() const noexcept { return positions_; }
  /// Interpolation.
  Interpolation interpolation() const noexcept { return interpolation_; }
  /// Boundary.
  Boundary boundary() const noexcept { return boundary_; }
  /// Duration, s (one period for a periodic trajectory).
  double duration() const noexcept { return times_.empty() ? 0.0 : times_.back(); }
  /// True when it has no joints.
  bool empty() const noexcept { return joints_.empty(); }

  /// Position, velocity and acceleration at time `t` of the trajectory's joints, written into the
  /// full-size vectors at those joints' indices (other entries untouched). Before 0 and after the end
  /// a rest trajectory holds its end points at rest; a periodic one wraps around. Allocation-free.
  template <class Q, class V, class A>
  void evaluate(double t, Eigen::MatrixBase<Q>& q, Eigen::MatrixBase<V>& qd, Eigen::MatrixBase<A>& qdd) const {
    double h = 0, u = 0;
    const std::size_t segment = locate(t, h, u);
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      scalar p, v, a;
      evaluate_segment(static_cast<Eigen::Index>(j), segment, h, u, p, v, a);
      q(joints_[j]) = p;
      qd(joints_[j]) = v;
      qdd(joints_[j]) = a;
    }
  }

  /// The same path played `factor` times slower (factor > 1) or faster (factor < 1).
  JointTrajectory time_scaled(double factor) const {
    if (!(factor > 0) || !std::isfinite(factor)) throw ModelError("time scale factor must be positive and finite");
    std::vector<double> times = times_;
    for (double& t : times) t *= factor;
    return JointTrajectory(chains_, joints_, std::move(times), positions_, interpolation_, boundary_);
  }

  /// The same path played over `duration` seconds.
  JointTrajectory with_duration(double duration) const { return time_scaled(duration / this->duration()); }

  /// The mirror image on the other limb (`rightarm` to `leftarm`) through the robot's mirror map.
  JointTrajectory mirrored(const RobotModel<R>& model) const {
    std::vector<int> joints;
    Matrix positions = positions_;
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const int partner = model.mirror.partner(joints_[j]);
      if (partner < 0)
        throw ModelError("joint '" + model.joint_names[static_cast<std::size_t>(joints_[j])] +
                         "' has no mirror partner");
      joints.push_back(partner);
      auto row = positions.row(static_cast<Eigen::Index>(j));
      row = (row.array() * static_cast<scalar>(model.mirror.sign(joints_[j])) +
             static_cast<scalar>(model.mirror.offset(joints_[j])))
                .matrix();
    }
    return JointTrajectory(model.mirror.mirror_chains(model.chains, chains_), std::move(joints), times_,
                           std::move(positions), interpolation_, boundary_);
  }

private:
  // Segment index, its length and the normalised time in it.
  std::size_t locate(double t, double& h, double& u) const noexcept {
    const double end = times_.back();
    if (boundary_ == Boundary::periodic) {
      t = std::fmod(t, end);
      if (t < 0) t += end;
    } else {
      t = std::clamp(t, 0.0, end);
    }
    auto it = std::upper_bound(times_.begin(), times_.end(), t);
    std::size_t segment = it == times_.begin() ? 0 : static_cast<std::size_t>(it - times_.begin()) - 1;
    segment = std::min(segment, times_.size() - 2);
    h = times_[segment + 1] - times_[segment];
    u = (t - times_[segment]) / h;
    return segment;
  }

  void evaluate_segment(Eigen::Index j, std::size_t s, double h, double u, scalar& p, scalar& v, scalar& a) const {
    const auto c = static_cast<Eigen::Index>(s);
    const scalar p0 = positions_(j, c), p1 = positions_(j, c + 1);
    const scalar v0 = velocity_(j, c) * h, v1 = velocity_(j, c + 1) * h;  // in units per normalised time
    if (interpolation_ == Interpolation::cubic) {
      const double u2 = u * u, u3 = u2 * u;
      p = static_cast<scalar>((2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * v0 + (-2 * u3 + 3 * u2) * p1 +
                              (u3 - u2) * v1);
      v = static_cast<scalar>(
          ((6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * v0 + (-6 * u2 + 6 * u) * p1 + (3 * u2 - 2 * u) * v1) / h);
      a = static_cast<scalar>(((12 * u - 6) * p0 + (6 * u - 4) * v0 + (-12 * u + 6) * p1 + (6 * u - 2) * v1) / (h * h));
      return;
    }
    const scalar a0 = acceleration_(j, c) * h * h, a1 = acceleration_(j, c + 1) * h * h;
    const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
    // Quintic Hermite basis.
    const double h00 = 1 - 10 * u3 + 15 * u4 - 6 * u5, h10 = u - 6 * u3 + 8 * u4 - 3 * u5,
                 h20 = 0.5 * (u2 - 3 * u3 + 3 * u4 - u5), h01 = 10 * u3 - 15 * u4 + 6 * u5,
                 h11 = -4 * u3 + 7 * u4 - 3 * u5, h21 = 0.5 * (u3 - 2 * u4 + u5);
    const double d00 = -30 * u2 + 60 * u3 - 30 * u4, d10 = 1 - 18 * u2 + 32 * u3 - 15 * u4,
                 d20 = 0.5 * (2 * u - 9 * u2 + 12 * u3 - 5 * u4), d01 = 30 * u2 - 60 * u3 + 30 * u4,
                 d11 = -12 * u2 + 28 * u3 - 15 * u4, d21 = 0.5 * (3 * u2 - 8 * u3 + 5 * u4);
    const double s00 = -60 * u + 180 * u2 - 120 * u3, s10 = -36 * u + 96 * u2 - 60 * u3,
                 s20 = 0.5 * (2 - 18 * u + 36 * u2 - 20 * u3), s01 = 60 * u - 180 * u2 + 120 * u3,
                 s11 = -24 * u + 84 * u2 - 60 * u3, s21 = 0.5 * (6 * u - 24 * u2 + 20 * u3);
    p = static_cast<scalar>(h00 * p0 + h10 * v0 + h20 * a0 + h01 * p1 + h11 * v1 + h21 * a1);
    v = static_cast<scalar>((d00 * p0 + d10 * v0 + d20 * a0 + d01 * p1 + d11 * v1 + d21 * a1) / h);
    a = static_cast<scalar>((s00 * p0 + s10 * v0 + s20 * a0 + s01 * p1 + s11 * v1 + s21 * a1) / (h * h));
  }

  // Solves, for each of `columns` right-hand sides (rhs, row-major), the tridiagonal system with
  // sub-diagonal `a`, diagonal `b`, super-diagonal `c` (row i: a_i x_{i-1} + b_i x_i + c_i x_{i+1});
  // cyclic when `cyclic` (a_0 multiplies x_{m-1}, c_{m-1} multiplies x_0). Diagonally dominant
  // (b_i = 2 (a_i + c_i), or 1 with a_i = c_i = 0), so no pivoting is needed.
  static std::vector<double> solve_knot_system(const std::vector<double>& a, const std::vector<double>& b,
                                               const std::vector<double>& c, const std::vector<double>& rhs,
                                               std::size_t columns, bool cyclic) {
    const std::size_t m = b.size();
    std::vector<double> x = rhs;
    auto thomas = [&](const std::vector<double>& diagonal, std::vector<double>& values, std::size_t width) {
      std::vector<double> scratch(m);  // the modified super-diagonal
      for (std::size_t i = 0; i < m; ++i) {
        const double lower = i > 0 ? a[i] : 0.0;
        const double pivot = diagonal[i] - (i > 0 ? lower * scratch[i - 1] : 0.0);
        scratch[i] = i + 1 < m ? c[i] / pivot : 0.0;
        for (std::size_t j = 0; j < width; ++j)
          values[i * width + j] = (values[i * width + j] - (i > 0 ? lower * values[(i - 1) * width + j] : 0.0)) / pivot;
      }
      for (std::size_t i = m - 1; i-- > 0;)
        for (std::size_t j = 0; j < width; ++j) values[i * width + j] -= scratch[i] * values[(i + 1) * width + j];
    };
    if (!cyclic) {
      thomas(b, x, columns);
      return x;
    }
    if (m <= 2) {  // x_{i-1} and x_{i+1} are one unknown (m = 2) or x_i itself (m = 1)
      if (m == 1) {
        for (std::size_t j = 0; j < columns; ++j) x[j] = rhs[j] / (a[0] + b[0] + c[0]);
        return x;
      }
      const double p = b[0], q = a[0] + c[0], r = a[1] + c[1], s = b[1], det = p * s - q * r;
      for (std::size_t j = 0; j < columns; ++j) {
        x[j] = (s * rhs[j] - q * rhs[columns + j]) / det;
        x[columns + j] = (p * rhs[columns + j] - r * rhs[j]) / det;
      }
      return x;
    }
    // Sherman-Morrison: the cyclic matrix is a tridiagonal one plus u v^T, with the corners
    // beta = a_0 (row 0, column m-1) and alpha = c_{m-1} (row m-1, column 0).
    const double beta = a[0], alpha = c[m - 1], gamma = -b[0];
    std::vector<double> diagonal = b;
    diagonal[0] -= gamma;
    diagonal[m - 1] -= alpha * beta / gamma;
    thomas(diagonal, x, columns);
    std::vector<double> z(m, 0.0);
    z[0] = gamma;
    z[m - 1] = alpha;
    thomas(diagonal, z, 1);
    const double denominator = 1 + z[0] + beta * z[m - 1] / gamma;
    for (std::size_t j = 0; j < columns; ++j) {
      const double factor = (x[j] + beta * x[(m - 1) * columns + j] / gamma) / denominator;
      for (std::size_t i = 0; i < m; ++i) x[i * columns + j] -= factor * z[i];
    }
    return x;
  }

  // Knot velocities of the C2 cubic spline (clamped to zero at the ends, or periodic), and the
  // knot accelerations that go with them; the quintic uses both, with zero end accelerations.
  void compute_knot_derivatives() {
    const auto n = static_cast<Eigen::Index>(joints_.size());
    const auto k = static_cast<Eigen::Index>(times_.size());
    velocity_ = Matrix::Zero(n, k);
    acceleration_ = Matrix::Zero(n, k);
    std::vector<double> h(static_cast<std::size_t>(k - 1));
    for (Eigen::Index i = 0; i + 1 < k; ++i)
      h[static_cast<std::size_t>(i)] = times_[static_cast<std::size_t>(i + 1)] - times_[static_cast<std::size_t>(i)];
    const bool periodic = boundary_ == Boundary::periodic;
    // Unknowns: v_0..v_{k-1} (rest: v_0 = v_{k-1} = 0; periodic: v_{k-1} = v_0). Row i of the
    // (cyclic, for periodic) tridiagonal system: h_i v_{i-1} + 2 (h_{i-1} + h_i) v_i + h_{i-1} v_{i+1}.
    // Solved in O(k) (Thomas' algorithm; Sherman-Morrison for the cyclic one), so a trajectory of
    // many way-points (a long capture) costs memory and time in proportion to its length.
    const Eigen::Index m = periodic ? k - 1 : k;
    auto wrap = [&](Eigen::Index i) { return periodic ? (i % m + m) % m : i; };
    std::vector<double> sub(static_cast<std::size_t>(m)), diagonal(static_cast<std::size_t>(m)),
        super(static_cast<std::size_t>(m)), rhs(static_cast<std::size_t>(m * n), 0.0);
    for (Eigen::Index i = 0; i < m; ++i) {
      const auto row = static_cast<std::size_t>(i);
      if (!periodic && (i == 0 || i == k - 1)) {  // a rest end: v = 0
        diagonal[row] = 1;
        continue;
      }
      const double hp = h[static_cast<std::size_t>(periodic ? (i - 1 + m) % m : i - 1)];
      const double hn = h[static_cast<std::size_t>(i)];
      sub[row] = hn;
      diagonal[row] = 2 * (hp + hn);
      super[row] = hp;
      for (Eigen::Index j = 0; j < n; ++j) {
        const double p = static_cast<double>(positions_(j, i));
        const double pp = static_cast<double>(positions_(j, periodic ? (i - 1 + m) % m : i - 1));
        const double pn = static_cast<double>(positions_(j, i + 1));
        rhs[row * static_cast<std::size_t>(n) + static_cast<std::size_t>(j)] =
            3 * (hn / hp * (p - pp) + hp / hn * (pn - p));
      }
    }
    const std::vector<double> v = solve_knot_system(sub, diagonal, super, rhs, static_cast<std::size_t>(n), periodic);
    for (Eigen::Index i = 0; i < k; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        velocity_(j, i) = static_cast<scalar>(
            v[static_cast<std::size_t>(wrap(i == k - 1 && periodic ? 0 : i)) * static_cast<std::size_t>(n) +
              static_cast<std::size_t>(j)]);
    // Knot accelerations of that spline (continuous by construction); zero at rest ends for quintics.
    for (Eigen::Index i = 0; i < k; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        const Eigen::Index s = i + 1 < k ? i : i - 1;  // the segment starting (or, last, ending) here
        const double hs = h[static_cast<std::size_t>(s)];
        const double dp = static_cast<double>(positions_(j, s + 1) - positions_(j, s));
        const double v0 = static_cast<double>(velocity_(j, s)), v1 = static_cast<double>(velocity_(j, s + 1));
        const double a =
            i + 1 < k ? (6 * dp - hs * (4 * v0 + 2 * v1)) / (hs * hs) : (-6 * dp + hs * (2 * v0 + 4 * v1)) / (hs * hs);
        acceleration_(j, i) = static_cast<scalar>(a);
      }
    }
    if (interpolation_ == Interpolation::quintic && !periodic) {
      acceleration_.col(0).setZero();
      acceleration_.col(k - 1).setZero();
    }
    if (interpolation_ == Interpolation::stop_at_waypoints) {
      velocity_.setZero();
      acceleration_.setZero();
    }
  }

  ChainSet chains_;
  std::vector<int> joints_;
  std::vector<double> times_;
  Matrix positions_;
  Interpolation interpolation_ = Interpolation::cubic;
  Boundary boundary_ = Boundary::rest;
  Matrix velocity_;      // knot velocities
  Matrix acceleration_;  // knot accelerations
};

}  // namespace taskmatrix
