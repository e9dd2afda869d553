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
///
/// One matrix, several robots (paper VI-D): with `context.missing_parts = io::MissingParts::keep`,
/// a task that needs a standard part the robot lacks (a hand) is kept, not applicable on this
/// robot, with the reason, instead of failing the load; with `planner_unavailable` (or
/// `grasping_unavailable`) set and no planner, so are the tasks that need one. The rule, and
/// which missing files it excuses, is in docs/matrix-format.md, "One matrix, several robots".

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
#include <limits>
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

/// What a task needing a standard part this robot lacks (`singlehand` on a robot without hands,
/// `head` on one without a neck) does to the load.
enum class MissingParts {
  refuse, ///< the load fails, naming the chain (the default, as before)
  keep,   ///< the task is kept, not applicable on this robot, with the reason (one matrix, several robots)
};

namespace detail {
// Stand-ins for a skill this robot cannot have, given to the tasks that are kept not applicable
// (so that their names, chains and parameters are known); they are never run, and say why if asked.
template <class R>
class UnavailablePlanner final : public MotionPlanningSkill<R> {
public:
  explicit UnavailablePlanner(std::string reason) : reason_(std::move(reason)) {}
  PlannedPath<R> plan(ChainSet, const JointVector<R>&, const JointVector<R>&, const BasePose&, const WorldState&) override {
    PlannedPath<R> path;
    path.reason = reason_;
    return path;
  }
  bool valid(const JointVector<R>&, const BasePose&, const WorldState&, std::string* why) override {
    if (why) *why = reason_;
    return false;
  }

private:
  std::string reason_;
};

template <class R>
class UnavailableGrasping final : public GraspingSkill<R> {
public:
  explicit UnavailableGrasping(std::string reason) : reason_(std::move(reason)) {}
  GraspPlan configure(ChainId, const WorldObject&, const Eigen::Isometry3d&) override {
    GraspPlan plan;
    plan.reason = reason_;
    return plan;
  }
  double clearance(ChainId, const JointVector<R>&, const BasePose&, const WorldObject&) override {
    return std::numeric_limits<double>::infinity();
  }

private:
  std::string reason_;
};
}  // namespace detail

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
  /// With MissingParts::keep, a file the robot does not supply gives a stand-in with no chains
  /// (`chains.empty()`): make the task anyway; the load then fails on the file unless the task
  /// turns out not applicable on this robot for a part it lacks.
  std::function<std::shared_ptr<const Posture<R>>(const std::string&)> posture;
  /// Reads a trajectory-set file of the robot by file name, like `posture` (a stand-in is empty).
  std::function<std::shared_ptr<const TrajectorySet<R>>(const std::string&)> motion;
  /// Marks the task not applicable on this robot for `reason` (a skill the robot cannot have):
  /// make it anyway, with a stand-in, and the loader keeps it in the matrix refusing to run it.
  std::function<void(const std::string&)> not_applicable;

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
    for (const auto& parameter : procedural_parameters) {
      const std::string& k = parameter.first;  // not a structured binding: C++17 lambdas cannot capture one (clang)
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
  std::shared_ptr<MotionPlanningSkill<R>> planner;   ///< for postural tasks and reach.so; null: see planner_unavailable
  std::shared_ptr<GraspingSkill<R>> grasping;        ///< for grasp.so (and reach.so's `object`); null: see grasping_unavailable
  InverseDynamicsFunction<R> inverse_dynamics;       ///< optional: effort limits in canned tasks' retiming
  std::map<std::string, ProceduralFactory<R>> procedures; ///< by library name; any other library is a plugin file
  /// Tasks needing a standard part this robot lacks: a load error (refuse), or kept not applicable (keep).
  MissingParts missing_parts = MissingParts::refuse;
  /// Why this robot can have no planner (its collision geometry is meshes, say). With `planner`
  /// null: set, the tasks that need one are kept, not applicable, with this reason; empty, they
  /// are refused at load (a planner left unset is a mistake). try_planner() sets both.
  std::string planner_unavailable;
  /// Why this robot can have no grasping skill; as planner_unavailable, for `grasping`.
  std::string grasping_unavailable;

  /// Sets `planner` to `make()`; when that throws ModelError (a collision model the planner cannot
  /// use), leaves it null and keeps the message in planner_unavailable.
  template <class Make>
  void try_planner(Make&& make) {
    try {
      planner = make();
      planner_unavailable.clear();
    } catch (const ModelError& error) {
      planner = nullptr;
      planner_unavailable = error.what();
    }
  }
  /// Sets `grasping` to `make()`, or leaves it null and keeps why in grasping_unavailable.
  template <class Make>
  void try_grasping(Make&& make) {
    try {
      grasping = make();
      grasping_unavailable.clear();
    } catch (const ModelError& error) {
      grasping = nullptr;
      grasping_unavailable = error.what();
    }
  }
};

/// Registers the built-in procedural libraries in `context`: `reach.so` (ReachTask: planner and
/// grasping), `grasp.so` (GraspTask: grasping; procedural parameter `posture`, the closed hand),
/// `release.so` (ReleaseTask; procedural parameter `posture`, default `ungrasp-posture.xml`) and
/// `facing.so` (FacingTask).
template <class R>
void add_builtin_procedures(MatrixContext<R>& context) {
  context.procedures["reach.so"] = [](const ProceduralSpec<R>& spec) -> std::shared_ptr<Task<R>> {
    spec.allow_procedural({});
    std::shared_ptr<MotionPlanningSkill<R>> planner = spec.context->planner;
    if (!planner) {
      if (spec.context->planner_unavailable.empty())
        throw ModelError("library 'reach.so' needs a motion-planning skill: set MatrixContext::planner before loading");
      const std::string why = "needs a motion-planning skill, and " + spec.model().name + " can have none: " + spec.context->planner_unavailable;
      spec.not_applicable(why);
      planner = std::make_shared<detail::UnavailablePlanner<R>>(why);
    }
    return std::make_shared<ReachTask<R>>(planner, spec.name, spec.context->grasping);
  };
  context.procedures["grasp.so"] = [](const ProceduralSpec<R>& spec) -> std::shared_ptr<Task<R>> {
    spec.allow_procedural({"posture"});
    std::shared_ptr<GraspingSkill<R>> grasping = spec.context->grasping;
    if (!grasping) {
      if (spec.context->grasping_unavailable.empty())
        throw ModelError("library 'grasp.so' needs a grasping skill: set MatrixContext::grasping before loading");
      const std::string why = "needs a grasping skill, and " + spec.model().name + " can have none: " + spec.context->grasping_unavailable;
      spec.not_applicable(why);
      grasping = std::make_shared<detail::UnavailableGrasping<R>>(why);
    }
    std::optional<Posture<R>> closed;
    if (const std::string* file = spec.procedural("posture"); file && !spec.posture(*file)->chains.empty()) {  // empty: not supplied here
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
    return std::make_shared<GraspTask<R>>(grasping, spec.name, std::move(closed));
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

// Whether `word` is a standard chain name (paper III-A) or a standard abstract one.
inline bool is_standard_chain(std::string_view word) {
  return std::find(standard_chain_names.begin(), standard_chain_names.end(), word) != standard_chain_names.end() ||
         std::find(standard_abstract_chain_names.begin(), standard_abstract_chain_names.end(), word) != standard_abstract_chain_names.end();
}

// The part a standard chain is, in words: `singlehand` is "hand", `lefthand` "left hand".
inline std::string part_name(std::string_view word) {
  if (word == "base") return "mobile base";
  if (word == "head" || word == "torso") return std::string(word);
  for (const char* side : {"left", "right", "single"}) {
    const std::string_view prefix(side);
    if (word.substr(0, prefix.size()) == prefix)
      return (prefix == "single" ? std::string() : std::string(side) + " ") + std::string(word.substr(prefix.size()));
  }
  return std::string(word);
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
}  // namespace detail

/// `text` as a value of parameter type `type`, as matrix files and the `taskmatrix` program spell
/// it: float (a number), int, bool (`true`/`false`), string, object and person (the text), vector
/// (`x y z`), pose (`x y z` or `x y z roll pitch yaw`, rad, about the fixed x, y and z axes).
/// Throws ModelError saying what was expected.
inline ParameterValue parse_parameter_value(ParameterType type, const std::string& text) { return detail::parse_value(type, text); }

namespace detail {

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
      : xml_(xml), context_(context), model_(*context.model), edit_(edit), keep_(context.missing_parts == MissingParts::keep) {}

  void load() {
    collect();
    for (auto& item : conditions_) resolve_condition(item.name, item.node);
    for (auto& item : tasks_) resolve_task(item.name, item.node);
    settle_unused_conditions();
    commit();
  }

private:
  // A file named by an entry that the robot's folder does not have. It fails the load, unless the
  // entry turns out not applicable on this robot for a part it lacks.
  struct Unsupplied {
    pugi::xml_node node;  // where the file is named
    std::string message;  // the load error, when it is not excused
    std::string reason;   // the reason the entry does not apply, when it is
  };
  // A condition an entry uses that is not applicable on this robot.
  struct ConditionNeed {
    std::string reason;
    bool tentative = false;           // only because a file is not supplied: refused when a task that applies uses it
    std::vector<std::size_t> roots;   // the conditions of this load whose files are not supplied, that it comes from
  };
  // Why an entry cannot apply on this robot, gathered while it is built (all empty: it applies).
  struct Needs {
    std::vector<std::string> parts;         // standard parts the robot lacks (and files for them)
    std::vector<std::string> skills;        // skills the robot can have none of
    std::vector<std::string> states;        // a macro task's states that are not applicable
    std::vector<ConditionNeed> conditions;  // conditions it uses that are not applicable
    std::vector<Unsupplied> unsupplied;     // files the robot does not supply
    // Not applicable for what it is itself (not only for the conditions it uses).
    bool own() const noexcept { return !parts.empty() || !skills.empty() || !states.empty(); }
  };
  struct ConditionItem {
    pugi::xml_node node;
    std::string name;
    int mark = 0;  // 1: being resolved, 2: done
    std::optional<Condition<R>> condition;
    EntryInfo info;
    Needs needs;
    std::vector<std::size_t> roots;  // see ConditionNeed::roots (itself, when its own file is not supplied)
    bool used = false;               // a task of this load uses it
  };
  struct TaskItem {
    pugi::xml_node node;
    std::string name;
    int mark = 0;
    std::shared_ptr<const Task<R>> task;
    std::string kind;
    EntryInfo info;
    Needs needs;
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

  // The element children of `node`; text is an error (detail::XmlDocument::elements).
  std::vector<pugi::xml_node> elements(const pugi::xml_node& node) const { return xml_.elements(node); }

  void no_children(const pugi::xml_node& node) const { xml_.no_children(node); }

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
        conditions_.push_back({node, name, 0, std::nullopt, {}, {}, {}, false});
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
        tasks_.push_back({node, name, 0, nullptr, {}, {}, {}});
      }
    }
  }

  // --- postures and motions -------------------------------------------------------------------

  // A posture or trajectory set the robot's folder has (read once per load), or, with
  // MissingParts::keep, a stand-in for one it does not supply (noted in `needs`, decided when the
  // entry is built) or that is for chains it lacks (a part it lacks, noted in `needs`).
  std::shared_ptr<const Posture<R>> posture(const pugi::xml_node& node, const std::string& file, std::vector<Reference>& uses, Needs& needs) {
    if (const auto it = postures_.find(file); it != postures_.end()) {
      use(uses, Reference::Kind::posture, file);
      return it->second.first;
    }
    if (const auto* existing = edit_.current().posture(file)) {
      use(uses, Reference::Kind::posture, file);
      return existing->posture;
    }
    const std::string path = join_path(context_.posture_directory, file);
    try {
      auto loaded = std::make_shared<const Posture<R>>(read_posture(model_, path));
      postures_.emplace(file, std::make_pair(loaded, path));
      use(uses, Reference::Kind::posture, file);
      return loaded;
    } catch (const LoadError& error) {
      const std::string message = "posture '" + file + "' cannot be read (" + error.what() + "): correct the name, or add the file to " +
                                  context_.posture_directory;
      if (!excusable(node, path, "posture", file, "postures in " + context_.posture_directory, message, needs)) fail(node, message);
      return stand_in_posture(file);
    }
  }

  std::shared_ptr<const TrajectorySet<R>> motion(const pugi::xml_node& node, const std::string& file, std::vector<Reference>& uses, Needs& needs) {
    if (const auto it = motions_.find(file); it != motions_.end()) {
      use(uses, Reference::Kind::motion, file);
      return it->second.first;
    }
    if (const auto* existing = edit_.current().motion(file)) {
      use(uses, Reference::Kind::motion, file);
      return existing->motion;
    }
    const std::string path = join_path(context_.motion_directory, file);
    try {
      auto loaded = std::make_shared<const TrajectorySet<R>>(read_trajectory_set(model_, path));
      motions_.emplace(file, std::make_pair(loaded, path));
      use(uses, Reference::Kind::motion, file);
      return loaded;
    } catch (const LoadError& error) {
      const std::string message = "trajectory set '" + file + "' cannot be read (" + error.what() + "): correct the name, or add the file to " +
                                  context_.motion_directory;
      if (!excusable(node, path, "trajectory set", file, "motions in " + context_.motion_directory, message, needs)) fail(node, message);
      return std::make_shared<const TrajectorySet<R>>();
    }
  }

  std::shared_ptr<const Posture<R>> stand_in_posture(const std::string& file) const {
    return std::make_shared<const Posture<R>>(Posture<R>{file + " (not supplied)", ChainSet{}, {}, model_.constant(0)});
  }

  // Whether a file that cannot be read may wait for the entry's applicability (MissingParts::keep
  // only): a file that is not there is noted as not supplied; one that is for standard chains the
  // robot lacks (its `chains` say so) is a part it lacks. Anything else wrong with a file fails.
  bool excusable(const pugi::xml_node& node, const std::string& path, const char* what, const std::string& file, const std::string& where,
                 const std::string& message, Needs& needs) const {
    if (!keep_) return false;
    if (!std::ifstream(path)) {
      needs.unsupplied.push_back({node, message, std::string("needs ") + what + " '" + file + "', which " + model_.name + " does not supply (" + where + ")"});
      return true;
    }
    pugi::xml_document document;
    if (!document.load_file(path.c_str())) return false;
    std::vector<std::string> lacking;
    std::function<void(const pugi::xml_node&)> visit = [&](const pugi::xml_node& element) {
      for (const char* attribute : {"chains", "chain"})
        for (const auto& word : words_of(element.attribute(attribute).value()))
          if (lacks(word) && std::find(lacking.begin(), lacking.end(), word) == lacking.end()) lacking.push_back(word);
      for (const auto& child : element.children())
        if (child.type() == pugi::node_element) visit(child);
    };
    visit(document.document_element());
    if (lacking.empty()) return false;
    std::string parts;
    for (const auto& word : lacking) parts += std::string(parts.empty() ? "no " : " and no ") + part_name(word);
    note(needs.parts, std::string("needs ") + what + " '" + file + "', which is for " + join_words(lacking, " and ") + ", and " + model_.name +
                          " has " + parts);
    return true;
  }

  // --- applicability --------------------------------------------------------------------------

  // True for a standard chain (or abstract chain) this robot does not have, or has no candidate of.
  bool lacks(std::string_view word) const {
    if (!is_standard_chain(word) || model_.chains.find(word)) return false;
    const auto abstract = model_.chains.find_abstract(word);
    return !abstract || model_.chains.abstract_chains()[*abstract].candidates.empty();
  }
  // True when a word of `chains` is no chain of this robot and no standard one either (a typo).
  bool names_unknown(const std::string& chains) const {
    for (const auto& word : words_of(chains))
      if (!model_.chains.find(word) && !model_.chains.find_abstract(word) && !is_standard_chain(word)) return true;
    return false;
  }
  // With MissingParts::keep, notes each standard part `chains` names that the robot lacks; true when any.
  bool note_lacking(const std::string& chains, Needs& needs) const {
    if (!keep_ || names_unknown(chains)) return false;
    bool any = false;
    for (const auto& word : words_of(chains))
      if (lacks(word)) {
        note(needs.parts, "needs '" + word + "', and " + model_.name + " has no " + part_name(word));
        any = true;
      }
    return any;
  }
  static void note(std::vector<std::string>& reasons, const std::string& reason) {
    if (std::find(reasons.begin(), reasons.end(), reason) == reasons.end()) reasons.push_back(reason);
  }
  // Every reason, in order: parts, skills, states, conditions, then the files not supplied.
  static std::string why_not(const Needs& needs) {
    std::vector<std::string> all = needs.parts;
    all.insert(all.end(), needs.skills.begin(), needs.skills.end());
    all.insert(all.end(), needs.states.begin(), needs.states.end());
    for (const auto& c : needs.conditions) note(all, c.reason);
    for (const auto& u : needs.unsupplied) note(all, u.reason);
    return join_words(all, "; ");
  }

  // A condition this entry uses, noted in `needs` when it is not applicable (`role`:
  // "precondition", "incondition", "condition").
  void note_condition(const std::string& role, const std::string& name, const Condition<R>& condition, Needs& needs) const {
    const auto* body = taskmatrix::detail::not_applicable_body(condition);
    if (!body) return;
    ConditionNeed need{role + " '" + name + "' is not applicable: " + body->reason, body->tentative, {}};
    if (const auto it = condition_index_.find(name); it != condition_index_.end()) need.roots = conditions_[it->second].roots;
    needs.conditions.push_back(std::move(need));
  }

  // A condition of this load whose posture the robot does not supply is kept not applicable,
  // tentatively: it may be about a part the robot lacks. A task that applies here and uses it
  // fails the load (settle()); one nothing here uses is kept, saying so.
  void settle_unused_conditions() {
    for (auto& item : conditions_) {
      if (item.needs.unsupplied.empty() || !item.needs.parts.empty() || item.used) continue;
      item.condition = Condition<R>(std::make_shared<const taskmatrix::detail::NotApplicableCondition<R>>(
          item.name, why_not(item.needs) + " (no task that applies on " + model_.name + " uses it; one that does will be refused)", true));
    }
  }

  // The task as built, kept as it is when it applies on this robot, else as a NotApplicableTask
  // saying why. Files the robot does not supply are excused only for a task that needs a part it
  // lacks; a condition whose file is not supplied fails the load when a task that applies uses it.
  std::shared_ptr<const Task<R>> settle(TaskItem& item, std::shared_ptr<const Task<R>> task) {
    Needs& needs = item.needs;
    for (const auto& c : needs.conditions)
      for (std::size_t root : c.roots) conditions_[root].used = true;
    if (!needs.own())
      for (const auto& c : needs.conditions) {
        if (!c.tentative) continue;
        if (!c.roots.empty()) {
          const Unsupplied& missing = conditions_[c.roots.front()].needs.unsupplied.front();
          fail(missing.node, missing.message + " (task '" + item.name + "', which applies on " + model_.name + ", uses condition '" +
                                 conditions_[c.roots.front()].name + "')");
        }
        fail(item.node, c.reason + "; task '" + item.name + "' applies on " + model_.name +
                            " and needs it: supply the file, or remove the condition from the task");
      }
    if (!needs.unsupplied.empty() && needs.parts.empty()) fail(needs.unsupplied.front().node, needs.unsupplied.front().message);
    if (!needs.own() && needs.conditions.empty()) return task;
    const std::string reason = why_not(needs);
    if (const auto* placeholder = dynamic_cast<const NotApplicableTask<R>*>(task.get()); placeholder && !placeholder->inner()) {
      auto out = std::make_shared<NotApplicableTask<R>>(task->name(), task->task_class(), task->chains(), task->schema(), reason);
      for (const auto& tag : task->tags()) out->tag(tag);
      for (const auto& c : task->preconditions()) out->require(c);
      for (const auto& c : task->inconditions()) out->maintain(c);
      return out;
    }
    return std::make_shared<NotApplicableTask<R>>(std::move(task), reason);
  }

  // A task that could not be made on this robot, known by what its element says (settle() gives
  // it its reason).
  static std::shared_ptr<Task<R>> placeholder(const std::string& name, TaskClass task_class, std::string chains, ParameterSchema schema) {
    return std::make_shared<NotApplicableTask<R>>(name, task_class, std::move(chains), std::move(schema), std::string());
  }

  // The posture named by `posture`, restricted to `posture-chains` when given.
  Posture<R> target_posture(const pugi::xml_node& node, std::vector<Reference>& uses, Needs& needs) {
    const std::string file = required(node, "posture", "the posture file (posture=\"wave-posture.xml\")");
    const auto part = optional(node, "posture-chains");
    if (part && note_lacking(*part, needs)) return *stand_in_posture(file);  // a part this robot lacks: not read
    const auto read = posture(node, file, uses, needs);
    if (read->chains.empty()) return *read;  // not supplied: decided when the entry is built
    Posture<R> whole = *read;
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
    // Not applicable here: for a part the robot lacks, a file it does not supply (tentatively), or
    // a condition it combines that is not applicable.
    Needs& needs = item.needs;
    if (!needs.unsupplied.empty() && needs.parts.empty()) item.roots.push_back(it->second);
    for (const auto& c : needs.conditions)
      for (std::size_t root : c.roots)
        if (std::find(item.roots.begin(), item.roots.end(), root) == item.roots.end()) item.roots.push_back(root);
    if (!needs.parts.empty() || !needs.unsupplied.empty() || !needs.conditions.empty()) {
      const bool tentative = needs.parts.empty() && std::all_of(needs.conditions.begin(), needs.conditions.end(), [](const ConditionNeed& c) { return c.tentative; });
      item.condition = Condition<R>(std::make_shared<const taskmatrix::detail::NotApplicableCondition<R>>(name, why_not(needs), tentative));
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
      return postural_condition<R>(item.name, target_posture(node, uses, item.needs), t);
    }
    if (element == "chains-free") {
      allow(node, {{"name", "chains"}});
      const std::string chains = required(node, "chains", "the chains that must be free (chains=\"singlearm base\")");
      try {
        return Condition<R>(std::make_shared<const taskmatrix::detail::ChainsFreeCondition<R>>(item.name, model_.chains.parse(chains)));
      } catch (const ModelError& error) {
        if (note_lacking(chains, item.needs)) return not_applicable_condition<R>(item.name, "");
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
      note_condition("condition", part, parts.back(), item.needs);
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
      item.task = settle(item, build_task(item));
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
  std::vector<Condition<R>> conditions_of(const pugi::xml_node& node, const char* attribute, std::vector<Reference>& uses, Needs& needs) {
    std::vector<Condition<R>> out;
    const std::string role = std::string_view(attribute) == "preconditions" ? "precondition" : "incondition";
    if (const auto text = optional(node, attribute))
      for (const auto& name : words_of(*text)) {
        out.push_back(resolve_condition(name, node));
        use(uses, Reference::Kind::condition, name);
        note_condition(role, name, out.back(), needs);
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

  // The task's chains must exist on this robot; with MissingParts::keep, standard ones it lacks
  // (or whose abstract chain has no candidate here) are noted as parts it lacks instead.
  void check_chains(const pugi::xml_node& node, const Task<R>& task, Needs& needs) const {
    ChainRequest request;
    try {
      request = dynamic_cast<const NotApplicableTask<R>*>(&task) ? model_.chains.parse(task.chains()) : task.chain_request(model_);
    } catch (const ModelError& error) {
      if (note_lacking(task.chains(), needs) || (keep_ && !needs.parts.empty() && !names_unknown(task.chains()))) return;
      if (task.chains().empty() && !needs.unsupplied.empty()) fail(needs.unsupplied.front().node, needs.unsupplied.front().message);
      fail(node, std::string("kinematic-chain: ") + error.what() + ": use chains this robot has (specific or abstract)");
    }
    if (!keep_) return;
    for (int t = 0; t < request.size; ++t) {
      const auto& term = request.terms[static_cast<std::size_t>(t)];
      if (term.abstract && model_.chains.abstract_chains()[term.index].candidates.empty())
        note_lacking(model_.chains.abstract_chains()[term.index].name, needs);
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
    auto& needs = item.needs;
    const auto pre = conditions_of(node, "preconditions", uses, needs);
    const auto in = conditions_of(node, "inconditions", uses, needs);
    const auto tags = words_of(optional(node, "tags").value_or(""));
    if (const auto chains = optional(node, "kinematic-chain")) note_lacking(*chains, needs);
    if (element == "macro") return build_macro(item, pre, in, tags);
    no_children(node);
    std::shared_ptr<Task<R>> task;
    if (element == "postural") {
      const std::string chains = required(node, "kinematic-chain", "the chains it moves (kinematic-chain=\"singlearm\")");
      const PostureTolerance t = tolerance(node);
      Posture<R> target = target_posture(node, uses, needs);
      std::shared_ptr<MotionPlanningSkill<R>> planner = context_.planner;
      if (!planner) {
        if (context_.planner_unavailable.empty())
          fail(node, "postural task '" + item.name + "' needs a motion-planning skill: set MatrixContext::planner before loading");
        const std::string why = "needs a motion-planning skill, and " + model_.name + " can have none: " + context_.planner_unavailable;
        note(needs.skills, why);
        planner = std::make_shared<UnavailablePlanner<R>>(why);
      }
      task = std::make_shared<PosturalTask<R>>(item.name, chains, std::move(target), planner, t);
    } else if (element == "pcanned" || element == "acanned") {
      const std::string file = required(node, "trajectory-set", "the motion it plays (trajectory-set=\"wave.xml\")");
      const auto played = motion(node, file, uses, needs);
      task = std::make_shared<CannedTask<R>>(item.name, played, element == "pcanned", optional(node, "kinematic-chain").value_or(""),
                                             context_.inverse_dynamics);
    } else {
      task = build_procedural(item);
      if (const auto chains = optional(node, "kinematic-chain");
          chains && !dynamic_cast<const NotApplicableTask<R>*>(task.get()) && words_of(*chains) != words_of(task->chains()))
        fail(node, "kinematic-chain: library '" + required(node, "library", "") + "' makes a task on '" + task->chains() + "', not '" +
                       *chains + "': write kinematic-chain=\"" + task->chains() + "\" or leave it out");
    }
    check_declared(node, *task);
    check_chains(node, *task, needs);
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
    auto& needs = item.needs;
    spec.posture = [this, node, &uses, &needs](const std::string& file) { return posture(node, file, uses, needs); };
    spec.motion = [this, node, &uses, &needs](const std::string& file) { return motion(node, file, uses, needs); };
    spec.not_applicable = [&needs](const std::string& reason) { note(needs.skills, reason); };
    const auto task_attribute = optional(node, "task");
    if (const auto it = context_.procedures.find(spec.library); it != context_.procedures.end()) {
      if (task_attribute) fail(node, "attribute 'task' names a task of a plugin file; '" + spec.library + "' is built in: remove it");
      std::shared_ptr<Task<R>> task;
      try {
        task = it->second(spec);
      } catch (const LoadError& error) {
        if (error.file() == xml_.file()) throw;
        fail(node, error.what());
      } catch (const ModelError&) {
        // A factory may refuse the stand-ins of what this robot lacks: a task already known not to
        // apply (for a part the robot lacks) is then kept by what its element says.
        if (!needs.parts.empty()) return placeholder(item.name, TaskClass::procedural, spec.chains, spec.parameters);
        if (!needs.unsupplied.empty()) fail(needs.unsupplied.front().node, needs.unsupplied.front().message);
        throw;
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
    std::vector<std::pair<std::string, std::vector<std::string>>> inapplicable_states;  // task, its states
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
      const auto* not_applicable = dynamic_cast<const NotApplicableTask<R>*>(task.get());
      if (not_applicable) {
        auto group = std::find_if(inapplicable_states.begin(), inapplicable_states.end(), [&](const auto& g) { return g.first == task_name; });
        if (group == inapplicable_states.end()) group = inapplicable_states.insert(inapplicable_states.end(), {task_name, {}});
        group->second.push_back(name);
      }
      for (const auto& wire : elements(child)) {
        const std::string_view element = wire.name();
        if (element != "set" && element != "wire") fail(wire, "unknown element in <state> (allowed: set, wire)");
        no_children(wire);
        const std::string target = required(wire, "parameter", "the state task's parameter it feeds");
        const ParameterSpec* spec = task->schema().find(target);
        if (!spec && not_applicable && !not_applicable->inner()) continue;  // a task not made here: its parameters are not all known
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
    for (const auto& [task_name, names] : inapplicable_states)
      note(item.needs.states, std::string(names.size() == 1 ? "state " : "states ") + join_words(names, ", ") + (names.size() == 1 ? " runs '" : " run '") +
                                  task_name + "', which is not applicable on " + model_.name);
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
      if (keep_ && item.needs.own()) {  // states not made here: kept by what the element says
        std::vector<std::string> chains = words_of(optional(node, "kinematic-chain").value_or(""));
        if (chains.empty())
          for (const auto& child : children)
            if (std::string_view(child.name()) == "state")
              for (const auto& word : words_of(resolve_task(child.attribute("task").value(), child)->chains()))
                if (std::find(chains.begin(), chains.end(), word) == chains.end()) chains.push_back(word);
        auto task = placeholder(item.name, TaskClass::macro, join_words(chains), schema);
        for (const auto& c : pre) task->require(c);
        for (const auto& c : in) task->maintain(c);
        for (const auto& tag : tags) task->tag(tag);
        check_chains(node, *task, item.needs);
        return task;
      }
      fail(locate(node, children, error.what()), error.what());
    }
    // The machine was made by build() just now, not as a const object: tagging it is sound.
    for (const auto& tag : tags) const_cast<MacroTask<R>&>(*macro).tag(tag);
    check_chains(node, *macro, item.needs);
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
  const bool keep_;  // MissingParts::keep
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
