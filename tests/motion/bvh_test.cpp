// Motion capture (issue 17): BVH files read with the loaders' rules, retargeted onto the
// humanoid26 through a mapping file, and compared with the hand-written motions they perform; the
// result inside every limit, mirrorable, saved and read back; hostile captures and mappings refused
// with the file, the line and what to do.
#include "../load_error.hpp"
#include "../temp_dir.hpp"
#include "../test_robots.hpp"

#include <taskmatrix/io/bvh_mapping_file.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>

#include <catch2/catch.hpp>

#include <fstream>
#include <random>

using namespace taskmatrix;

namespace {
using test::Humanoid26;

std::string capture(const std::string& name) { return io::robots_directory() + "/capture/" + name; }
std::string humanoid_file(const std::string& name) { return io::robots_directory() + "/humanoid26/" + name; }

RetargetResult<Humanoid26> retarget(const std::string& clip) {
  const auto& model = test::model<Humanoid26>();
  return io::retarget_bvh_file(model, capture(clip + ".bvh"), humanoid_file("capture/" + clip + ".mapping.xml"),
                               model.constant(0));
}

// The largest position difference between two sets over their joints, each sampled at the same
// fraction of its own duration (the retargeted one may be retimed slower).
// `fractions` empty: 401 evenly spaced.
double largest_difference(const TrajectorySet<Humanoid26>& a, const TrajectorySet<Humanoid26>& b,
                          std::vector<double> fractions = {}) {
  const auto& model = test::model<Humanoid26>();
  JointVector<Humanoid26> qa = model.constant(0), qb = model.constant(0), v = qa, acc = qa;
  double worst = 0;
  if (fractions.empty())
    for (int k = 0; k <= 400; ++k) fractions.push_back(k / 400.0);
  for (const double u : fractions) {
    a.evaluate(u * a.duration(), qa, v, acc);
    b.evaluate(u * b.duration(), qb, v, acc);
    for (const auto& trajectory : b.trajectories())
      for (int joint : trajectory.joints()) worst = std::max(worst, std::abs(qa(joint) - qb(joint)));
  }
  return worst;
}

// The worst ratio of |velocity| and |acceleration| to their limits, and whether every position is
// inside its limits, over a grid offset from the way-points.
struct LimitsSeen {
  double velocity = 0, acceleration = 0;
  bool positions_inside = true;
};
LimitsSeen limits_seen(const TrajectorySet<Humanoid26>& set) {
  const auto& model = test::model<Humanoid26>();
  JointVector<Humanoid26> q = model.constant(0), qd = q, qdd = q;
  LimitsSeen seen;
  for (int k = 0; k <= 2000; ++k) {
    set.evaluate(set.duration() * (k + 0.31) / 2001.0, q, qd, qdd);
    for (const auto& trajectory : set.trajectories())
      for (int j : trajectory.joints()) {
        seen.velocity = std::max(seen.velocity, std::abs(qd(j)) / model.max_velocity(j));
        seen.acceleration = std::max(seen.acceleration, std::abs(qdd(j)) / model.max_acceleration(j));
        if (q(j) < model.lower(j) - 1e-9 || q(j) > model.upper(j) + 1e-9) seen.positions_inside = false;
      }
  }
  return seen;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = test::tmp_dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A one-joint skeleton whose channel line is `channels` and whose frames are `frames`.
std::string small_bvh(const std::string& frames_text, int frames,
                      const std::string& channels = "CHANNELS 3 Zrotation Xrotation Yrotation",
                      const std::string& frame_time = "0.0333333") {
  return "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  " + channels + "\n  JOINT Arm\n  {\n    OFFSET 0 1 0\n    " +
         channels +
         "\n    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}\nMOTION\nFrames: " + std::to_string(frames) +
         "\nFrame Time: " + frame_time + "\n" + frames_text;
}
}  // namespace

TEST_CASE("a BVH file's skeleton, channels and frames are read as written", "[bvh]") {
  const BvhMotion clip = io::read_bvh(capture("wave.bvh"));
  CHECK(clip.joints.size() == 19);
  CHECK(clip.channel_count == 6 + 18 * 3);
  CHECK(clip.frames() == 31);
  CHECK(clip.frame_time == Approx(1.0 / 30).epsilon(1e-5));
  CHECK(clip.duration() == Approx(1.0).epsilon(1e-5));
  const int arm = clip.find("RightArm");
  REQUIRE(arm >= 0);
  CHECK(clip.joints[static_cast<std::size_t>(arm)].parent == clip.find("RightShoulder"));
  CHECK(clip.joints[static_cast<std::size_t>(arm)].offset.isApprox(Eigen::Vector3d(-13, 0, 0)));
  CHECK(clip.find("Nobody") == -1);
  // The local rotation composes the channels in their order: Z, then X, then Y.
  const BvhJoint& j = clip.joints[static_cast<std::size_t>(arm)];
  const double* row = clip.values.data() + 7 * static_cast<std::size_t>(clip.channel_count) + j.first_channel;
  const double d = 3.14159265358979323846 / 180;
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(row[0] * d, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(row[1] * d, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(row[2] * d, Eigen::Vector3d::UnitY()))
                                       .toRotationMatrix();
  CHECK(clip.local_rotation(7, arm).isApprox(expected, 1e-12));
}

TEST_CASE("the captured wave retargets onto the humanoid26 as its hand-written wave, within limits", "[bvh]") {
  const auto& model = test::model<Humanoid26>();
  const auto result = retarget("wave");
  const auto hand = io::read_trajectory_set(model, humanoid_file("motions/wave.xml"));
  REQUIRE(result.motion.trajectories().size() == 1);
  CHECK(result.motion.chains() == model.chains.set_of("rightarm"));
  CHECK(result.motion.periodic());
  CHECK(result.clamped == 0);
  // The clip is a sine on the elbow through the hand-written way-points, plus 0.15 degrees of
  // capture jitter per channel; the hand-written wave is a periodic cubic through five way-points.
  const double difference = largest_difference(result.motion, hand);
  INFO("largest difference from the hand-written wave: " << difference << " rad");
  CHECK(difference < 0.03);
  const LimitsSeen seen = limits_seen(result.motion);
  CHECK(seen.positions_inside);
  CHECK(seen.velocity <= 1.0);
  CHECK(seen.acceleration <= 1.0);
  // Mirrored onto the left arm it is the hand-written wave mirrored.
  const auto left = result.motion.mirrored(model);
  CHECK(left.chains() == model.chains.set_of("leftarm"));
  CHECK(largest_difference(left, hand.mirrored(model)) < 0.03);
}

TEST_CASE("the captured bow retargets onto the head and legs as the hand-written bow", "[bvh]") {
  const auto& model = test::model<Humanoid26>();
  const auto result = retarget("bow");
  const auto hand = io::read_trajectory_set(model, humanoid_file("motions/bow.xml"));
  CHECK(result.motion.chains() == model.chains.set_of("head rightleg leftleg"));
  CHECK(result.factor >= 1.0);
  // The performer holds the hand-written way-points' poses (down at 1 s, held to 2 s) with quintic
  // ease between them; the hand-written spline through those four way-points does not hold still
  // between 1 and 2 s, so the two are compared where the way-points are.
  const double difference = largest_difference(result.motion, hand, {0.0, 1.0 / 3, 2.0 / 3, 1.0});
  INFO("largest difference from the hand-written bow's way-points: " << difference << " rad");
  CHECK(difference < 0.03);
  CHECK(limits_seen(result.motion).positions_inside);
}

TEST_CASE("a capture faster than the robot can follow is slowed to its limits, and says which", "[bvh]") {
  const auto& model = test::model<Humanoid26>();
  BvhMotion clip = io::read_bvh(capture("wave.bvh"));
  clip.frame_time /= 8;  // the same wave eight times as fast
  const auto mapping = io::read_bvh_mapping(model, humanoid_file("capture/wave.mapping.xml"));
  const auto result = retarget_bvh(model, clip, mapping, model.constant(0));
  CHECK(result.factor > 1.5);
  CHECK_THAT(result.limiting, Catch::Contains("of r_"));
  const LimitsSeen seen = limits_seen(result.motion);
  CHECK(seen.velocity <= 1.0);
  CHECK(seen.acceleration <= 1.0);
  CHECK(std::max(seen.velocity, seen.acceleration) > 0.9);  // slowed no more than the limits need
}

TEST_CASE("a clip of more way-points than the limit is refused, saying how to sample it", "[bvh]") {
  const auto& model = test::model<Humanoid26>();
  BvhMotion clip = io::read_bvh(capture("wave.bvh"));
  const auto per_frame = static_cast<std::size_t>(clip.channel_count);
  clip.values.resize(per_frame * (max_retarget_waypoints + 1));
  for (std::size_t f = 31; f <= max_retarget_waypoints; ++f)
    std::copy_n(clip.values.begin() + static_cast<std::ptrdiff_t>((f % 30) * per_frame), per_frame,
                clip.values.begin() + static_cast<std::ptrdiff_t>(f * per_frame));
  auto mapping = io::read_bvh_mapping(model, humanoid_file("capture/wave.mapping.xml"));
  mapping.every = 1;
  const LoadError error = test::load_error([&] { retarget_bvh(model, clip, mapping, model.constant(0)); });
  CHECK_THAT(error.message(), Catch::Contains("20001 way-points") && Catch::Contains("every=\"2\""));
  mapping.every = 2;
  mapping.boundary = Boundary::rest;
  CHECK(retarget_bvh(model, clip, mapping, model.constant(0)).motion.trajectories()[0].times().size() == 10001);
}

TEST_CASE("positions past a joint limit are clamped and counted, or refused at the map's line", "[bvh]") {
  const auto& model = test::model<Humanoid26>();
  const BvhMotion clip = io::read_bvh(capture("wave.bvh"));
  // An offset that pushes the elbow's swing past its upper limit (0) for part of every period.
  const std::string text =
      "<bvh-mapping name=\"wave\" chains=\"rightarm\" boundary=\"periodic\"%s>\n"
      "  <map bvh=\"RightArm\" joints=\"r_shoulder_pitch r_shoulder_roll r_shoulder_yaw\" axes=\"x z y\"/>\n"
      "  <map bvh=\"RightForeArm\" joints=\"r_elbow\" axes=\"x\" offsets=\"1.3\"/>\n"
      "  <hold joint=\"r_wrist\" position=\"0\"/>\n</bvh-mapping>\n";
  char clamp[1024], refuse[1024];
  std::snprintf(clamp, sizeof clamp, text.c_str(), "");
  std::snprintf(refuse, sizeof refuse, text.c_str(), " out-of-limits=\"refuse\"");
  const auto clamped =
      retarget_bvh(model, clip, io::read_bvh_mapping(model, write_file("clamp.xml", clamp)), model.constant(0));
  CHECK(clamped.clamped > 0);
  CHECK(clamped.worst_joint == "r_elbow");
  CHECK(clamped.worst_excess == Approx(0.2).margin(0.01));
  CHECK(limits_seen(clamped.motion).positions_inside);
  const std::string path = write_file("refuse.xml", refuse);
  const LoadError error =
      test::load_error([&] { retarget_bvh(model, clip, io::read_bvh_mapping(model, path), model.constant(0)); });
  CHECK(error.file() == path);
  CHECK(error.line() == 3);
  CHECK_THAT(error.message(),
             Catch::Contains("r_elbow") && Catch::Contains("outside its limits") && Catch::Contains("frame "));
}

TEST_CASE("the Euler decomposition of a map recovers the rotation, and unwraps from frame to frame", "[bvh]") {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1);
  BvhJointMap map;
  map.joints = {0, 1, 2};
  map.signs = {1, -1, 1};
  map.offsets = {0, 0, 0};
  for (const auto& axes : {std::vector<int>{0, 2, 1}, std::vector<int>{2, 0, 1}, std::vector<int>{1, 2, 0}}) {
    map.axes = axes;
    for (int n = 0; n < 200; ++n) {
      const Eigen::Matrix3d r = (Eigen::AngleAxisd(angle(random), Eigen::Vector3d::Unit(axes[0])) *
                                 Eigen::AngleAxisd(angle(random), Eigen::Vector3d::Unit(axes[1])) *
                                 Eigen::AngleAxisd(angle(random), Eigen::Vector3d::Unit(axes[2])))
                                    .toRotationMatrix();
      const auto a = taskmatrix::detail::map_angles(map, r, nullptr);
      const Eigen::Matrix3d back = (Eigen::AngleAxisd(map.signs[0] * a[0], Eigen::Vector3d::Unit(axes[0])) *
                                    Eigen::AngleAxisd(map.signs[1] * a[1], Eigen::Vector3d::Unit(axes[1])) *
                                    Eigen::AngleAxisd(map.signs[2] * a[2], Eigen::Vector3d::Unit(axes[2])))
                                       .toRotationMatrix();
      REQUIRE(back.isApprox(r, 1e-9));
    }
  }
  // A twist turning steadily through a full turn and more: no jump of 2 pi where it passes pi.
  BvhJointMap twist;
  twist.joints = {0};
  twist.axes = {1};
  twist.signs = {1};
  twist.offsets = {0};
  std::array<double, 3> previous{0, 0, 0};
  for (int k = 1; k <= 100; ++k) {
    const double turned = k * 0.08;  // up to 8 rad
    const auto a = taskmatrix::detail::map_angles(
        twist, Eigen::AngleAxisd(turned, Eigen::Vector3d::UnitY()).toRotationMatrix(), &previous);
    REQUIRE(a[0] == Approx(turned).margin(1e-9));
    previous = a;
  }
}

TEST_CASE("a retargeted motion saved as a trajectory-set file reads back the same", "[bvh]") {
  const auto& model = test::model<Humanoid26>();
  const auto result = retarget("bow");
  const std::string path = test::tmp_dir() + "/captured-bow.xml";
  io::save_trajectory_set(model, result.motion, path);
  const auto back = io::read_trajectory_set(model, path);
  CHECK(back.name() == "bow");
  CHECK(back.chains() == result.motion.chains());
  CHECK(back.duration() == Approx(result.motion.duration()).epsilon(1e-8));
  CHECK(largest_difference(back, result.motion) < 1e-7);
}

TEST_CASE("a hostile BVH file is refused with its line and what is wrong", "[bvh]") {
  struct Case {
    std::string text;
    int line;
    std::string says;
  };
  const std::string two_frames = "0 0 0 0 0 0\n0 0 0 0 0 0\n";
  std::string deep = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int i = 1; i <= 300; ++i) deep += "JOINT J" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  const std::vector<Case> cases = {
      {"ROOT Hips\n", 1, "expected 'HIERARCHY'"},
      {small_bvh(two_frames, 2, "CHANNELS 3 Zrotation Wrotation Yrotation"), 5, "unknown channel 'Wrotation'"},
      {small_bvh(two_frames, 2, "CHANNELS 2 Zrotation Zrotation"), 5, "listed twice"},
      {small_bvh(two_frames, 2, "CHANNELS 9 Zrotation"), 5, "0 to 6 channels"},
      {small_bvh("0 0 0 0 0 0\n", 2), 20, "ends after 1 of the 2 frames"},
      {small_bvh("0 0 0 0 0\n0 0 0 0 0 0\n", 2), 19, "has 5 values, expected 6"},
      {small_bvh("0 0 0 0 0 0 0\n0 0 0 0 0 0\n", 2), 19, "more than the 6 values"},
      {small_bvh("0 0 0 nan 0 0\n0 0 0 0 0 0\n", 2), 19, "finite number"},
      {small_bvh(two_frames + "1 2 3\n", 2), 21, "more values after the 2 frames"},
      {small_bvh(two_frames, 2, "CHANNELS 3 Zrotation Xrotation Yrotation", "0"), 18, "frame time must be positive"},
      {small_bvh(two_frames, 1000000000), 17, "from 1 to 864000"},
      {small_bvh(two_frames, 2) + std::string(1, '\0'), 21, "is not text"},
      {small_bvh("\n\n", 2, "CHANNELS 0"), 15, "no channels"},
      {"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT A\n{\n", 6, "a second joint called 'A'"},
      {"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nROOT B\n", 7, "a second ROOT"},
      {"HIERARCHY\nROOT A\n{\nOFFSET 0 x 0\n", 4, "an OFFSET value must be a finite number, not 'x'"},
      {deep, 1026, "nest more than 256 levels"},
      {"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT\n", 7, "needs a name"},
      {"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nJUNK\n", 6, "expected JOINT, End Site or '}'"},
  };
  for (const Case& c : cases) {
    INFO(c.text.substr(0, 200));
    const LoadError error = test::load_error([&] { io::parse_bvh("clip.bvh", c.text); });
    CHECK(error.file() == "clip.bvh");
    CHECK(error.line() == c.line);
    CHECK_THAT(error.message(), Catch::Contains(c.says));
  }
  // Through the file reader: the file's own rules (a directory is not a capture).
  const LoadError folder = test::load_error([&] { io::read_bvh(test::tmp_dir()); });
  CHECK(folder.file() == test::tmp_dir());
}

TEST_CASE("a mapping that leaves a joint out, names what the robot or capture lacks, or is not periodic is refused",
          "[bvh]") {
  const auto& model = test::model<Humanoid26>();
  const BvhMotion clip = io::read_bvh(capture("wave.bvh"));
  auto mapping_error = [&](const std::string& body, const std::string& root = "chains=\"rightarm\"",
                           const BvhMotion* other = nullptr) {
    const std::string path =
        write_file("mapping.xml", "<bvh-mapping name=\"m\" " + root + ">\n" + body + "</bvh-mapping>\n");
    return test::load_error(
        [&] { retarget_bvh(model, other ? *other : clip, io::read_bvh_mapping(model, path), model.constant(0)); });
  };
  const std::string shoulder =
      "  <map bvh=\"RightArm\" joints=\"r_shoulder_pitch r_shoulder_roll r_shoulder_yaw\" axes=\"x z y\"/>\n";
  const std::string elbow = "  <map bvh=\"RightForeArm\" joints=\"r_elbow\" axes=\"x\"/>\n";
  auto e = mapping_error(shoulder + elbow);
  CHECK(e.line() == 1);
  CHECK_THAT(e.message(), Catch::Contains("'r_wrist'") && Catch::Contains("neither mapped nor held"));
  e = mapping_error(shoulder + elbow + "  <map bvh=\"Tail\" joints=\"r_wrist\" axes=\"y\"/>\n");
  CHECK(e.line() == 4);
  CHECK_THAT(e.message(), Catch::Contains("no joint 'Tail'"));
  e = mapping_error(shoulder + elbow + "  <map bvh=\"RightHand\" joints=\"r_wrist\" axes=\"w\"/>\n");
  CHECK(e.line() == 4);
  CHECK_THAT(e.message(), Catch::Contains("axes are x, y or z"));
  e = mapping_error(shoulder + elbow + "  <map bvh=\"RightHand\" joints=\"r_tail\" axes=\"y\"/>\n");
  CHECK_THAT(e.message(), Catch::Contains("no joint 'r_tail'"));
  e = mapping_error(shoulder + elbow + "  <map bvh=\"RightHand\" joints=\"r_elbow\" axes=\"y\"/>\n");
  CHECK(e.line() == 4);
  CHECK_THAT(e.message(), Catch::Contains("driven twice"));
  e = mapping_error(shoulder + elbow + "  <map bvh=\"RightHand\" joints=\"l_wrist\" axes=\"y\"/>\n");
  CHECK_THAT(e.message(), Catch::Contains("not in the mapping's chains"));
  e = mapping_error("  <map bvh=\"RightArm\" joints=\"r_shoulder_pitch r_shoulder_roll\" axes=\"x x\"/>\n");
  CHECK_THAT(e.message(), Catch::Contains("axes of one map must differ"));
  // The first 20 frames of the wave, two thirds of a period: the elbow does not end where it starts.
  BvhMotion part = clip;
  part.values.resize(20 * static_cast<std::size_t>(part.channel_count));
  e = mapping_error(shoulder + elbow + "  <hold joint=\"r_wrist\" position=\"0\"/>\n",
                    "chains=\"rightarm\" boundary=\"periodic\"", &part);
  CHECK(e.line() == 1);
  CHECK_THAT(e.message(),
             Catch::Contains("periodic") && Catch::Contains("'r_elbow'") && Catch::Contains("whole periods"));
}
