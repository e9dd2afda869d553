#pragma once
/// \file task_matrix.hpp
/// TaskMatrix<R> (paper I-A, III): the store of conditions, postures, motions, task programs and
/// macro tasks, by name, with the references between them checked, queried through indexes, and
/// extended while the robot runs.
///
/// - **Snapshots.** The matrix is a sequence of immutable MatrixSnapshot<R>s. Readers take the
///   current one (`snapshot()`) and keep it as long as they like; an edit copies the current one,
///   applies every change, checks the result and publishes it in one step, or throws and publishes
///   nothing. A running task holds its Task object, so it keeps the version it started with; new
///   requests see the new version. The execution manager's tick never reads the matrix at all.
/// - **References.** Every entry lists what it uses (conditions, postures, motions, tasks). An edit
///   that leaves a reference dangling, or makes macro tasks contain themselves, is refused naming
///   both ends. Replacing a task rebinds the macro tasks that use it, so they run the new one.
/// - **Variants.** Several task programs may share a *kind* (`grasp`); `choose(kind, ...)` picks the
///   first whose preconditions hold and whose chains are free now (paper VI-C).
/// - **Queries.** By kind, tag, class, parameter name, parameter type and chain, answered by
///   intersecting sorted posting lists, not by scanning; then, optionally, what can start now.
/// - **Applicability** (paper VI-D, one matrix for several robots). An entry may be kept although
///   it cannot run on this robot (a grasp on a robot without hands): its task is a
///   NotApplicableTask, its condition a not_applicable_condition(), and its entry says why
///   (`applicable`, `why_not`). Queries leave such tasks out unless asked; `at()`, `choose()` and
///   `can_start()` refuse them with the reason. See docs/matrix-format.md, "One matrix, several
///   robots".

#include <taskmatrix/condition/condition.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/posture.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/motion/trajectory_set.hpp>
#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace taskmatrix {

/// Where an entry came from, for messages: a file and line, or code.
struct Origin {
  std::string file;  ///< the matrix file, or empty for C++
  int line = 0;      ///< 1-based line, 0 when unknown
  /// `file:line`, or "C++".
  std::string describe() const { return file.empty() ? std::string("C++") : file + (line > 0 ? ":" + std::to_string(line) : ""); }
};

/// The declarative form of an entry, as it was written (an XML element, its attributes and
/// children, in order), kept so the matrix can be written back. Empty for entries made in C++.
struct Definition {
  std::string element;                                       ///< `postural`, `pcanned`, `macro`, ...
  std::vector<std::pair<std::string, std::string>> attributes; ///< in order
  std::vector<Definition> children;                          ///< in order
  /// The value of `name`, or nullptr.
  const std::string* attribute(std::string_view name) const noexcept {
    for (const auto& [key, value] : attributes)
      if (key == name) return &value;
    return nullptr;
  }
  /// Equality, for round-trip tests.
  friend bool operator==(const Definition& a, const Definition& b) {
    return a.element == b.element && a.attributes == b.attributes && a.children == b.children;
  }
};

/// What an entry refers to by name.
struct Reference {
  /// The kinds of entry.
  enum class Kind { condition, posture, motion, task };
  Kind kind = Kind::task; ///< what it names
  std::string name;       ///< its name
};

/// The word for a reference kind in messages.
inline const char* reference_name(Reference::Kind kind) noexcept {
  switch (kind) {
    case Reference::Kind::condition: return "condition";
    case Reference::Kind::posture: return "posture";
    case Reference::Kind::motion: return "trajectory set";
    case Reference::Kind::task: return "task";
  }
  return "?";
}

/// Bookkeeping shared by every entry.
struct EntryInfo {
  Origin origin;                                 ///< where it was defined
  std::vector<Reference> uses;                   ///< what it refers to
  std::shared_ptr<const Definition> definition;  ///< how it was written (null: made in C++)
};

/// A condition entry.
template <class R>
struct ConditionEntry {
  Condition<R> condition; ///< the condition (its name is the entry's name)
  EntryInfo info;         ///< origin, references, definition
  bool applicable = true; ///< false: it is about something this robot lacks (set from the condition)
  std::string why_not;    ///< why it is not applicable; empty when it is
};

/// A posture entry (named by its file, `wave-posture.xml`, as tasks refer to it).
template <class R>
struct PostureEntry {
  std::shared_ptr<const Posture<R>> posture; ///< the posture
  EntryInfo info;                            ///< origin, references, definition
};

/// A motion (trajectory set) entry, named by its file (`wave.xml`).
template <class R>
struct MotionEntry {
  std::shared_ptr<const TrajectorySet<R>> motion; ///< the trajectory set
  EntryInfo info;                                 ///< origin, references, definition
};

/// A task entry: a task program or a macro task.
template <class R>
struct TaskEntry {
  std::shared_ptr<const Task<R>> task; ///< the task (its name is the entry's name)
  std::string kind;                    ///< what it does; variants share it (default: the name)
  EntryInfo info;                      ///< origin, references, definition
  bool applicable = true;              ///< false: it cannot run on this robot (its task is a NotApplicableTask)
  std::string why_not;                 ///< why it is not applicable; empty when it is
};

/// A task kept in the matrix although it cannot run on this robot: the robot lacks a part it
/// needs (a hand), a file it names, or a skill. It shows the task's name, class, chains,
/// parameters, tags and conditions, so that queries see it as they would the task on another
/// robot; chain_request() and instantiate() refuse with the reason, so it is never admitted.
/// MatrixEdit marks its entry not applicable.
template <class R>
class NotApplicableTask final : public Task<R> {
public:
  /// `inner` as it would be, kept for what it shows (made with stand-ins for what the robot
  /// lacks: never run it), not applicable for `reason`.
  NotApplicableTask(std::shared_ptr<const Task<R>> inner, std::string reason)
      : Task<R>(inner->name(), inner->task_class(), inner->chains(), inner->schema()), reason_(std::move(reason)), inner_(std::move(inner)) {
    for (const auto& tag : inner_->tags()) this->tag(tag);
    for (const auto& c : inner_->preconditions()) this->require(c);
    for (const auto& c : inner_->inconditions()) this->maintain(c);
  }
  /// A task that could not even be made here, known by its name, class, chains and (declared)
  /// parameters only.
  NotApplicableTask(std::string name, TaskClass task_class, std::string chains, ParameterSchema schema, std::string reason)
      : Task<R>(std::move(name), task_class, std::move(chains), std::move(schema)), reason_(std::move(reason)) {}

  /// Why it cannot run on this robot.
  const std::string& reason() const noexcept { return reason_; }
  /// The task as made with stand-ins (to show its states, say), or nullptr. Never run it.
  const Task<R>* inner() const noexcept { return inner_.get(); }

  /// Refuses: the task is not applicable on this robot.
  ChainRequest chain_request(const RobotModel<R>& model) const override { throw ModelError(refusal(model)); }
  /// Refuses: the task is not applicable on this robot.
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters&) const override { throw ModelError(refusal(model)); }

private:
  std::string refusal(const RobotModel<R>& model) const {
    return "task '" + this->name() + "' is not applicable on robot '" + model.name + "': " + reason_;
  }
  std::string reason_;
  std::shared_ptr<const Task<R>> inner_;
};

namespace detail {
// The body of a condition about something the robot lacks: it never holds.
template <class R>
struct NotApplicableCondition final : ConditionBase<R> {
  NotApplicableCondition(std::string n, std::string r, bool t = false) : ConditionBase<R>(std::move(n)), reason(std::move(r)), tentative(t) {}
  bool evaluate(const ConditionContext<R>&, std::string* why) const override {
    if (why) *why = "'" + this->name + "' is not applicable on this robot: " + reason;
    return false;
  }
  std::string reason;
  bool tentative;  // only because a file is not supplied (it may be for a part the robot lacks): a task that applies may not use it
};

template <class R>
const NotApplicableCondition<R>* not_applicable_body(const Condition<R>& condition) {
  return dynamic_cast<const NotApplicableCondition<R>*>(condition.impl().get());
}
}  // namespace detail

/// A condition `name` kept although it is about something this robot lacks (a hand posture on a
/// robot without hands), not applicable for `reason`: it never holds, and its entry says why.
template <class R>
Condition<R> not_applicable_condition(std::string name, std::string reason) {
  return Condition<R>(std::make_shared<const detail::NotApplicableCondition<R>>(std::move(name), std::move(reason)));
}

/// What to select. Every field set narrows the answer; an empty query selects every task.
struct TaskQuery {
  std::optional<std::string> kind;          ///< tasks of this kind
  std::vector<std::string> tags;            ///< tasks carrying every one of these tags
  std::optional<TaskClass> task_class;      ///< tasks of this class
  std::vector<std::string> parameters;      ///< tasks taking every one of these parameters
  std::optional<ParameterType> takes;       ///< tasks taking a parameter of this type (an object reference)
  std::optional<std::string> runs_on;       ///< tasks that can run on this chain (specific or abstract)
  bool include_inapplicable = false;        ///< also tasks that are not applicable on this robot (left out by default)

  /// Tasks of kind `k`.
  TaskQuery& of_kind(std::string k) { kind = std::move(k); return *this; }
  /// Tasks tagged `t` (and any earlier tags).
  TaskQuery& tagged(std::string t) { tags.push_back(std::move(t)); return *this; }
  /// Tasks of class `c`.
  TaskQuery& of_class(TaskClass c) { task_class = c; return *this; }
  /// Tasks taking parameter `p` (and any earlier ones).
  TaskQuery& with_parameter(std::string p) { parameters.push_back(std::move(p)); return *this; }
  /// Tasks taking a parameter of type `t`.
  TaskQuery& taking(ParameterType t) { takes = t; return *this; }
  /// Tasks that can run on chain `c`.
  TaskQuery& on(std::string c) { runs_on = std::move(c); return *this; }
  /// Also the tasks that are not applicable on this robot (each entry says why).
  TaskQuery& including_inapplicable(bool yes = true) { include_inapplicable = yes; return *this; }
};

/// Whether a task can start now, and why not.
struct Startable {
  bool can_start = false;      ///< its parameters aside, it could be admitted now
  std::string reason;          ///< why not
};

/// One immutable version of the matrix.
template <class R>
class MatrixSnapshot {
public:
  /// An empty matrix for `model`.
  explicit MatrixSnapshot(const RobotModel<R>& model) : model_(&model) {}

  /// The robot.
  const RobotModel<R>& model() const noexcept { return *model_; }
  /// Its version: 0 for the empty matrix, one more for every published edit.
  std::uint64_t version() const noexcept { return version_; }

  /// The condition `name`, or nullptr.
  const ConditionEntry<R>* condition(std::string_view name) const { return find(conditions_, name); }
  /// The posture `name`, or nullptr.
  const PostureEntry<R>* posture(std::string_view name) const { return find(postures_, name); }
  /// The motion `name`, or nullptr.
  const MotionEntry<R>* motion(std::string_view name) const { return find(motions_, name); }
  /// The task `name`, or nullptr.
  const TaskEntry<R>* task(std::string_view name) const {
    const auto it = task_index_.find(std::string(name));
    return it == task_index_.end() ? nullptr : &tasks_[it->second];
  }
  /// The task `name`; throws ModelError saying which names exist when there is none, and saying
  /// why when it is not applicable on this robot (task() still gives its entry).
  const TaskEntry<R>& at(std::string_view name) const {
    if (const auto* entry = task(name)) {
      if (!entry->applicable)
        throw ModelError("task '" + std::string(name) + "' is not applicable on robot '" + model_->name + "': " + entry->why_not);
      return *entry;
    }
    std::string known;
    for (std::size_t i = 0; i < tasks_.size() && i < 20; ++i) known += (i ? ", " : "") + tasks_[i].task->name();
    throw ModelError("the task matrix has no task '" + std::string(name) + "'" +
                     (tasks_.empty() ? std::string(" (it is empty)") : " (it has " + known + (tasks_.size() > 20 ? ", ..." : "") + ")"));
  }
  /// Every task, in the order added.
  const std::vector<TaskEntry<R>>& tasks() const noexcept { return tasks_; }
  /// Every condition, by name.
  const std::map<std::string, ConditionEntry<R>>& conditions() const noexcept { return conditions_; }
  /// Every posture, by name.
  const std::map<std::string, PostureEntry<R>>& postures() const noexcept { return postures_; }
  /// Every motion, by name.
  const std::map<std::string, MotionEntry<R>>& motions() const noexcept { return motions_; }

  /// The tasks that are not applicable on this robot, in the order added (each says why).
  std::vector<const TaskEntry<R>*> inapplicable() const {
    std::vector<const TaskEntry<R>*> out;
    for (const auto& entry : tasks_)
      if (!entry.applicable) out.push_back(&entry);
    return out;
  }
  /// The conditions that are not applicable on this robot, by name (each says why).
  std::vector<const ConditionEntry<R>*> inapplicable_conditions() const {
    std::vector<const ConditionEntry<R>*> out;
    for (const auto& [name, entry] : conditions_)
      if (!entry.applicable) out.push_back(&entry);
    return out;
  }

  /// The tasks matching `query`, in the order added: posting lists intersected, smallest first.
  /// Tasks not applicable on this robot are left out unless `query.include_inapplicable`.
  std::vector<const TaskEntry<R>*> select(const TaskQuery& query) const {
    std::vector<const std::vector<std::uint32_t>*> lists;
    static const std::vector<std::uint32_t> none;
    auto add = [&](const auto& index, const auto& key) {
      const auto it = index.find(key);
      lists.push_back(it == index.end() ? &none : &it->second);
    };
    if (query.kind) add(by_kind_, *query.kind);
    for (const auto& tag : query.tags) add(by_tag_, tag);
    if (query.task_class) add(by_class_, static_cast<int>(*query.task_class));
    for (const auto& p : query.parameters) add(by_parameter_, p);
    if (query.takes) add(by_type_, static_cast<int>(*query.takes));
    if (query.runs_on) add(by_chain_, chain_key(*query.runs_on));
    std::vector<const TaskEntry<R>*> out;
    if (lists.empty()) {
      for (const auto& entry : tasks_)
        if (entry.applicable || query.include_inapplicable) out.push_back(&entry);
      return out;
    }
    std::sort(lists.begin(), lists.end(), [](const auto* a, const auto* b) { return a->size() < b->size(); });
    for (std::uint32_t id : *lists.front()) {
      if (!tasks_[id].applicable && !query.include_inapplicable) continue;
      bool everywhere = true;
      for (std::size_t l = 1; l < lists.size() && everywhere; ++l) everywhere = std::binary_search(lists[l]->begin(), lists[l]->end(), id);
      if (everywhere) out.push_back(&tasks_[id]);
    }
    return out;
  }

  /// The same answer by looking at every task (the benchmark's baseline; also a cross-check).
  std::vector<const TaskEntry<R>*> select_by_scan(const TaskQuery& query) const {
    std::vector<const TaskEntry<R>*> out;
    for (std::uint32_t id = 0; id < tasks_.size(); ++id)
      if (matches(id, query)) out.push_back(&tasks_[id]);
    return out;
  }

  /// Whether `entry`'s task could be admitted now (chains free given `in_use`, preconditions
  /// true), and why not.
  Startable can_start(const TaskEntry<R>& entry, const RobotState<R>& robot, const WorldState& world, ChainSet in_use = {}) const {
    Startable answer;
    if (!entry.applicable) {
      answer.reason = "it is not applicable on this robot: " + entry.why_not;
      return answer;
    }
    const Task<R>& task = *entry.task;
    ChainRequest request;
    try {
      request = task.chain_request(*model_);
    } catch (const ModelError& error) {
      answer.reason = error.what();
      return answer;
    }
    const ChainResolution resolution = model_->chains.resolve(request, in_use);
    if (!resolution) {
      answer.reason = "its chains are not free: " + model_->chains.describe(request, resolution);
      return answer;
    }
    const ConditionContext<R> context{*model_, robot, world, in_use};
    for (const auto& condition : task.preconditions()) {
      const auto report = condition.explain(context);
      if (!report.holds) {
        answer.reason = "precondition " + report.reason;
        return answer;
      }
    }
    answer.can_start = true;
    return answer;
  }

  /// The variant of `kind` to run now: the first (in the order added) that can start; throws
  /// ModelError listing every variant and why it cannot when none can (variants not applicable on
  /// this robot are never chosen, and are listed with why).
  const TaskEntry<R>& choose(std::string_view kind, const RobotState<R>& robot, const WorldState& world, ChainSet in_use = {}) const {
    TaskQuery query;
    query.kind = std::string(kind);
    query.include_inapplicable = true;
    const auto variants = select(query);
    if (variants.empty()) throw ModelError("the task matrix has no task of kind '" + std::string(kind) + "'");
    std::string why;
    for (const auto* entry : variants) {
      const Startable answer = can_start(*entry, robot, world, in_use);
      if (answer.can_start) return *entry;
      why += "; '" + entry->task->name() + "': " + answer.reason;
    }
    throw ModelError("no variant of '" + std::string(kind) + "' can start now" + why);
  }

private:
  template <class>
  friend class TaskMatrix;
  template <class>
  friend class MatrixEdit;

  template <class Map>
  static const typename Map::mapped_type* find(const Map& map, std::string_view name) {
    const auto it = map.find(std::string(name));
    return it == map.end() ? nullptr : &it->second;
  }

  // The index key of a chain word: the robot's own name for a specific chain (or role), the name
  // of an abstract chain; the word itself when the robot has no such chain.
  std::string chain_key(const std::string& word) const {
    if (const auto id = model_->chains.find(word)) return model_->chains[*id].name;
    return word;
  }

  bool matches(std::uint32_t id, const TaskQuery& query) const {
    const TaskEntry<R>& entry = tasks_[id];
    const Task<R>& task = *entry.task;
    if (!entry.applicable && !query.include_inapplicable) return false;
    if (query.kind && entry.kind != *query.kind) return false;
    for (const auto& tag : query.tags)
      if (std::find(task.tags().begin(), task.tags().end(), tag) == task.tags().end()) return false;
    if (query.task_class && task.task_class() != *query.task_class) return false;
    for (const auto& p : query.parameters)
      if (!task.schema().find(p)) return false;
    if (query.takes && std::none_of(task.schema().specs().begin(), task.schema().specs().end(),
                                    [&](const ParameterSpec& s) { return s.type == *query.takes; }))
      return false;
    if (query.runs_on) {
      const auto keys = chain_keys(task);
      if (std::find(keys.begin(), keys.end(), chain_key(*query.runs_on)) == keys.end()) return false;
    }
    return true;
  }

  // The chains a task can run on: each chain word it declares, the candidates of an abstract one,
  // and the abstract chains a specific one is a candidate of.
  std::vector<std::string> chain_keys(const Task<R>& task) const {
    std::vector<std::string> keys;
    auto add = [&](const std::string& key) {
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
    };
    ChainRequest request;
    try {
      request = task.chain_request(*model_);
    } catch (const ModelError&) {
      // Not applicable here, or it names a chain this robot lacks: index the words it declares,
      // each as it would be (a word the robot lacks as itself), so that queries still find it.
      ChainTable::for_each_word(task.chains(), [&](std::string_view word) {
        try {
          const ChainRequest one = model_->chains.parse(word);
          add_keys(one, add);
        } catch (const ModelError&) {
          add(std::string(word));
        }
      });
      return keys;
    }
    add_keys(request, add);
    return keys;
  }

  template <class Add>
  void add_keys(const ChainRequest& request, Add&& add) const {
    const auto& table = model_->chains;
    for (int t = 0; t < request.size; ++t) {
      const auto& term = request.terms[static_cast<std::size_t>(t)];
      if (term.abstract) {
        const auto& abstract = table.abstract_chains()[term.index];
        add(abstract.name);
        for (ChainId candidate : abstract.candidates) add(table[candidate].name);
      } else {
        add(table[term.index].name);
        for (const auto& abstract : table.abstract_chains())
          if (std::find(abstract.candidates.begin(), abstract.candidates.end(), term.index) != abstract.candidates.end()) add(abstract.name);
      }
    }
  }

  // Rebuilds every index and the name table from tasks_.
  void reindex() {
    task_index_.clear();
    by_kind_.clear();
    by_tag_.clear();
    by_class_.clear();
    by_parameter_.clear();
    by_type_.clear();
    by_chain_.clear();
    for (std::uint32_t id = 0; id < tasks_.size(); ++id) {
      const TaskEntry<R>& entry = tasks_[id];
      const Task<R>& task = *entry.task;
      task_index_.emplace(task.name(), id);
      by_kind_[entry.kind].push_back(id);
      for (const auto& tag : task.tags()) push_unique(by_tag_[tag], id);
      by_class_[static_cast<int>(task.task_class())].push_back(id);
      for (const auto& spec : task.schema().specs()) {
        by_parameter_[spec.name].push_back(id);
        push_unique(by_type_[static_cast<int>(spec.type)], id);
      }
      for (const auto& key : chain_keys(task)) by_chain_[key].push_back(id);
    }
  }
  static void push_unique(std::vector<std::uint32_t>& list, std::uint32_t id) {
    if (list.empty() || list.back() != id) list.push_back(id);
  }

  const RobotModel<R>* model_;
  std::uint64_t version_ = 0;
  std::map<std::string, ConditionEntry<R>> conditions_;
  std::map<std::string, PostureEntry<R>> postures_;
  std::map<std::string, MotionEntry<R>> motions_;
  std::vector<TaskEntry<R>> tasks_;
  std::unordered_map<std::string, std::uint32_t> task_index_;
  // Posting lists: task ids in increasing order.
  std::unordered_map<std::string, std::vector<std::uint32_t>> by_kind_, by_tag_, by_parameter_, by_chain_;
  std::unordered_map<int, std::vector<std::uint32_t>> by_class_, by_type_;
};

/// The changes of one edit, applied to a private copy of the current snapshot. Made by
/// TaskMatrix::edit(); nothing is visible to anyone until the edit returns.
template <class R>
class MatrixEdit {
public:
  /// The matrix as it is with the changes so far (loaders resolve names against it).
  const MatrixSnapshot<R>& current() const noexcept { return *next_; }

  /// Adds condition `condition` (named by its name); throws ModelError when the name is taken.
  void add_condition(Condition<R> condition, EntryInfo info = {}) {
    const std::string name = condition.name();
    if (next_->conditions_.count(name))
      throw ModelError("condition '" + name + "' is already in the matrix (from " + next_->conditions_.at(name).info.origin.describe() +
                       "): replace it, or give this one another name");
    next_->conditions_.emplace(name, condition_entry(std::move(condition), std::move(info)));
  }
  /// Adds or replaces condition `condition`. A not_applicable_condition() makes its entry not applicable.
  void put_condition(Condition<R> condition, EntryInfo info = {}) {
    const std::string name = condition.name();
    next_->conditions_.insert_or_assign(name, condition_entry(std::move(condition), std::move(info)));
  }
  /// Adds posture `name` (a file name, `wave-posture.xml`); an existing one is replaced.
  void put_posture(std::string name, std::shared_ptr<const Posture<R>> posture, EntryInfo info = {}) {
    if (!posture) throw ModelError("posture '" + name + "' is empty");
    next_->postures_.insert_or_assign(std::move(name), PostureEntry<R>{std::move(posture), std::move(info)});
  }
  /// Adds motion `name` (a file name, `wave.xml`); an existing one is replaced.
  void put_motion(std::string name, std::shared_ptr<const TrajectorySet<R>> motion, EntryInfo info = {}) {
    if (!motion) throw ModelError("motion '" + name + "' is empty");
    next_->motions_.insert_or_assign(std::move(name), MotionEntry<R>{std::move(motion), std::move(info)});
  }
  /// Adds task `task` of `kind` (empty: its name); throws ModelError when the name is taken. A
  /// macro task's states are recorded as references.
  void add_task(std::shared_ptr<const Task<R>> task, std::string kind = {}, EntryInfo info = {}) {
    if (!task) throw ModelError("add_task: no task");
    if (const auto* existing = next_->task(task->name()))
      throw ModelError("task '" + task->name() + "' is already in the matrix (from " + existing->info.origin.describe() +
                       "): replace it, or give this one another name");
    put_task(std::move(task), std::move(kind), std::move(info));
  }
  /// Adds or replaces task `task`. Macro tasks using the task it replaces are rebound to it. A
  /// NotApplicableTask makes its entry not applicable, with its reason.
  void put_task(std::shared_ptr<const Task<R>> task, std::string kind = {}, EntryInfo info = {}) {
    if (!task) throw ModelError("put_task: no task");
    const auto* not_applicable = dynamic_cast<const NotApplicableTask<R>*>(task.get());
    const Task<R>* shown = not_applicable && not_applicable->inner() ? not_applicable->inner() : task.get();
    if (const auto* macro = dynamic_cast<const MacroTask<R>*>(shown))
      for (const auto& state : macro->states())
        if (std::none_of(info.uses.begin(), info.uses.end(), [&](const Reference& r) { return r.kind == Reference::Kind::task && r.name == state.task->name(); }))
          info.uses.push_back({Reference::Kind::task, state.task->name()});
    TaskEntry<R> entry{task, kind.empty() ? task->name() : std::move(kind), std::move(info), !not_applicable,
                       not_applicable ? not_applicable->reason() : std::string()};
    if (const auto it = next_->task_index_.find(task->name()); it != next_->task_index_.end()) {
      next_->tasks_[it->second] = std::move(entry);
      replaced_.push_back(task->name());
    } else {
      next_->task_index_.emplace(task->name(), static_cast<std::uint32_t>(next_->tasks_.size()));
      next_->tasks_.push_back(std::move(entry));
    }
  }
  /// Removes the entry `name` of kind `kind`; throws ModelError when there is none. (Entries still
  /// referring to it make the edit fail when it is checked.)
  void remove(Reference::Kind kind, const std::string& name) {
    bool removed = false;
    switch (kind) {
      case Reference::Kind::condition: removed = next_->conditions_.erase(name) > 0; break;
      case Reference::Kind::posture: removed = next_->postures_.erase(name) > 0; break;
      case Reference::Kind::motion: removed = next_->motions_.erase(name) > 0; break;
      case Reference::Kind::task: {
        auto& tasks = next_->tasks_;
        const auto it = std::find_if(tasks.begin(), tasks.end(), [&](const TaskEntry<R>& e) { return e.task->name() == name; });
        removed = it != tasks.end();
        if (removed) {
          tasks.erase(it);
          next_->task_index_.clear();
          for (std::uint32_t id = 0; id < tasks.size(); ++id) next_->task_index_.emplace(tasks[id].task->name(), id);
        }
        break;
      }
    }
    if (!removed) throw ModelError(std::string("there is no ") + reference_name(kind) + " '" + name + "' to remove");
  }

private:
  template <class>
  friend class TaskMatrix;
  explicit MatrixEdit(std::shared_ptr<MatrixSnapshot<R>> next) : next_(std::move(next)) {}
  static ConditionEntry<R> condition_entry(Condition<R> condition, EntryInfo info) {
    const auto* body = detail::not_applicable_body(condition);
    std::string why_not = body ? body->reason : std::string();
    return ConditionEntry<R>{std::move(condition), std::move(info), body == nullptr, std::move(why_not)};
  }
  std::shared_ptr<MatrixSnapshot<R>> next_;
  std::vector<std::string> replaced_;
};

/// The task matrix of robot `R`: a published snapshot and the edits that replace it.
template <class R>
class TaskMatrix {
public:
  /// An empty matrix for `model` (which must outlive it).
  explicit TaskMatrix(const RobotModel<R>& model) : current_(std::make_shared<const MatrixSnapshot<R>>(model)) {}

  /// The current version. Lock-free for readers on the usual platforms (std::atomic_load of a
  /// shared_ptr); it never waits for an edit in progress.
  std::shared_ptr<const MatrixSnapshot<R>> snapshot() const { return std::atomic_load(&current_); }
  /// The current version number.
  std::uint64_t version() const { return snapshot()->version(); }

  /// Applies `change(MatrixEdit<R>&)` to a copy of the current matrix, checks it (every reference
  /// resolves, no macro task contains itself) and publishes it; returns the new version. When
  /// `change` or the check throws, nothing is published and the exception goes on to the caller.
  /// Edits are serialised among themselves; readers never wait for them.
  template <class F>
  std::uint64_t edit(F&& change) {
    std::lock_guard<std::mutex> lock(edit_mutex_);  // writers only: snapshot() never takes it
    auto next = std::make_shared<MatrixSnapshot<R>>(*snapshot());
    MatrixEdit<R> edit(next);
    change(edit);
    rebind(*next, edit.replaced_);
    check(*next);
    next->reindex();
    next->version_ += 1;
    std::atomic_store(&current_, std::shared_ptr<const MatrixSnapshot<R>>(std::move(next)));
    return version();
  }

private:
  // Macro tasks that use a replaced task are rebuilt to use the new one (and so, in turn, those
  // that use them).
  static void rebind(MatrixSnapshot<R>& next, std::vector<std::string> replaced) {
    for (std::size_t round = 0; !replaced.empty() && round <= next.tasks_.size(); ++round) {
      std::vector<std::string> again;
      for (auto& entry : next.tasks_) {
        const auto* macro = dynamic_cast<const MacroTask<R>*>(entry.task.get());
        if (!macro) continue;
        const bool affected = std::any_of(macro->states().begin(), macro->states().end(), [&](const MacroState<R>& s) {
          return std::find(replaced.begin(), replaced.end(), s.task->name()) != replaced.end();
        });
        if (!affected) continue;
        entry.task = macro->rebound([&](const std::string& name) -> std::shared_ptr<const Task<R>> {
          const auto* current = next.task(name);
          return current ? current->task : nullptr;
        });
        again.push_back(entry.task->name());
      }
      replaced = std::move(again);
    }
  }

  // Every reference resolves; macro tasks do not contain themselves.
  static void check(const MatrixSnapshot<R>& next) {
    auto has = [&](const Reference& r) {
      switch (r.kind) {
        case Reference::Kind::condition: return next.conditions_.count(r.name) > 0;
        case Reference::Kind::posture: return next.postures_.count(r.name) > 0;
        case Reference::Kind::motion: return next.motions_.count(r.name) > 0;
        case Reference::Kind::task: return next.task(r.name) != nullptr;
      }
      return false;
    };
    auto verify = [&](const char* what, const std::string& name, const EntryInfo& info) {
      for (const auto& r : info.uses)
        if (!has(r))
          throw ModelError(std::string(what) + " '" + name + "' (" + info.origin.describe() + ") uses " + reference_name(r.kind) + " '" +
                           r.name + "', which is not in the matrix: add it, or change the reference");
    };
    for (const auto& [name, entry] : next.conditions_) verify("condition", name, entry.info);
    for (const auto& [name, entry] : next.postures_) verify("posture", name, entry.info);
    for (const auto& [name, entry] : next.motions_) verify("trajectory set", name, entry.info);
    for (const auto& entry : next.tasks_) verify("task", entry.task->name(), entry.info);
    // Cycles among tasks: depth-first, naming the loop.
    std::unordered_map<std::string, int> mark;  // 1: on the path, 2: done
    std::vector<std::string> path;
    std::function<void(const TaskEntry<R>&)> visit = [&](const TaskEntry<R>& entry) {
      const std::string& name = entry.task->name();
      mark[name] = 1;
      path.push_back(name);
      for (const auto& r : entry.info.uses) {
        if (r.kind != Reference::Kind::task) continue;
        const int m = mark[r.name];
        if (m == 1) {
          std::string loop;
          for (auto it = std::find(path.begin(), path.end(), r.name); it != path.end(); ++it) loop += *it + " -> ";
          throw ModelError("macro tasks contain themselves: " + loop + r.name + " (" + entry.info.origin.describe() + ")");
        }
        if (m == 0) visit(*next.task(r.name));
      }
      path.pop_back();
      mark[name] = 2;
    };
    for (const auto& entry : next.tasks_)
      if (mark[entry.task->name()] == 0) visit(entry);
  }

  std::shared_ptr<const MatrixSnapshot<R>> current_;
  std::mutex edit_mutex_;
};

}  // namespace taskmatrix
