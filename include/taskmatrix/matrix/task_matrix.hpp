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

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/matrix/entries.hpp>
#include <taskmatrix/matrix/not_applicable.hpp>
#include <taskmatrix/matrix/query.hpp>
#include <taskmatrix/matrix/snapshot.hpp>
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
      throw ModelError("condition '" + name + "' is already in the matrix (from " +
                       next_->conditions_.at(name).info.origin.describe() +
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
      throw ModelError("task '" + task->name() + "' is already in the matrix (from " +
                       existing->info.origin.describe() + "): replace it, or give this one another name");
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
        if (std::none_of(info.uses.begin(), info.uses.end(), [&](const Reference& r) {
              return r.kind == Reference::Kind::task && r.name == state.task->name();
            }))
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
      case Reference::Kind::condition:
        removed = next_->conditions_.erase(name) > 0;
        break;
      case Reference::Kind::posture:
        removed = next_->postures_.erase(name) > 0;
        break;
      case Reference::Kind::motion:
        removed = next_->motions_.erase(name) > 0;
        break;
      case Reference::Kind::task: {
        auto& tasks = next_->tasks_;
        const auto it =
            std::find_if(tasks.begin(), tasks.end(), [&](const TaskEntry<R>& e) { return e.task->name() == name; });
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
        case Reference::Kind::condition:
          return next.conditions_.count(r.name) > 0;
        case Reference::Kind::posture:
          return next.postures_.count(r.name) > 0;
        case Reference::Kind::motion:
          return next.motions_.count(r.name) > 0;
        case Reference::Kind::task:
          return next.task(r.name) != nullptr;
      }
      return false;
    };
    auto verify = [&](const char* what, const std::string& name, const EntryInfo& info) {
      for (const auto& r : info.uses)
        if (!has(r))
          throw ModelError(std::string(what) + " '" + name + "' (" + info.origin.describe() + ") uses " +
                           reference_name(r.kind) + " '" + r.name +
                           "', which is not in the matrix: add it, or change the reference");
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
          throw ModelError("macro tasks contain themselves: " + loop + r.name + " (" + entry.info.origin.describe() +
                           ")");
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
