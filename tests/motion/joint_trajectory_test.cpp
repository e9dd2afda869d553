// Joint trajectories and trajectory sets: interpolation, continuity, boundaries, scaling,
// mirroring, and the per-robot trajectory-set files.
#include "../temp_dir.hpp"
#include "../test_robots.hpp"

#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/motion/path_timing.hpp>
#include <taskmatrix/motion/trajectory_set.hpp>

#include <catch2/catch.hpp>

#include <fstream>
#include <random>

using namespace taskmatrix;

namespace {
template <class R>
TrajectorySet<R> motion(const std::string& file) {
  return io::read_trajectory_set(test::model<R>(),
                                 io::robots_directory() + "/" + std::string(R::name) + "/motions/" + file);
}

template <class R>
JointTrajectory<R> random_trajectory(const RobotModel<R>& m, std::mt19937& rng, Interpolation interpolation,
                                     Boundary boundary, int k = 5) {
  const ChainId arm = m.chains.at("rightarm");
  const auto& joints = m.chains[arm].joints;
  std::vector<double> times{0};
  std::uniform_real_distribution<double> gap(0.2, 1.0);
  for (int i = 1; i < k; ++i) times.push_back(times.back() + gap(rng));
  typename JointTrajectory<R>::Matrix positions(static_cast<Eigen::Index>(joints.size()), k);
  for (int c = 0; c < k; ++c) {
    const auto q = test::random_configuration(m, rng);
    for (std::size_t j = 0; j < joints.size(); ++j) positions(static_cast<Eigen::Index>(j), c) = q(joints[j]);
  }
  if (boundary == Boundary::periodic) positions.col(k - 1) = positions.col(0);
  return JointTrajectory<R>(ChainSet::of(arm), joints, times, positions, interpolation, boundary);
}
}  // namespace

TEMPLATE_TEST_CASE("splines pass through their way-points, are C2, and have consistent derivatives", "[motion]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  std::mt19937 rng(3);
  for (auto interpolation : {Interpolation::cubic, Interpolation::quintic}) {
    for (auto boundary : {Boundary::rest, Boundary::periodic}) {
      const auto trajectory = random_trajectory(m, rng, interpolation, boundary);
      auto q = m.constant(0), qd = m.constant(0), qdd = m.constant(0);
      auto q2 = q, qd2 = qd, qdd2 = qdd;
      const auto& joints = trajectory.joints();
      for (std::size_t c = 0; c < trajectory.times().size(); ++c) {
        trajectory.evaluate(trajectory.times()[c], q, qd, qdd);
        for (std::size_t j = 0; j < joints.size(); ++j)
          CHECK(
              q(joints[j]) ==
              Approx(trajectory.positions()(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(c))).margin(1e-12));
      }
      // C2 across every interior knot, and across the wrap for periodic ones.
      const double eps = 1e-7;
      for (std::size_t c = 1; c + 1 < trajectory.times().size(); ++c) {
        trajectory.evaluate(trajectory.times()[c] - eps, q, qd, qdd);
        trajectory.evaluate(trajectory.times()[c] + eps, q2, qd2, qdd2);
        for (int j : joints) {
          CHECK(qd(j) == Approx(qd2(j)).margin(1e-4));
          CHECK(qdd(j) == Approx(qdd2(j)).margin(1e-3));
        }
      }
      // Finite differences agree with the analytic derivatives.
      const double h = 1e-6;
      for (double t : {0.1, 0.77, trajectory.duration() * 0.6}) {
        auto qm = q, qp = q, vm = q, vp = q, a = q, v = q, p = q;
        trajectory.evaluate(t - h, qm, vm, a);
        trajectory.evaluate(t + h, qp, vp, a);
        trajectory.evaluate(t, p, v, a);
        for (int j : joints) {
          CHECK((qp(j) - qm(j)) / (2 * h) == Approx(v(j)).margin(1e-5));
          CHECK((vp(j) - vm(j)) / (2 * h) == Approx(a(j)).margin(1e-3));
        }
      }
      if (boundary == Boundary::rest) {
        trajectory.evaluate(0.0, q, qd, qdd);
        trajectory.evaluate(trajectory.duration(), q2, qd2, qdd2);
        for (int j : joints) {
          CHECK(qd(j) == Approx(0).margin(1e-12));
          CHECK(qd2(j) == Approx(0).margin(1e-12));
          if (interpolation == Interpolation::quintic) {
            CHECK(qdd(j) == Approx(0).margin(1e-9));
            CHECK(qdd2(j) == Approx(0).margin(1e-9));
          }
        }
        // After the end it holds the last way-point at rest.
        trajectory.evaluate(trajectory.duration() + 5, q, qd, qdd);
        for (int j : joints) CHECK(qd(j) == 0);
      } else {
        trajectory.evaluate(trajectory.duration() - eps, q, qd, qdd);
        trajectory.evaluate(eps, q2, qd2, qdd2);
        for (int j : joints) {
          CHECK(q(j) == Approx(q2(j)).margin(1e-5));
          CHECK(qd(j) == Approx(qd2(j)).margin(1e-4));
          CHECK(qdd(j) == Approx(qdd2(j)).margin(1e-3));
        }
      }
    }
  }
}

TEST_CASE("splines of two, three and twenty thousand way-points are C2 through them (the knot system in O(n))",
          "[motion]") {
  // A long capture is tens of thousands of way-points: the knot velocities come from a
  // tridiagonal solve, not a dense one (20000 way-points densely: 3.2 GB and 10^12 operations).
  const auto& m = test::model<test::Humanoid26>();
  std::mt19937 rng(11);
  for (int k : {2, 3, 4, 20000}) {
    for (auto boundary : {Boundary::rest, Boundary::periodic}) {
      if (k == 2 && boundary == Boundary::periodic) continue;  // a periodic pair is one point
      const auto trajectory = random_trajectory(m, rng, Interpolation::cubic, boundary, k);
      auto q = m.constant(0), qd = q, qdd = q, q2 = q, qd2 = q, qdd2 = q;
      const auto& joints = trajectory.joints();
      for (std::size_t c : {std::size_t{0}, trajectory.times().size() / 2, trajectory.times().size() - 1}) {
        trajectory.evaluate(trajectory.times()[c], q, qd, qdd);
        for (std::size_t j = 0; j < joints.size(); ++j)
          CHECK(
              q(joints[j]) ==
              Approx(trajectory.positions()(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(c))).margin(1e-9));
      }
      const double eps = 1e-7;
      for (std::size_t c = 1; c + 1 < trajectory.times().size(); c += 997) {
        trajectory.evaluate(trajectory.times()[c] - eps, q, qd, qdd);
        trajectory.evaluate(trajectory.times()[c] + eps, q2, qd2, qdd2);
        for (int j : joints) {
          CHECK(qd(j) == Approx(qd2(j)).margin(1e-4));
          CHECK(qdd(j) == Approx(qdd2(j)).margin(1e-3));
        }
      }
      if (boundary == Boundary::periodic) {  // smooth across the wrap
        trajectory.evaluate(trajectory.duration() - eps, q, qd, qdd);
        trajectory.evaluate(eps, q2, qd2, qdd2);
        for (int j : joints) {
          CHECK(qd(j) == Approx(qd2(j)).margin(1e-4));
          CHECK(qdd(j) == Approx(qdd2(j)).margin(1e-3));
        }
      }
    }
  }
}

TEMPLATE_TEST_CASE("time scaling stretches velocity by 1/s and acceleration by 1/s^2", "[motion]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  std::mt19937 rng(4);
  const auto trajectory = random_trajectory(m, rng, Interpolation::cubic, Boundary::rest);
  const double s = 2.5;
  const auto slow = trajectory.time_scaled(s);
  CHECK(slow.duration() == Approx(s * trajectory.duration()));
  auto q = m.constant(0), qd = q, qdd = q, q2 = q, qd2 = q, qdd2 = q;
  trajectory.evaluate(0.4, q, qd, qdd);
  slow.evaluate(0.4 * s, q2, qd2, qdd2);
  for (int j : trajectory.joints()) {
    CHECK(q2(j) == Approx(q(j)).margin(1e-12));
    CHECK(qd2(j) == Approx(qd(j) / s).margin(1e-12));
    CHECK(qdd2(j) == Approx(qdd(j) / (s * s)).margin(1e-10));
  }
  CHECK(trajectory.with_duration(7.0).duration() == Approx(7.0));
  CHECK_THROWS_AS(trajectory.time_scaled(0), ModelError);
}

TEMPLATE_TEST_CASE("the wave and bow motions load per robot; the wave mirrors to the left arm", "[motion][io]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto wave = motion<TestType>("wave.xml");
  CHECK(wave.name() == "wave");
  CHECK(wave.periodic());
  CHECK(wave.chains() == ChainSet::of(m.chains.at("rightarm")));
  CHECK(wave.duration() == Approx(1.0));
  const auto bow = motion<TestType>("bow.xml");
  CHECK_FALSE(bow.periodic());
  CHECK(bow.trajectories().size() == 2);

  // The wave starts at the wave-ready posture, so the postural precondition is the right one.
  const auto ready = test::posture<TestType>("wave-posture.xml");
  auto q = m.constant(0), qd = q, qdd = q;
  wave.evaluate(0.0, q, qd, qdd);
  for (int joint : ready.joints) CHECK(q(joint) == Approx(ready.position(joint)));

  const auto left = wave.mirrored(m);
  CHECK(left.chains() == ChainSet::of(m.chains.at("leftarm")));
  auto ql = m.constant(0), qdl = ql, qddl = ql;
  for (double t : {0.0, 0.3, 0.8}) {
    wave.evaluate(t, q, qd, qdd);
    left.evaluate(t, ql, qdl, qddl);
    for (int joint : wave.trajectories()[0].joints()) {
      const int partner = m.mirror.partner(joint);
      CHECK(ql(partner) == Approx(m.mirror.sign(joint) * q(joint)));
      CHECK(qdl(partner) == Approx(m.mirror.sign(joint) * qd(joint)));
    }
  }
  CHECK(wave.with_duration(0.5).duration() == Approx(0.5));
}

TEST_CASE("trajectory-set file errors name the line and the problem", "[motion][io]") {
  using test::Humanoid26;
  const auto& m = test::model<Humanoid26>();
  const std::string path = taskmatrix::test::tmp_dir() + "/bad_motion.xml";
  auto error_of = [&](const std::string& text) -> std::string {
    std::ofstream(path) << text;
    try {
      io::read_trajectory_set(m, path);
    } catch (const LoadError& error) {
      return error.what();
    }
    return "no error";
  };
  CHECK_THAT(error_of("<trajectory-set name=\"w\">\n<joint-trajectory chains=\"head\">\n"
                      "<waypoint time=\"0\" positions=\"0\"/>\n</joint-trajectory>\n</trajectory-set>"),
             Catch::Contains("bad_motion.xml:3") && Catch::Contains("expected 2 positions"));
  CHECK_THAT(
      error_of("<trajectory-set name=\"w\">\n<joint-trajectory chains=\"head\">\n"
               "<waypoint time=\"0\" positions=\"0 9\"/>\n<waypoint time=\"1\" positions=\"0 0\"/>\n"
               "</joint-trajectory>\n</trajectory-set>"),
      Catch::Contains(":3") && Catch::Contains("'neck_tilt' position 9") && Catch::Contains("outside its limits"));
  CHECK_THAT(error_of("<trajectory-set name=\"w\">\n<joint-trajectory chains=\"head\">\n"
                      "<waypoint time=\"0\" positions=\"0 0\"/>\n<waypoint time=\"0\" positions=\"0 0.1\"/>\n"
                      "</joint-trajectory>\n</trajectory-set>"),
             Catch::Contains(":2") && Catch::Contains("strictly increase"));
  CHECK_THAT(error_of("<trajectory-set name=\"w\" boundary=\"loop\"/>"), Catch::Contains("boundary must be"));
  CHECK_THAT(error_of("<trajectory-set name=\"w\">\n<joint-trajectory chains=\"head\" boundary=\"periodic\">\n"
                      "<waypoint time=\"0\" positions=\"0 0\"/>\n<waypoint time=\"1\" positions=\"0 0.1\"/>\n"
                      "</joint-trajectory>\n</trajectory-set>"),
             Catch::Contains("must end where it starts"));
}

TEMPLATE_TEST_CASE("a planned path is timed to follow its straight segments within the limits", "[motion][path]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainSet arms = ChainSet::of(m.chains.at("rightarm")) | ChainSet::of(m.chains.at("leftarm"));
  std::mt19937 rng(21);
  std::vector<JointVector<TestType>> path;
  for (int k = 0; k < 4; ++k) path.push_back(test::random_configuration(m, rng));
  path.insert(path.begin() + 2, path[1]);  // a repeated way-point is dropped
  const auto trajectory = time_path(m, arms, path);
  REQUIRE(trajectory.times().size() == 4);
  auto q = m.constant(0), qd = q, qdd = q;
  double worst_v = 0, worst_a = 0;
  std::vector<double> segment_peak(3, 0.0);
  for (int k = 0; k <= 6000; ++k) {
    const double t = trajectory.duration() * k / 6000.0;
    trajectory.evaluate(t, q, qd, qdd);
    const auto it = std::upper_bound(trajectory.times().begin(), trajectory.times().end(), t);
    const std::size_t segment = std::min<std::size_t>(static_cast<std::size_t>(it - trajectory.times().begin()) - 1, 2);
    const std::size_t from = segment == 0 ? 0 : segment + 1;  // indices into `path` (the repeat skipped)
    const auto& a = path[from];
    const auto& b = path[from + 1];
    // On the straight line from a to b: every joint at the same fraction of its way.
    double fraction = -1;
    for (int joint : trajectory.joints()) {
      const double span = b(joint) - a(joint);
      if (std::abs(span) < 1e-6) continue;
      const double f = (q(joint) - a(joint)) / span;
      if (fraction < 0) fraction = f;
      CHECK(f == Approx(fraction).margin(1e-9));
    }
    for (int joint : trajectory.joints()) {
      const double v = std::abs(qd(joint)) / m.max_velocity(joint),
                   acc = std::abs(qdd(joint)) / m.max_acceleration(joint);
      worst_v = std::max(worst_v, v);
      worst_a = std::max(worst_a, acc);
      segment_peak[segment] = std::max({segment_peak[segment], v, acc});
    }
  }
  CHECK(worst_v <= 1.0 + 1e-9);
  CHECK(worst_a <= 1.0 + 1e-6);
  for (double peak : segment_peak) CHECK(peak > 0.99);  // each segment is as short as its limits allow
  trajectory.evaluate(trajectory.duration(), q, qd, qdd);
  for (int joint : trajectory.joints()) CHECK(q(joint) == Approx(path.back()(joint)));
}
