#pragma once
/// \file matrix_file.hpp
/// Reads and writes task matrix files (paper Figure 2): conditions, task programs and macro tasks
/// described in XML, robot-independent, loaded into a TaskMatrix<R> in one edit (all or nothing)
/// and written back from the definitions kept with each entry. The format is documented in
/// docs/matrix-format.md.
///
///     io::MatrixContext<R> context(model);
///     context.planner = planner;        // std::shared_ptr<MotionPlanningSkill<R>>
///     context.grasping = grasping;      // std::shared_ptr<GraspingSkill<R>>
///     io::add_builtin_procedures(context);  // reach.so, grasp.so, release.so, facing.so
///     TaskMatrix<R> matrix(model);
///     io::load_matrix(matrix, "robots/paper-figure2.matrix.xml", context);
///     io::save_matrix_file(*matrix.snapshot(), "out.matrix.xml");
///
/// The skills are abstract (skill/motion_planning.hpp, skill/grasping.hpp): this header needs
/// TaskMatrix::io and TaskMatrix::exec (pugixml, muParser), not FCL or OMPL.

#include <taskmatrix/condition/chain_free.hpp>
#include <taskmatrix/condition/composite.hpp>
#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/io/detail/xml_document.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/motion/retiming.hpp>
#include <taskmatrix/skill/grasping.hpp>
#include <taskmatrix/skill/motion_planning.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/facing.hpp>
#include <taskmatrix/task/grasp_release.hpp>
#include <taskmatrix/task/plugin.hpp>
#include <taskmatrix/task/postural.hpp>
#include <taskmatrix/task/reach.hpp>

#include <pugixml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace taskmatrix::io {

template <class R>
struct MatrixContext;

/// What a procedural factory is given to make the task of one `<procedural>` element.
template <class R>
struct ProceduralSpec {
  std::string name;                 ///< the element's `name`: the task's name
  std::string library;              ///< the element's `library` (`grasp.so`)
  std::string chains;               ///< `kinematic-chain` as written; empty when absent
  ParameterSchema parameters;       ///< `parameters` as declared; empty when absent
  std::vector<std::pair<std::string, std::string>> procedural_parameters; ///< `procedural-parameters`, in order
  const MatrixContext<R>* context = nullptr; ///< the robot, its skills and folders
  Origin origin;                    ///< where the element is
  /// Reads a posture file of the robot by file name (`grasp-posture.xml`), once per load, and
  /// records it as used by the task. Throws LoadError at the element when it cannot be read.
  std::function<std::shared_ptr<const Posture<R>>(const std::string&)> posture;
  /// Reads a trajectory-set file of the robot by file name, like `posture`.
  std::function<std::shared_ptr<const TrajectorySet<R>>(const std::string&)> motion;

  /// The robot.
  const RobotModel<R>& model() const noexcept { return *context->model; }
  /// The procedural parameter `key`, or nullptr.
  const std::string* procedural(std::string_view key) const noexcept {
    for (const auto& [k, v] : procedural_parameters)
      if (k == key) return &v;
    return nullptr;
  }
  /// Throws ModelError for a procedural parameter not in `keys`, saying which ones the library takes.
  void allow_procedural(std::initializer_list<const char*> keys) const {
    for (const auto& [k, v] : procedural_parameters) {
      (void)v;
      if (std::none_of(keys.begin(), keys.end(), [&](const char* key) { return k == key; })) {
        std::string list;
        for (const char* key : keys) list += std::string(list.empty() ? "" : ", ") + key;
        throw ModelError("library '" + library + "' has no procedural parameter '" + k + "' (" +
                         (list.empty() ? std::string("it takes none") : "it takes " + list) + "): remove it or correct its name");
      }
    }
  }
};

/// Makes the task of a `<procedural>` element. The task is new: the loader then adds the
/// element's preconditions, inconditions and tags to it, and the matrix owns it. Throws
/// ModelError (or LoadError) when the element does not suit the library; the loader reports it
/// at the element.
template <class R>
using ProceduralFactory = std::function<std::shared_ptr<Task<R>>(const ProceduralSpec<R>&)>;

/// Everything a matrix file is loaded against: the robot, where its postures and motions are, the
/// skills the built-in tasks use, and the procedural libraries known by name.
template <class R>
struct MatrixContext {
  /// The context of `robot`, its postures and motions in `<robots_directory()>/<R::name>/postures`
  /// and `/motions` (change posture_directory and motion_directory for a robot kept elsewhere).
  explicit MatrixContext(const RobotModel<R>& robot)
      : MatrixContext(robot, robots_directory() + "/" + std::string(R::name) + "/postures",
                      robots_directory() + "/" + std::string(R::name) + "/motions") {}
  /// The context of `robot` with its postures in `postures` and its motions in `motions`.
  MatrixContext(const RobotModel<R>& robot, std::string postures, std::string motions)
      : model(&robot), posture_directory(std::move(postures)), motion_directory(std::move(motions)) {}

  const RobotModel<R>* model;                        ///< the robot (must outlive the tasks loaded)
  std::string posture_directory;                     ///< where `posture="x.xml"` files are
  std::string motion_directory;                      ///< where `trajectory-set="x.xml"` files are
  std::shared_ptr<MotionPlanningSkill<R>> planner;   ///< for postural tasks and reach.so; null: they are refused
  std::shared_ptr<GraspingSkill<R>> grasping;        ///< for grasp.so (and reach.so's `object`); null: grasp.so is refused
  InverseDynamicsFunction<R> inverse_dynamics;       ///< optional: effort limits in canned tasks' retiming
  std::map<std::string, ProceduralFactory<R>> procedures; ///< by library name; any other library is a plugin file
};

/// Registers the built-in procedural libraries in `context`: `reach.so` (ReachTask: planner and
/// grasping), `grasp.so` (GraspTask: grasping; procedural parameter `posture`, the closed hand),
/// `release.so` (ReleaseTask; procedural parameter `posture`, default `ungrasp-posture.xml`) and
/// `facing.so` (FacingTask).
template <class R>
void add_builtin_procedures(MatrixContext<R>& context) {
  context.procedures["reach.so"] = [](const ProceduralSpec<R>& spec) -> std::shared_ptr<Task<R>> {
    spec.allow_procedural({});
    if (!spec.context->planner)
      throw ModelError("library 'reach.so' needs a motion-planning skill: set MatrixContext::planner before loading");
    return std::make_shared<ReachTask<R>>(spec.context->planner, spec.name, spec.context->grasping);
  };
  context.procedures["grasp.so"] = [](const ProceduralSpec<R>& spec) -> std::shared_ptr<Task<R>> {
    spec.allow_procedural({"posture"});
    if (!spec.context->grasping)
      throw ModelError("library 'grasp.so' needs a grasping skill: set MatrixContext::grasping before loading");
    std::optional<Posture<R>> closed;
    if (const std::string* file = spec.procedural("posture")) {
      closed = *spec.posture(*file);
      const auto& table = spec.model().chains;
      const auto hands = table.find_abstract("singlehand");
      bool hand = false;
      std::string candidates;
      if (hands)
        for (ChainId id : table.abstract_chains()[*hands].candidates) {
          hand = hand || (closed->chains.size() == 1 && closed->chains.contains(id));
          candidates += (candidates.empty() ? "" : ", ") + table[id].name;
        }
      if (!hand)
        throw ModelError("the closed-hand posture '" + *file + "' must cover a single hand chain (" +
                         (candidates.empty() ? std::string("this robot has no singlehand chain") : "one of " + candidates) +
                         "): name a posture of one hand");
    }
    return std::make_shared<GraspTask<R>>(spec.context->grasping, spec.name, std::move(closed));
  };
  context.procedures["release.so"] = [](const ProceduralSpec<R>& spec) -> std::shared_ptr<Task<R>> {
    spec.allow_procedural({"posture"});
    const std::string* file = spec.procedural("posture");
    return std::make_shared<ReleaseTask<R>>(*spec.posture(file ? *file : std::string("ungrasp-posture.xml")), spec.name);
  };
  context.procedures["facing.so"] = [](const ProceduralSpec<R>& spec) -> std::shared_ptr<Task<R>> {
    spec.allow_procedural({});
    return std::make_shared<FacingTask<R>>(spec.name);
  };
}

namespace detail {

// A task presented under another name (a plugin's task named by the element).
template <class R>
class RenamedTask final : public Task<R> {
public:
  RenamedTask(std::string name, std::shared_ptr<const Task<R>> inner)
      : Task<R>(std::move(name), inner->task_class(), inner->chains(), inner->schema()), inner_(std::move(inner)) {
    for (const auto& tag : inner_->tags()) this->tag(tag);
    for (const auto& c : inner_->preconditions()) this->require(c);
    for (const auto& c : inner_->inconditions()) this->maintain(c);
  }
  ChainRequest chain_request(const RobotModel<R>& model) const override { return inner_->chain_request(model); }
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override {
    return inner_->instantiate(model, parameters);
  }

private:
  std::shared_ptr<const Task<R>> inner_;
};

inline std::vector<std::string> words_of(std::string_view text) {
  std::vector<std::string> words;
  ChainTable::for_each_word(text, [&](std::string_view word) { words.emplace_back(word); });
  return words;
}

inline std::string join_words(const std::vector<std::string>& words, const char* separator = " ") {
  std::string out;
  for (const auto& word : words) out += (out.empty() ? "" : separator) + word;
  return out;
}

// A finite number, the whole of `text`.
inline std::optional<double> parse_double(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  return value;
}

inline std::optional<std::vector<double>> parse_numbers(const std::string& text) {
  std::vector<double> values;
  for (const auto& word : words_of(text)) {
    const auto value = parse_double(word);
    if (!value) return std::nullopt;
    values.push_back(*value);
  }
  return values;
}

/// `text` as a value of `type`: float (a number), int, bool (`true`/`false`), string, object and
/// person (the text), vector (`x y z`), pose (`x y z` or `x y z roll pitch yaw`, rad, about the
/// fixed x, y and z axes). Throws ModelError saying what was expected.
inline ParameterValue parse_value(ParameterType type, const std::string& text) {
  auto bad = [&](const char* expected) {
    return ModelError("'" + text + "' is not a valid " + std::string(type_name(type)) + " (expected " + expected + ")");
  };
  switch (type) {
    case ParameterType::floating: {
      const auto value = parse_double(text);
      if (!value) throw bad("a number such as 1.5");
      return *value;
    }
    case ParameterType::integer: {
      char* end = nullptr;
      errno = 0;
      const long value = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE) throw bad("a whole number such as 3");
      return value;
    }
    case ParameterType::boolean:
      if (text == "true") return true;
      if (text == "false") return false;
      throw bad("true or false");
    case ParameterType::text:
    case ParameterType::object:
    case ParameterType::person: return text;
    case ParameterType::vector3: {
      const auto values = parse_numbers(text);
      if (!values || values->size() != 3) throw bad("three numbers, 'x y z'");
      return Eigen::Vector3d((*values)[0], (*values)[1], (*values)[2]);
    }
    case ParameterType::pose: {
      const auto values = parse_numbers(text);
      if (!values || (values->size() != 3 && values->size() != 6)) throw bad("'x y z' or 'x y z roll pitch yaw'");
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = Eigen::Vector3d((*values)[0], (*values)[1], (*values)[2]);
      if (values->size() == 6)
        pose.linear() = (Eigen::AngleAxisd((*values)[5], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd((*values)[4], Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd((*values)[3], Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
      return pose;
    }
  }
  throw bad("a value");
}

// The declarative form of an element: name, attributes in order, element children recursively.
inline Definition make_definition(const pugi::xml_node& node) {
  Definition definition;
  definition.element = node.name();
  for (const auto& attribute : node.attributes()) definition.attributes.emplace_back(attribute.name(), attribute.value());
  for (const auto& child : node.children())
    if (child.type() == pugi::node_element) definition.children.push_back(make_definition(child));
  return definition;
}

inline void write_definition(pugi::xml_node parent, const Definition& definition) {
  pugi::xml_node node = parent.append_child(definition.element.c_str());
  for (const auto& [key, value] : definition.attributes) node.append_attribute(key.c_str()).set_value(value.c_str());
  for (const auto& child : definition.children) write_definition(node, child);
}

// The loader of one document into one edit.
template <class R>
class MatrixLoader {
public:
  MatrixLoader(const XmlDocument& xml, const MatrixContext<R>& context, MatrixEdit<R>& edit)
      : xml_(xml), context_(context), model_(*context.model), edit_(edit) {}

  void load() {
    collect();
    for (auto& item : conditions_) resolve_condition(item.name, item.node);
    for (auto& item : tasks_) resolve_task(item.name, item.node);
    commit();
  }

private:
  struct ConditionItem {
    pugi::xml_node node;
    std::string name;
    int mark = 0;  // 1: being resolved, 2: done
    std::optional<Condition<R>> condition;
    EntryInfo info;
  };
  struct TaskItem {
    pugi::xml_node node;
    std::string name;
    int mark = 0;
    std::shared_ptr<const Task<R>> task;
    std::string kind;
    EntryInfo info;
  };

  [[noreturn]] void fail(const pugi::xml_node& node, const std::string& message) const { xml_.fail(node, message); }

  void allow(const pugi::xml_node& node, std::initializer_list<std::initializer_list<const char*>> lists) const {
    for (const auto& attribute : node.attributes()) {
      bool ok = false;
      for (const auto& list : lists)
        ok = ok || std::any_of(list.begin(), list.end(), [&](const char* name) { return std::string_view(attribute.name()) == name; });
      if (!ok) {
        std::string names;
        for (const auto& list : lists)
          for (const char* name : list) names += std::string(names.empty() ? "" : ", ") + name;
        fail(node, "unknown attribute '" + std::string(attribute.name()) + "' (" + (names.empty() ? std::string("it takes none") : "allowed: " + names) +
                       "): remove it or correct its spelling");
      }
    }
  }

  std::optional<std::string> optional(const pugi::xml_node& node, const char* name) const {
    const auto attribute = node.attribute(name);
    if (!attribute) return std::nullopt;
    return std::string(attribute.value());
  }

  std::string required(const pugi::xml_node& node, const char* name, const char* what) const {
    const auto attribute = node.attribute(name);
    if (!attribute || std::string_view(attribute.value()).empty())
      fail(node, "missing attribute '" + std::string(name) + "': give " + what);
    return attribute.value();
  }

  // The element children of `node`; text other than white space is an error.
  std::vector<pugi::xml_node> elements(const pugi::xml_node& node) const {
    std::vector<pugi::xml_node> out;
    for (const auto& child : node.children()) {
      if (child.type() == pugi::node_element) {
        out.push_back(child);
      } else if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
        const std::string text = child.value();
        if (text.find_first_not_of(" \t\r\n") != std::string::npos)
          fail(node, "unexpected text '" + text.substr(0, 40) + "': the format has no text content, only elements and attributes");
      }
    }
    return out;
  }

  void no_children(const pugi::xml_node& node) const {
    const auto children = elements(node);
    if (!children.empty())
      fail(children.front(), "unexpected element inside <" + std::string(node.name()) + ">, which takes no children: remove it");
  }

  Origin origin(const pugi::xml_node& node) const { return Origin{xml_.file(), xml_.line_of(node)}; }

  static void use(std::vector<Reference>& uses, Reference::Kind kind, const std::string& name) {
    if (std::none_of(uses.begin(), uses.end(), [&](const Reference& r) { return r.kind == kind && r.name == name; }))
      uses.push_back({kind, name});
  }

  // --- collecting -----------------------------------------------------------------------------

  void collect() {
    const auto top = elements(xml_.document());
    for (const auto& node : top) {
      const std::string_view element = node.name();
      if (element == "task-matrix") {
        if (top.size() > 1)
          fail(node, "a file with a <task-matrix> root has nothing else at the top level: put every section inside it");
        allow(node, {});
        for (const auto& section : elements(node)) collect_section(section);
      } else {
        collect_section(node);
      }
    }
    if (top.empty()) throw LoadError(xml_.file(), 1, "", "the file has no elements: write <conditions> and <tasks> sections, or a <task-matrix> holding them");
  }

  void collect_section(const pugi::xml_node& section) {
    const std::string_view element = section.name();
    const bool conditions = element == "conditions";
    if (!conditions && element != "tasks")
      fail(section, element == "task-matrix" ? "<task-matrix> must be the root element, once"
                                             : "unknown element (allowed here: conditions, tasks, or a task-matrix root holding them)");
    allow(section, {});
    for (const auto& node : elements(section)) {
      const std::string_view kind = node.name();
      if (conditions) {
        if (kind != "postural" && kind != "chains-free" && kind != "all" && kind != "any" && kind != "not")
          fail(node, "unknown condition element (allowed in <conditions>: postural, chains-free, all, any, not)");
        const std::string name = required(node, "name", "the condition a name");
        if (const auto it = condition_index_.find(name); it != condition_index_.end())
          fail(node, "condition '" + name + "' is defined twice (first at line " + std::to_string(xml_.line_of(conditions_[it->second].node)) +
                         "): give this one another name");
        if (const auto* existing = edit_.current().condition(name))
          fail(node, "condition '" + name + "' is already in the matrix (from " + existing->info.origin.describe() +
                         "): give this one another name, or remove the old one first");
        condition_index_.emplace(name, conditions_.size());
        conditions_.push_back({node, name, 0, std::nullopt, {}});
      } else {
        if (kind != "postural" && kind != "pcanned" && kind != "acanned" && kind != "procedural" && kind != "macro")
          fail(node, "unknown task element (allowed in <tasks>: postural, pcanned, acanned, procedural, macro)");
        const std::string name = required(node, "name", "the task a name");
        if (const auto it = task_index_.find(name); it != task_index_.end())
          fail(node, "task '" + name + "' is defined twice (first at line " + std::to_string(xml_.line_of(tasks_[it->second].node)) +
                         "): give this one another name");
        if (const auto* existing = edit_.current().task(name))
          fail(node, "task '" + name + "' is already in the matrix (from " + existing->info.origin.describe() +
                         "): give this one another name, or remove the old one first");
        task_index_.emplace(name, tasks_.size());
        tasks_.push_back({node, name, 0, nullptr, {}, {}});
      }
    }
  }

  // --- postures and motions -------------------------------------------------------------------

  std::shared_ptr<const Posture<R>> posture(const pugi::xml_node& node, const std::string& file, std::vector<Reference>& uses) {
    use(uses, Reference::Kind::posture, file);
    if (const auto it = postures_.find(file); it != postures_.end()) return it->second.first;
    if (const auto* existing = edit_.current().posture(file)) return existing->posture;
    const std::string path = join_path(context_.posture_directory, file);
    try {
      auto loaded = std::make_shared<const Posture<R>>(read_posture(model_, path));
      postures_.emplace(file, std::make_pair(loaded, path));
      return loaded;
    } catch (const LoadError& error) {
      fail(node, "posture '" + file + "' cannot be read (" + error.what() + "): correct the name, or add the file to " +
                     context_.posture_directory);
    }
  }

  std::shared_ptr<const TrajectorySet<R>> motion(const pugi::xml_node& node, const std::string& file, std::vector<Reference>& uses) {
    use(uses, Reference::Kind::motion, file);
    if (const auto it = motions_.find(file); it != motions_.end()) return it->second.first;
    if (const auto* existing = edit_.current().motion(file)) return existing->motion;
    const std::string path = join_path(context_.motion_directory, file);
    try {
      auto loaded = std::make_shared<const TrajectorySet<R>>(read_trajectory_set(model_, path));
      motions_.emplace(file, std::make_pair(loaded, path));
      return loaded;
    } catch (const LoadError& error) {
      fail(node, "trajectory set '" + file + "' cannot be read (" + error.what() + "): correct the name, or add the file to " +
                     context_.motion_directory);
    }
  }

  // The posture named by `posture`, restricted to `posture-chains` when given.
  Posture<R> target_posture(const pugi::xml_node& node, std::vector<Reference>& uses) {
    const std::string file = required(node, "posture", "the posture file (posture=\"wave-posture.xml\")");
    Posture<R> whole = *posture(node, file, uses);
    const auto part = optional(node, "posture-chains");
    if (!part) return whole;
    ChainSet chains;
    try {
      chains = model_.chains.set_of(*part);
    } catch (const ModelError& error) {
      fail(node, std::string("posture-chains: ") + error.what());
    }
    if (chains.size() == 0 || !whole.chains.contains(chains)) {
      std::string covered;
      whole.chains.for_each([&](ChainId id) { covered += (covered.empty() ? "" : " ") + model_.chains[id].name; });
      fail(node, "posture-chains '" + *part + "' are not all chains of posture '" + file + "' (it covers " + covered +
                     "): name chains the posture sets");
    }
    Posture<R> restricted = whole;
    restricted.chains = chains;
    restricted.joints.clear();
    chains.for_each([&](ChainId id) {
      for (int joint : model_.chains[id].joints) restricted.joints.push_back(joint);
    });
    restricted.name = whole.name + "-" + join_words(words_of(*part), "-");
    return restricted;
  }

  PostureTolerance tolerance(const pugi::xml_node& node) const {
    PostureTolerance t;
    auto read = [&](const char* name, double& value) {
      value = xml_.number(node, name, value);
      if (!(value > 0)) fail(node, "attribute '" + std::string(name) + "' must be a positive number");
    };
    read("position-tolerance", t.position);
    read("velocity-tolerance", t.velocity);
    read("acceleration-tolerance", t.acceleration);
    return t;
  }

  // --- conditions -----------------------------------------------------------------------------

  // The condition `name`, defined in this load (resolved now if need be) or in the matrix.
  Condition<R> resolve_condition(const std::string& name, const pugi::xml_node& from) {
    const auto it = condition_index_.find(name);
    if (it == condition_index_.end()) {
      if (const auto* existing = edit_.current().condition(name)) return existing->condition;
      fail(from, "there is no condition '" + name + "' in this file or in the matrix: define it in <conditions>, or correct the name");
    }
    ConditionItem& item = conditions_[it->second];
    if (item.mark == 2) return *item.condition;
    if (item.mark == 1) {
      std::string loop;
      for (auto p = std::find(condition_path_.begin(), condition_path_.end(), name); p != condition_path_.end(); ++p) loop += *p + " -> ";
      fail(from, "conditions refer to themselves: " + loop + name + ": break the cycle");
    }
    item.mark = 1;
    condition_path_.push_back(name);
    try {
      item.condition = build_condition(item);
    } catch (const ModelError& error) {
      fail(item.node, error.what());
    }
    condition_path_.pop_back();
    item.mark = 2;
    item.info.origin = origin(item.node);
    item.info.definition = std::make_shared<const Definition>(make_definition(item.node));
    return *item.condition;
  }

  Condition<R> build_condition(ConditionItem& item) {
    const pugi::xml_node& node = item.node;
    const std::string_view element = node.name();
    no_children(node);
    auto& uses = item.info.uses;
    if (element == "postural") {
      allow(node, {{"name", "posture", "posture-chains", "position-tolerance", "velocity-tolerance", "acceleration-tolerance"}});
      const PostureTolerance t = tolerance(node);
      return postural_condition<R>(item.name, target_posture(node, uses), t);
    }
    if (element == "chains-free") {
      allow(node, {{"name", "chains"}});
      const std::string chains = required(node, "chains", "the chains that must be free (chains=\"singlearm base\")");
      try {
        return Condition<R>(std::make_shared<const taskmatrix::detail::ChainsFreeCondition<R>>(item.name, model_.chains.parse(chains)));
      } catch (const ModelError& error) {
        fail(node, std::string("chains: ") + error.what() + ": use chains this robot has");
      }
    }
    allow(node, {{"name", "of"}});
    const auto names = words_of(required(node, "of", "the conditions it combines (of=\"a b\")"));
    if (element == "not" && names.size() != 1) fail(node, "<not> negates one condition: give of=\"name\" with one name");
    std::vector<Condition<R>> parts;
    for (const auto& part : names) {
      parts.push_back(resolve_condition(part, node));
      use(uses, Reference::Kind::condition, part);
    }
    if (element == "all") return Condition<R>(std::make_shared<const taskmatrix::detail::AllOf<R>>(item.name, std::move(parts)));
    if (element == "any") return Condition<R>(std::make_shared<const taskmatrix::detail::AnyOf<R>>(item.name, std::move(parts)));
    return Condition<R>(std::make_shared<const taskmatrix::detail::Not<R>>(item.name, parts.front()));
  }

  // --- tasks ----------------------------------------------------------------------------------

  // The task `name`, defined in this load (built now if need be) or in the matrix.
  std::shared_ptr<const Task<R>> resolve_task(const std::string& name, const pugi::xml_node& from) {
    const auto it = task_index_.find(name);
    if (it == task_index_.end()) {
      if (const auto* existing = edit_.current().task(name)) return existing->task;
      fail(from, "there is no task '" + name + "' in this file or in the matrix: define it in <tasks>, or correct the name");
    }
    TaskItem& item = tasks_[it->second];
    if (item.mark == 2) return item.task;
    if (item.mark == 1) {
      std::string loop;
      for (auto p = std::find(task_path_.begin(), task_path_.end(), name); p != task_path_.end(); ++p) loop += *p + " -> ";
      fail(from, "macro tasks contain themselves: " + loop + name + ": a macro task cannot be a state of itself, directly or through others");
    }
    item.mark = 1;
    task_path_.push_back(name);
    try {
      item.task = build_task(item);
    } catch (const ModelError& error) {
      fail(item.node, error.what());
    }
    task_path_.pop_back();
    item.mark = 2;
    item.info.origin = origin(item.node);
    item.info.definition = std::make_shared<const Definition>(make_definition(item.node));
    return item.task;
  }

  // The conditions named by `attribute` (preconditions, inconditions), recorded as used.
  std::vector<Condition<R>> conditions_of(const pugi::xml_node& node, const char* attribute, std::vector<Reference>& uses) {
    std::vector<Condition<R>> out;
    if (const auto text = optional(node, attribute))
      for (const auto& name : words_of(*text)) {
        out.push_back(resolve_condition(name, node));
        use(uses, Reference::Kind::condition, name);
      }
    return out;
  }

  // Declared `parameters` must agree with the implementation's schema.
  void check_declared(const pugi::xml_node& node, const Task<R>& task) const {
    const auto text = optional(node, "parameters");
    if (!text) return;
    ParameterSchema declared;
    try {
      declared = ParameterSchema::parse(*text);
    } catch (const ModelError& error) {
      fail(node, std::string("parameters: ") + error.what());
    }
    std::string takes;
    for (const auto& spec : task.schema().specs()) takes += (takes.empty() ? "" : " ") + spec.name + "=" + type_name(spec.type);
    if (takes.empty()) takes = "none";
    for (const auto& spec : declared.specs()) {
      const ParameterSpec* real = task.schema().find(spec.name);
      if (!real)
        fail(node, "parameters: the task has no parameter '" + spec.name + "' (it takes " + takes + "): remove it or correct its name");
      if (real->type != spec.type)
        fail(node, "parameters: '" + spec.name + "' is declared " + type_name(spec.type) + " but the task takes it as " +
                       type_name(real->type) + ": write " + spec.name + "=" + type_name(real->type));
    }
  }

  // The task's chains must exist on this robot.
  void check_chains(const pugi::xml_node& node, const Task<R>& task) const {
    try {
      task.chain_request(model_);
    } catch (const ModelError& error) {
      fail(node, std::string("kinematic-chain: ") + error.what() + ": use chains this robot has (specific or abstract)");
    }
  }

  std::shared_ptr<const Task<R>> build_task(TaskItem& item) {
    const pugi::xml_node& node = item.node;
    const std::string_view element = node.name();
    auto& uses = item.info.uses;
    const std::initializer_list<const char*> common = {"name", "kind", "tags", "preconditions", "inconditions"};
    if (element == "macro") allow(node, {common, {"kinematic-chain", "parameters"}});
    else if (element == "postural")
      allow(node, {common, {"kinematic-chain", "posture", "posture-chains", "position-tolerance", "velocity-tolerance",
                            "acceleration-tolerance", "parameters"}});
    else if (element == "procedural") allow(node, {common, {"library", "kinematic-chain", "parameters", "procedural-parameters", "task"}});
    else allow(node, {common, {"kinematic-chain", "trajectory-set", "parameters"}});
    item.kind = optional(node, "kind").value_or(item.name);
    if (item.kind.empty()) fail(node, "kind is empty: leave it out (the kind is then the name) or name the kind");
    const auto pre = conditions_of(node, "preconditions", uses);
    const auto in = conditions_of(node, "inconditions", uses);
    const auto tags = words_of(optional(node, "tags").value_or(""));
    if (element == "macro") return build_macro(item, pre, in, tags);
    no_children(node);
    std::shared_ptr<Task<R>> task;
    if (element == "postural") {
      const std::string chains = required(node, "kinematic-chain", "the chains it moves (kinematic-chain=\"singlearm\")");
      const PostureTolerance t = tolerance(node);
      Posture<R> target = target_posture(node, uses);
      if (!context_.planner)
        fail(node, "postural task '" + item.name + "' needs a motion-planning skill: set MatrixContext::planner before loading");
      task = std::make_shared<PosturalTask<R>>(item.name, chains, std::move(target), context_.planner, t);
    } else if (element == "pcanned" || element == "acanned") {
      const std::string file = required(node, "trajectory-set", "the motion it plays (trajectory-set=\"wave.xml\")");
      const auto played = motion(node, file, uses);
      task = std::make_shared<CannedTask<R>>(item.name, played, element == "pcanned", optional(node, "kinematic-chain").value_or(""),
                                             context_.inverse_dynamics);
    } else {
      task = build_procedural(item);
      if (const auto chains = optional(node, "kinematic-chain"); chains && words_of(*chains) != words_of(task->chains()))
        fail(node, "kinematic-chain: library '" + required(node, "library", "") + "' makes a task on '" + task->chains() + "', not '" +
                       *chains + "': write kinematic-chain=\"" + task->chains() + "\" or leave it out");
    }
    check_declared(node, *task);
    check_chains(node, *task);
    for (const auto& c : pre) task->require(c);
    for (const auto& c : in) task->maintain(c);
    for (const auto& t : tags) task->tag(t);
    return task;
  }

  std::shared_ptr<Task<R>> build_procedural(TaskItem& item) {
    const pugi::xml_node& node = item.node;
    ProceduralSpec<R> spec;
    spec.name = item.name;
    spec.library = required(node, "library", "the library that implements it (library=\"grasp.so\")");
    spec.chains = optional(node, "kinematic-chain").value_or("");
    try {
      if (const auto text = optional(node, "parameters")) spec.parameters = ParameterSchema::parse(*text);
    } catch (const ModelError& error) {
      fail(node, std::string("parameters: ") + error.what());
    }
    if (const auto text = optional(node, "procedural-parameters"))
      for (const auto& word : words_of(*text)) {
        const auto equals = word.find('=');
        if (equals == std::string::npos || equals == 0)
          fail(node, "procedural-parameters: '" + word + "' must be written key=value (posture=grasp-posture.xml)");
        const std::string key = word.substr(0, equals);
        if (spec.procedural(key)) fail(node, "procedural-parameters: '" + key + "' is given twice");
        spec.procedural_parameters.emplace_back(key, word.substr(equals + 1));
      }
    spec.context = &context_;
    spec.origin = origin(node);
    auto& uses = item.info.uses;
    spec.posture = [this, node, &uses](const std::string& file) { return posture(node, file, uses); };
    spec.motion = [this, node, &uses](const std::string& file) { return motion(node, file, uses); };
    const auto task_attribute = optional(node, "task");
    if (const auto it = context_.procedures.find(spec.library); it != context_.procedures.end()) {
      if (task_attribute) fail(node, "attribute 'task' names a task of a plugin file; '" + spec.library + "' is built in: remove it");
      std::shared_ptr<Task<R>> task;
      try {
        task = it->second(spec);
      } catch (const LoadError& error) {
        if (error.file() == xml_.file()) throw;
        fail(node, error.what());
      }
      if (!task) fail(node, "library '" + spec.library + "' made no task");
      if (task->name() != item.name)
        fail(node, "library '" + spec.library + "' made a task called '" + task->name() + "', not '" + item.name + "'");
      return task;
    }
    // A plugin file, relative to the matrix file.
    if (!spec.procedural_parameters.empty())
      fail(node, "procedural-parameters are for built-in libraries; a plugin makes its tasks by name only: remove them");
    const std::string path = join_path(directory_of(xml_.file()), spec.library);
    std::shared_ptr<const PluginLibrary> library;
    if (const auto it = plugins_.find(path); it != plugins_.end()) {
      library = it->second;
    } else {
      try {
        library = PluginLibrary::open(path);
      } catch (const LoadError& error) {
        std::string known;
        for (const auto& [name, factory] : context_.procedures) {
          (void)factory;
          known += (known.empty() ? "" : ", ") + name;
        }
        fail(node, "library '" + spec.library + "' is not built in (" + (known.empty() ? std::string("none are registered") : "built in: " + known) +
                       ") and cannot be loaded as a plugin: " + error.message() + " (" + path + ")");
      }
      plugins_.emplace(path, library);
    }
    const std::string inner = task_attribute.value_or(item.name);
    std::shared_ptr<Task<R>> task;
    try {
      task = std::make_shared<PluginTask<R>>(library, inner, model_);
    } catch (const ModelError& error) {
      fail(node, std::string(error.what()) + " (it has " + join_words(library->task_names(), ", ") + "): name one with task=\"...\"");
    }
    if (task->name() != item.name) task = std::make_shared<RenamedTask<R>>(item.name, std::move(task));
    return task;
  }

  // --- macro tasks ----------------------------------------------------------------------------

  std::shared_ptr<const Task<R>> build_macro(TaskItem& item, const std::vector<Condition<R>>& pre, const std::vector<Condition<R>>& in,
                                             const std::vector<std::string>& tags) {
    const pugi::xml_node& node = item.node;
    MacroBuilder<R> builder(item.name);
    if (const auto chains = optional(node, "kinematic-chain")) builder.chains(*chains);
    ParameterSchema schema;
    try {
      if (const auto text = optional(node, "parameters")) schema = ParameterSchema::parse(*text);
    } catch (const ModelError& error) {
      fail(node, std::string("parameters: ") + error.what());
    }
    const auto children = elements(node);
    for (const auto& child : children) {
      if (std::string_view(child.name()) != "parameter") continue;
      allow(child, {{"name", "type", "default"}});
      no_children(child);
      ParameterSpec spec;
      spec.name = required(child, "name", "the parameter a name");
      try {
        spec.type = ParameterSchema::parse_type(required(child, "type", "its type (float, int, bool, string, vector, pose, object, person)"));
        if (const auto fallback = optional(child, "default")) spec.fallback = parse_value(spec.type, *fallback);
        schema.add(std::move(spec));
      } catch (const ModelError& error) {
        fail(child, error.what());
      }
    }
    for (const auto& spec : schema.specs()) builder.parameter(spec.name, spec.type, spec.fallback);
    // States.
    std::vector<std::string> states;
    for (const auto& child : children) {
      const std::string_view element = child.name();
      if (element == "parameter" || element == "transition") continue;
      if (element != "state") fail(child, "unknown element in <macro> (allowed: parameter, state, transition)");
      allow(child, {{"name", "task", "final", "wait"}});
      const std::string name = required(child, "name", "the state a name");
      if (name == macro_start_state) fail(child, "'start' names the machine's start: call the state otherwise");
      if (std::find(states.begin(), states.end(), name) != states.end()) fail(child, "state '" + name + "' is declared twice: rename one");
      states.push_back(name);
    }
    for (const auto& child : children) {
      if (std::string_view(child.name()) != "state") continue;
      const std::string name = required(child, "name", "the state a name");
      const std::string task_name = required(child, "task", "the task it runs (task=\"reach\")");
      const auto task = resolve_task(task_name, child);
      use(item.info.uses, Reference::Kind::task, task_name);
      builder.state(name, task);
      for (const auto& wire : elements(child)) {
        const std::string_view element = wire.name();
        if (element != "set" && element != "wire") fail(wire, "unknown element in <state> (allowed: set, wire)");
        no_children(wire);
        const std::string target = required(wire, "parameter", "the state task's parameter it feeds");
        const ParameterSpec* spec = task->schema().find(target);
        if (!spec) {
          std::string takes;
          for (const auto& s : task->schema().specs()) takes += (takes.empty() ? "" : " ") + s.name + "=" + type_name(s.type);
          fail(wire, "task '" + task_name + "' has no parameter '" + target + "' (it takes " + (takes.empty() ? "none" : takes) +
                         "): correct the name");
        }
        if (element == "set") {
          allow(wire, {{"parameter", "value"}});
          const auto value = optional(wire, "value");
          if (!value) fail(wire, "missing attribute 'value': give the value to set");
          try {
            builder.set(target, parse_value(spec->type, *value));
          } catch (const ModelError& error) {
            fail(wire, "parameter '" + target + "': " + error.what());
          }
          continue;
        }
        allow(wire, {{"parameter", "from-parameter", "from-output"}});
        const auto parameter = optional(wire, "from-parameter");
        const auto output = optional(wire, "from-output");
        if (parameter.has_value() == output.has_value())
          fail(wire, "give exactly one of from-parameter=\"machine-parameter\" and from-output=\"state.output\"");
        if (parameter) {
          if (!schema.find(*parameter))
            fail(wire, "'" + *parameter + "' is not a parameter of macro task '" + item.name + "': declare it with <parameter> or parameters=\"...\"");
          builder.wire(target, from_parameter(*parameter));
        } else {
          const auto dot = output->rfind('.');
          if (dot == std::string::npos || dot == 0 || dot + 1 == output->size())
            fail(wire, "from-output must be written state.output (from-output=\"grasp.object\"), not '" + *output + "'");
          const std::string state = output->substr(0, dot);
          if (std::find(states.begin(), states.end(), state) == states.end())
            fail(wire, "from-output names state '" + state + "', which is not a state of this machine");
          builder.wire(target, from_output(state, output->substr(dot + 1)));
        }
      }
      if (const auto is_final = optional(child, "final")) {
        if (*is_final == "true") builder.final();
        else if (*is_final != "false") fail(child, "final must be true or false, not '" + *is_final + "'");
      }
      if (child.attribute("wait")) {
        const double wait = xml_.number(child, "wait", 1.0);
        if (wait < 0) fail(child, "wait must be 0 s or more");
        builder.wait(wait);
      }
    }
    // Transitions.
    for (const auto& child : children) {
      if (std::string_view(child.name()) != "transition") continue;
      allow(child, {{"from", "on", "execute", "terminate", "when"}});
      no_children(child);
      const std::string from = required(child, "from", "the state whose message it listens for, or start");
      if (from != macro_start_state && std::find(states.begin(), states.end(), from) == states.end())
        fail(child, "from: there is no state '" + from + "' (states: " + join_words(states, ", ") + "; or start)");
      const auto on = optional(child, "on");
      if (from != macro_start_state && (!on || on->empty()))
        fail(child, "missing attribute 'on': give the message it listens for (task-complete, task-failed, goal-achieved, planning-started, force-quit or a user message)");
      const auto execute = optional(child, "execute");
      const auto terminate = optional(child, "terminate");
      if (execute.has_value() == terminate.has_value()) fail(child, "give exactly one of execute=\"state\" and terminate=\"state\"");
      const std::string& target = execute ? *execute : *terminate;
      if (std::find(states.begin(), states.end(), target) == states.end())
        fail(child, std::string(execute ? "execute" : "terminate") + ": there is no state '" + target + "' (states: " + join_words(states, ", ") + ")");
      try {
        builder.on(from, on.value_or("task-complete"));
      } catch (const ModelError& error) {
        fail(child, error.what());
      }
      if (execute) builder.execute(*execute);
      else builder.terminate(*terminate);
      if (const auto when = optional(child, "when")) builder.when(*when);
    }
    for (const auto& c : pre) builder.require(c);
    for (const auto& c : in) builder.maintain(c);
    std::shared_ptr<const MacroTask<R>> macro;
    try {
      macro = builder.build();
    } catch (const ModelError& error) {
      fail(locate(node, children, error.what()), error.what());
    }
    // The machine was made by build() just now, not as a const object: tagging it is sound.
    for (const auto& tag : tags) const_cast<MacroTask<R>&>(*macro).tag(tag);
    check_chains(node, *macro);
    return macro;
  }

  // The child of a macro element an error from MacroBuilder::build() is about: the transition
  // whose guard it quotes, the state it names, else the macro element itself.
  pugi::xml_node locate(const pugi::xml_node& macro, const std::vector<pugi::xml_node>& children, const std::string& message) const {
    for (const auto& child : children)
      if (std::string_view(child.name()) == "transition" && child.attribute("when") &&
          message.find("guard '" + std::string(child.attribute("when").value()) + "'") != std::string::npos)
        return child;
    for (const auto& child : children)
      if (std::string_view(child.name()) == "state" && message.find("state '" + std::string(child.attribute("name").value()) + "'") != std::string::npos)
        return child;
    return macro;
  }

  // --- committing -----------------------------------------------------------------------------

  void commit() {
    for (const auto& [file, loaded] : postures_) edit_.put_posture(file, loaded.first, EntryInfo{Origin{loaded.second, 0}, {}, nullptr});
    for (const auto& [file, loaded] : motions_) edit_.put_motion(file, loaded.first, EntryInfo{Origin{loaded.second, 0}, {}, nullptr});
    for (auto& item : conditions_) {
      try {
        edit_.add_condition(*item.condition, item.info);
      } catch (const ModelError& error) {
        fail(item.node, error.what());
      }
    }
    for (auto& item : tasks_) {
      try {
        edit_.add_task(item.task, item.kind, item.info);
      } catch (const ModelError& error) {
        fail(item.node, error.what());
      }
    }
  }

  const XmlDocument& xml_;
  const MatrixContext<R>& context_;
  const RobotModel<R>& model_;
  MatrixEdit<R>& edit_;
  std::vector<ConditionItem> conditions_;
  std::map<std::string, std::size_t> condition_index_;
  std::vector<TaskItem> tasks_;
  std::map<std::string, std::size_t> task_index_;
  std::vector<std::string> condition_path_, task_path_;
  std::map<std::string, std::pair<std::shared_ptr<const Posture<R>>, std::string>> postures_;        // new ones: entry, path
  std::map<std::string, std::pair<std::shared_ptr<const TrajectorySet<R>>, std::string>> motions_;  // new ones: entry, path
  std::map<std::string, std::shared_ptr<const PluginLibrary>> plugins_;
};

template <class R>
void load_matrix_document(TaskMatrix<R>& matrix, const XmlDocument& xml, const MatrixContext<R>& context) {
  if (!context.model || &matrix.snapshot()->model() != context.model)
    throw LoadError(xml.file(), 0, "", "the context is for another robot model than the matrix's: make the MatrixContext with the matrix's model");
  try {
    matrix.edit([&](MatrixEdit<R>& edit) { MatrixLoader<R>(xml, context, edit).load(); });
  } catch (const LoadError&) {
    throw;
  } catch (const ModelError& error) {
    throw LoadError(xml.file(), 0, "", error.what());
  }
}

}  // namespace detail

/// Loads the matrix file `path` into `matrix` in one edit: every condition and task it defines is
/// added, with the postures and trajectory sets they name, or, when anything is wrong, nothing is
/// and a LoadError says file, line, element and what to do. Names must be new to the matrix;
/// references may name entries already in it.
template <class R>
void load_matrix(TaskMatrix<R>& matrix, const std::string& path, const MatrixContext<R>& context) {
  const detail::XmlDocument xml(path);
  detail::load_matrix_document(matrix, xml, context);
}

/// Loads matrix text `text` (a fragment added online) as if it were the file `name`; plugin
/// libraries are found relative to `name`'s folder. All or nothing, like load_matrix().
template <class R>
void load_matrix_string(TaskMatrix<R>& matrix, const std::string& name, const std::string& text, const MatrixContext<R>& context) {
  const detail::XmlDocument xml(name, text);
  detail::load_matrix_document(matrix, xml, context);
}

/// Writes `snapshot` as a matrix file: a `<task-matrix>` root with `<conditions>` (by name) and
/// `<tasks>` (in the order added), each entry as its Definition. Entries made in C++ (no
/// Definition) are not written; a comment at the top lists them. Postures and trajectory sets
/// are not written: the entries name their files.
template <class R>
void save_matrix(const MatrixSnapshot<R>& snapshot, std::ostream& out) {
  pugi::xml_document document;
  pugi::xml_node root = document.append_child("task-matrix");
  pugi::xml_node conditions = root.append_child("conditions");
  pugi::xml_node tasks = root.append_child("tasks");
  std::vector<std::string> skipped;
  for (const auto& [name, entry] : snapshot.conditions()) {
    if (entry.info.definition) detail::write_definition(conditions, *entry.info.definition);
    else skipped.push_back("condition '" + name + "'");
  }
  for (const auto& entry : snapshot.tasks()) {
    if (entry.info.definition) detail::write_definition(tasks, *entry.info.definition);
    else skipped.push_back("task '" + entry.task->name() + "'");
  }
  if (!skipped.empty()) {
    std::string text = " Not written (made in C++, without a definition): " + detail::join_words(skipped, ", ") + " ";
    for (std::size_t at = text.find("--"); at != std::string::npos; at = text.find("--", at)) text.replace(at, 2, "- -");
    document.insert_child_before(pugi::node_comment, root).set_value(text.c_str());
  }
  document.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
}

/// save_matrix() to the file `path`; throws LoadError when it cannot be written.
template <class R>
void save_matrix_file(const MatrixSnapshot<R>& snapshot, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw LoadError(path, 0, "", "cannot open the file for writing: check the folder exists and is writable");
  save_matrix(snapshot, out);
  out.flush();
  if (!out) throw LoadError(path, 0, "", "writing the file failed (disk full?)");
}

}  // namespace taskmatrix::io
