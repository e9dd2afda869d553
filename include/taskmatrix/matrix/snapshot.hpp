#pragma once
/// \file snapshot.hpp
/// MatrixSnapshot<R>: one immutable version of the task matrix, its entries by name and the
/// indexes its queries intersect.

#include <taskmatrix/matrix/entries.hpp>
#include <taskmatrix/matrix/not_applicable.hpp>
#include <taskmatrix/matrix/query.hpp>
#include <taskmatrix/mdm/macro_task.hpp>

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
        throw ModelError("task '" + std::string(name) + "' is not applicable on robot '" + model_->name +
                         "': " + entry->why_not);
      return *entry;
    }
    std::string known;
    for (std::size_t i = 0; i < tasks_.size() && i < 20; ++i) known += (i ? ", " : "") + tasks_[i].task->name();
    throw ModelError("the task matrix has no task '" + std::string(name) + "'" +
                     (tasks_.empty() ? std::string(" (it is empty)")
                                     : " (it has " + known + (tasks_.size() > 20 ? ", ..." : "") + ")"));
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
      for (std::size_t l = 1; l < lists.size() && everywhere; ++l)
        everywhere = std::binary_search(lists[l]->begin(), lists[l]->end(), id);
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
  Startable can_start(const TaskEntry<R>& entry, const RobotState<R>& robot, const WorldState& world,
                      ChainSet in_use = {}) const {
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
  const TaskEntry<R>& choose(std::string_view kind, const RobotState<R>& robot, const WorldState& world,
                             ChainSet in_use = {}) const {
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
          if (std::find(abstract.candidates.begin(), abstract.candidates.end(), term.index) !=
              abstract.candidates.end())
            add(abstract.name);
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

}  // namespace taskmatrix
