// The replay page's content (viz/replay_page.hpp): its data, read back with a JSON parser, holds
// every kept sample's link poses as forward kinematics gives them, each link's chain, the objects
// and people with their poses (absent before they appear), names that cannot end the <script>
// they sit in, the timeline inline with its time axis, three.js and the page's script
// (viz/replay_page.js) inlined byte for byte. And the errors: no samples, the wrong robot, no
// three.js, no script. That the page draws the robot is tests/viz/replay_render.cmake's part, in
// headless Chromium.
#include "../exec/rig.hpp"
#include "../exec/scripted_task.hpp"
#include "../temp_dir.hpp"

#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/viz/replay_page.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

using namespace taskmatrix;
using test::params;
using test::Rig;
using test::scripted;

namespace {

// A JSON value, enough to read the page's data back.
struct Json {
  enum class Kind { null, boolean, number, string, array, object } kind = Kind::null;
  double number = 0;
  std::string text;
  std::vector<Json> items;
  std::map<std::string, Json> members;
  const Json& operator[](const std::string& key) const { return members.at(key); }
  const Json& operator[](std::size_t i) const { return items.at(i); }
};

// A strict recursive-descent JSON reader; throws std::runtime_error at the first fault.
class JsonReader {
public:
  explicit JsonReader(const std::string& text) : s_(text) {}
  Json document() {
    Json v = value();
    space();
    if (i_ != s_.size()) fail("text after the value");
    return v;
  }

private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("JSON: " + what + " at " + std::to_string(i_));
  }
  void space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  bool take(char c) {
    space();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!take(c)) fail(std::string("expected '") + c + "'");
  }
  std::string string() {
    expect('"');
    std::string out;
    while (true) {
      if (i_ >= s_.size()) fail("unterminated string");
      const char c = s_[i_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      const char e = s_.at(i_++);
      if (e == 'u') {
        const unsigned code = static_cast<unsigned>(std::stoul(s_.substr(i_, 4), nullptr, 16));
        i_ += 4;
        if (code >= 0x80) fail("only \\u00xx escapes are expected here");
        out += static_cast<char>(code);
      } else if (e == '"' || e == '\\' || e == '/') {
        out += e;
      } else {
        fail("escape not expected here");
      }
    }
  }
  Json value() {
    space();
    Json v;
    if (i_ >= s_.size()) fail("no value");
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      v.kind = Json::Kind::object;
      if (take('}')) return v;
      do {
        space();
        const std::string key = string();
        expect(':');
        v.members[key] = value();
      } while (take(','));
      expect('}');
    } else if (c == '[') {
      ++i_;
      v.kind = Json::Kind::array;
      if (take(']')) return v;
      do v.items.push_back(value());
      while (take(','));
      expect(']');
    } else if (c == '"') {
      v.kind = Json::Kind::string;
      v.text = string();
    } else if (s_.compare(i_, 4, "null") == 0) {
      i_ += 4;
    } else if (s_.compare(i_, 4, "true") == 0 || s_.compare(i_, 5, "false") == 0) {
      v.kind = Json::Kind::boolean;
      v.number = s_[i_] == 't';
      i_ += s_[i_] == 't' ? 4 : 5;
    } else {
      std::size_t used = 0;
      v.kind = Json::Kind::number;
      v.number = std::stod(s_.substr(i_, 32), &used);
      if (used == 0) fail("not a value");
      i_ += used;
    }
    return v;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

// The text of the element opened by `open` up to the next `</script>`.
std::string script_text(const std::string& html, const std::string& open) {
  const auto start = html.find(open);
  REQUIRE(start != std::string::npos);
  const auto from = start + open.size();
  return html.substr(from, html.find("</script>", from) - from);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string decode_base64(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0;
  int have = 0;
  for (const char c : text) {
    if (c == '=') break;
    bits = bits << 6 | static_cast<unsigned>(alphabet.find(c));
    have += 6;
    if (have >= 8) {
      have -= 8;
      out += static_cast<char>(bits >> have & 0xFFu);
    }
  }
  return out;
}

// A stand-in for three.js's module file: the page only inlines it (Chromium runs the real one).
std::string fake_three() {
  const std::string path = taskmatrix::test::tmp_dir() + "/fake-three.module.js";
  std::ofstream(path, std::ios::binary)
      << "export class WebGLRenderer {} // \xc3\xa9 bytes \x01\xff and </script> inside\n";
  return path;
}

const std::string odd_object = "late </script> & <co>";

}  // namespace

TEMPLATE_TEST_CASE(
    "the replay page holds the recorded run: link poses by forward kinematics, chains, objects, people, the timeline",
    "[viz][replay]", TASKMATRIX_TEST_ROBOTS) {
  using R = TestType;
  Rig<R> rig;
  const RobotModel<R>& model = test::model<R>();
  rig.world.objects.push_back(
      {"cup", Eigen::Isometry3d(Eigen::Translation3d(0.5, -0.3, 0.8)), Shape::cylinder(0.03, 0.1), {}});
  rig.world.people.push_back({"alice", Eigen::Vector3d(2.0, 1.0, 1.7)});
  const auto wave = rig.manager.request(scripted<R>("wave", "rightarm"), params({{"ticks", 150L}}));
  REQUIRE(wave);

  Recording<R> recording;
  for (int period = 0; period < 200; ++period) {
    if (period == 120)
      rig.world.objects.push_back(
          {odd_object, Eigen::Isometry3d(Eigen::Translation3d(1, 0, 0.2)), Shape::box(0.1, 0.2, 0.3), {}});
    rig.world.people[0].position.y() = 1.0 - 0.001 * period;
    RobotState<R> state = rig.sim.state();
    state.base.x = 0.002 * period;  // the base moves too
    recording.add(rig.sim.time(), state, rig.world);
    rig.cycle();
  }
  REQUIRE(rig.manager.status(wave.id) == TaskStatus::completed);
  REQUIRE(recording.size() == 200);

  ReplayOptions options;
  options.title = "replay <test> & co";
  options.three_module = fake_three();
  options.frame_rate = 50;  // samples are 2 ms apart: one in ten is kept, and the last
  const std::string html = replay_html(model, recording, &rig.manager.log(), options);

  // Nothing in the data can end its <script>: the three scripts end where they should.
  CHECK(count(html, "</script>") == 3);
  CHECK(html.find("<title>replay &lt;test&gt; &amp; co</title>") != std::string::npos);

  const Json data = JsonReader(script_text(html, "<script id=\"tm-data\" type=\"application/json\">")).document();
  CHECK(data["robot"].text == model.name);
  const auto& t = data["t"].items;
  REQUIRE(t.size() == 21);  // 0, 10, ..., 190 and the last (199)
  CHECK(t.front().number == Approx(recording.joints.time.front()));
  CHECK(t.back().number == Approx(recording.joints.time.back()));
  for (std::size_t k = 1; k < t.size(); ++k) CHECK(t[k].number > t[k - 1].number);

  const auto& links = data["links"].items;
  REQUIRE(links.size() == model.description.links.size());
  const auto& L = data["L"].items;
  REQUIRE(L.size() == t.size() * links.size() * 7);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const std::size_t s = k + 1 == t.size() ? 199 : 10 * k;
    for (std::size_t l = 0; l < links.size(); ++l) {
      const Eigen::Isometry3d expected =
          link_pose(model, static_cast<int>(l), recording.joints.position[s], recording.base[s]);
      const std::size_t at = (k * links.size() + l) * 7;
      const Eigen::Vector3d p(L[at].number, L[at + 1].number, L[at + 2].number);
      const Eigen::Quaterniond q(L[at + 6].number, L[at + 3].number, L[at + 4].number, L[at + 5].number);
      INFO("sample " << s << ", link " << model.description.links[l].name);
      CHECK((p - expected.translation()).norm() < 1e-3);
      CHECK(q.angularDistance(Eigen::Quaterniond(expected.linear())) < 1e-3);
    }
  }
  // The root stands where the base put it.
  CHECK(L[(20 * links.size()) * 7].number == Approx(0.002 * 199).margin(1e-4));

  // Each link moved by a rightarm joint belongs to that chain; the root to the base.
  CHECK(links[0]["chain"].text == model.chains[model.chains.at("base")].name);
  CHECK(links[0]["parent"].number == -1);
  const std::string arm = model.chains[model.chains.at("rightarm")].name;  // the dual-arm robot calls it arm_r
  for (const int joint : model.chains[model.chains.at("rightarm")].joints) {
    const auto& description =
        model.description.joints[static_cast<std::size_t>(model.joint_of_index[static_cast<std::size_t>(joint)])];
    const auto& link = links.at(static_cast<std::size_t>(description.child_link));
    CHECK(link["chain"].text == arm);
    CHECK(link["parent"].number == description.parent_link);
  }
  std::size_t shapes = 0;
  for (const auto& link : links) shapes += link["shapes"].items.size();
  std::size_t expected_shapes = 0;
  for (const auto& link : model.description.links) expected_shapes += link.collision.size();
  CHECK(shapes == expected_shapes);

  // Objects: the cup throughout; the late one absent until it appears, its name intact.
  const auto& objects = data["objects"].items;
  REQUIRE(objects.size() == 2);
  CHECK(objects[0]["name"].text == "cup");
  CHECK(objects[0]["shape"]["k"].text == "cylinder");
  CHECK(objects[0]["shape"]["r"].number == Approx(0.03));
  CHECK(objects[0]["poses"][0][2].number == Approx(0.8));
  CHECK(objects[1]["name"].text == odd_object);
  CHECK(objects[1]["shape"]["k"].text == "box");
  for (std::size_t k = 0; k < t.size(); ++k) CHECK((objects[1]["poses"][k].kind == Json::Kind::null) == (k < 12));
  const auto& people = data["people"].items;
  REQUIRE(people.size() == 1);
  CHECK(people[0]["name"].text == "alice");
  CHECK(people[0]["positions"][20][1].number == Approx(1.0 - 0.001 * 199).margin(1e-4));

  // The timeline is inline, with its time axis for the cursor, and the run's bar on its chain.
  CHECK(html.find("<?xml") == std::string::npos);
  CHECK(html.find("data-time-lo=\"") != std::string::npos);
  CHECK(html.find("data-plot-width=\"") != std::string::npos);
  CHECK(html.find("class=\"run\" data-task=\"" + std::to_string(wave.id) + "\" data-name=\"wave\" data-chain=\"" + arm +
                  "\"") != std::string::npos);

  // three.js, byte for byte.
  std::ifstream three(options.three_module, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(three)), std::istreambuf_iterator<char>());
  CHECK(decode_base64(script_text(html, "<script id=\"tm-three\" type=\"application/octet-stream\">")) == bytes);

  // Without a log: no timeline, the rest the same.
  const std::string bare = replay_html(model, recording, nullptr, options);
  CHECK(bare.find("<svg") == std::string::npos);
  CHECK(
      JsonReader(script_text(bare, "<script id=\"tm-data\" type=\"application/json\">")).document()["t"].items.size() ==
      21);
}

TEST_CASE("base64 as RFC 4648 gives it", "[viz][replay]") {
  using detail::replay::base64;
  CHECK(base64("").empty());
  CHECK(base64("f") == "Zg==");
  CHECK(base64("fo") == "Zm8=");
  CHECK(base64("foo") == "Zm9v");
  CHECK(base64("foob") == "Zm9vYg==");
  CHECK(base64("foobar") == "Zm9vYmFy");
  CHECK(base64(std::string("\0\xff\xfe", 3)) == "AP/+");
}

TEST_CASE("a replay page is refused, saying why, for no samples, the wrong robot or no three.js", "[viz][replay]") {
  using R = robots::Humanoid26;
  const RobotModel<R>& model = test::model<R>();
  RobotState<R> state(model);
  WorldState world;
  ReplayOptions options;
  options.three_module = fake_three();

  Recording<R> empty;
  CHECK_THROWS_WITH(replay_html(model, empty, nullptr, options), Catch::Contains("no samples"));

  Recording<R> recording;
  recording.add(0.0, state, world);
  recording.add(0.1, state, world);
  CHECK_THROWS_AS(recording.add(0.05, state, world), std::invalid_argument);  // time runs forwards
  CHECK_THROWS_AS(recording.add(std::nan(""), state, world), std::invalid_argument);
  CHECK(recording.size() == 2);

  Recording<R> ragged = recording;  // filled by hand, one column short
  ragged.base.pop_back();
  CHECK_THROWS_WITH(replay_html(model, ragged, nullptr, options), Catch::Contains("columns differ in length") &&
                                                                      Catch::Contains("2 times") &&
                                                                      Catch::Contains("1 base poses"));

  // A robot whose joint count is known only at run time can be handed another robot's recording.
  const auto runtime = io::load_robot_model<RuntimeRobot>(io::robots_directory() + "/dualarm/dualarm.chains.xml");
  Recording<RuntimeRobot> other;
  RobotState<RuntimeRobot> three_joints(runtime);
  three_joints.position.resize(3);
  three_joints.velocity.resize(3);
  other.add(0.0, three_joints, world);
  CHECK_THROWS_WITH(replay_html(runtime, other, nullptr, options),
                    Catch::Contains("has 3 values") && Catch::Contains(runtime.name));

  ReplayOptions missing = options;
  missing.three_module = "/nonexistent/three.module.min.js";
  CHECK_THROWS_WITH(replay_html(model, recording, nullptr, missing),
                    Catch::Contains("/nonexistent/three.module.min.js") && Catch::Contains("npm install three@"));

  ReplayOptions not_three = options;
  not_three.three_module = taskmatrix::test::tmp_dir() + "/not-three.js";
  std::ofstream(not_three.three_module) << "console.log('hello');\n";
  CHECK_THROWS_WITH(replay_html(model, recording, nullptr, not_three), Catch::Contains("not three.js's module build"));

  CHECK_NOTHROW(replay_html(model, recording, nullptr, options));
}

TEST_CASE("the replay page inlines its script from replay_page.js, and is refused, naming the path, without it",
          "[viz][replay]") {
  using R = robots::Humanoid26;
  const RobotModel<R>& model = test::model<R>();
  RobotState<R> state(model);
  WorldState world;
  Recording<R> recording;
  recording.add(0.0, state, world);
  recording.add(0.1, state, world);
  ReplayOptions options;
  options.three_module = fake_three();

  // By default the script is the file beside the header (TASKMATRIX_VIZ_DIR, from TaskMatrix::viz), inlined byte for byte.
  REQUIRE(std::getenv("TASKMATRIX_VIZ_DIR") == nullptr);
  REQUIRE(viz_directory() == TASKMATRIX_VIZ_DIR);
  std::ifstream file(viz_directory() + "/replay_page.js", std::ios::binary);
  const std::string script((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  REQUIRE(script.find("body.dataset.state = 'ready'") != std::string::npos);
  const std::string html = replay_html(model, recording, nullptr, options);
  CHECK(script_text(html, "<script type=\"module\">") == "\n" + script);

  // Given a script, the page inlines that one.
  ReplayOptions mine = options;
  mine.script = taskmatrix::test::tmp_dir() + "/my-replay.js";
  std::ofstream(mine.script, std::ios::binary) << "console.log('mine');\n";
  CHECK(script_text(replay_html(model, recording, nullptr, mine), "<script type=\"module\">") ==
        "\nconsole.log('mine');\n");

  // A missing script, given or found through $TASKMATRIX_VIZ_DIR, is refused, naming the path and what to do.
  ReplayOptions missing = options;
  missing.script = "/nonexistent/replay_page.js";
  CHECK_THROWS_AS(replay_html(model, recording, nullptr, missing), std::runtime_error);
  CHECK_THROWS_WITH(replay_html(model, recording, nullptr, missing), Catch::Contains("'/nonexistent/replay_page.js'") &&
                                                                         Catch::Contains("TASKMATRIX_VIZ_DIR") &&
                                                                         Catch::Contains("ReplayOptions::script"));
  const std::string empty_dir = taskmatrix::test::tmp_dir() + "/no-viz-files";
  std::filesystem::create_directories(empty_dir);
  ::setenv("TASKMATRIX_VIZ_DIR", empty_dir.c_str(), 1);
  CHECK(viz_directory() == empty_dir);
  CHECK_THROWS_WITH(replay_html(model, recording, nullptr, options),
                    Catch::Contains("'" + empty_dir + "/replay_page.js'") && Catch::Contains("TASKMATRIX_VIZ_DIR"));
  CHECK_NOTHROW(replay_html(model, recording, nullptr, mine));  // a script given still wins
  ReplayOptions folder = options;
  folder.script = empty_dir;  // not a file
  CHECK_THROWS_WITH(replay_html(model, recording, nullptr, folder), Catch::Contains("'" + empty_dir + "'"));
  ::unsetenv("TASKMATRIX_VIZ_DIR");
  CHECK_NOTHROW(replay_html(model, recording, nullptr, options));
}
