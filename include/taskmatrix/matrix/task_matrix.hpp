#pragma once
/// \file task_matrix.hpp
/// TaskMatrix<R> (paper I-A, III): the store of conditions, postures, motions, task programs and
/// macro tasks, by name, with the references between them checked, queried through indexes, and
/// extended while the robot runs.
///
/// - **Snapshots.** The matrix is a sequence of immutable MatrixSnapshot<R>s. Readers take the
///   current one (`snapshot()`) and keep it as long as they like; an edit copies the current one
///   (sharing all of it: its stores are persistent maps), applies every change, checks what it
///   touched and publishes the result in one step, or throws and publishes nothing. An edit costs
///   what it changes, not the size of the matrix. A running task holds its Task object, so it
///   keeps the version it started with; new requests see the new version. The execution
///   manager's tick never reads the matrix at all.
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
#include <unordered_set>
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
    if (const auto* existing = next_->condition(name))
      throw ModelError("condition '" + name + "' is already in the matrix (from " + existing->info.origin.describe() +
                       "): replace it, or give this one another name");
    put_condition(std::move(condition), std::move(info));
  }
  /// Adds or replaces condition `condition`. A not_applicable_condition() makes its entry not applicable.
  void put_condition(Condition<R> condition, EntryInfo info = {}) {
    std::string name = condition.name();
    touched_.push_back({Reference::Kind::condition, name});
    next_->put_named(next_->conditions_, Reference::Kind::condition, std::move(name),
                     condition_entry(std::move(condition), std::move(info)));
  }
  /// Adds posture `name` (a file name, `wave-posture.xml`); an existing one is replaced.
  void put_posture(std::string name, std::shared_ptr<const Posture<R>> posture, EntryInfo info = {}) {
    if (!posture) throw ModelError("posture '" + name + "' is empty");
    touched_.push_back({Reference::Kind::posture, name});
    next_->put_named(next_->postures_, Reference::Kind::posture, std::move(name),
                     std::make_shared<const PostureEntry<R>>(PostureEntry<R>{std::move(posture), std::move(info)}));
  }
  /// Adds motion `name` (a file name, `wave.xml`); an existing one is replaced.
  void put_motion(std::string name, std::shared_ptr<const TrajectorySet<R>> motion, EntryInfo info = {}) {
    if (!motion) throw ModelError("motion '" + name + "' is empty");
    touched_.push_back({Reference::Kind::motion, name});
    next_->put_named(next_->motions_, Reference::Kind::motion, std::move(name),
                     std::make_shared<const MotionEntry<R>>(MotionEntry<R>{std::move(motion), std::move(info)}));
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
    std::string name = task->name();
    std::string entry_kind = kind.empty() ? name : std::move(kind);
    auto entry = std::make_shared<const TaskEntry<R>>(
        TaskEntry<R>{std::move(task), std::move(entry_kind), std::move(info), !not_applicable,
                     not_applicable ? not_applicable->reason() : std::string()});
    // A task removed earlier in this edit and put back counts as replaced: what used it is rebound.
    const bool was_removed = std::any_of(removed_.begin(), removed_.end(), [&](const Reference& r) {
      return r.kind == Reference::Kind::task && r.name == name;
    });
    if (next_->put_task_entry(std::move(entry)) || was_removed) replaced_.push_back(name);
    touched_.push_back({Reference::Kind::task, std::move(name)});
  }
  /// Removes the entry `name` of kind `kind`; throws ModelError when there is none. (Entries still
  /// referring to it make the edit fail when it is checked.)
  void remove(Reference::Kind kind, const std::string& name) {
    bool removed = false;
    switch (kind) {
      case Reference::Kind::condition:
        removed = next_->remove_named(next_->conditions_, kind, name);
        break;
      case Reference::Kind::posture:
        removed = next_->remove_named(next_->postures_, kind, name);
        break;
      case Reference::Kind::motion:
        removed = next_->remove_named(next_->motions_, kind, name);
        break;
      case Reference::Kind::task:
        removed = next_->remove_task_entry(name);
        break;
    }
    if (!removed) throw ModelError(std::string("there is no ") + reference_name(kind) + " '" + name + "' to remove");
    removed_.push_back({kind, name});
  }

private:
  template <class>
  friend class TaskMatrix;
  explicit MatrixEdit(std::shared_ptr<MatrixSnapshot<R>> next) : next_(std::move(next)) {}
  static std::shared_ptr<const ConditionEntry<R>> condition_entry(Condition<R> condition, EntryInfo info) {
    const auto* body = detail::not_applicable_body(condition);
    std::string why_not = body ? body->reason : std::string();
    return std::make_shared<const ConditionEntry<R>>(
        ConditionEntry<R>{std::move(condition), std::move(info), body == nullptr, std::move(why_not)});
  }
  std::shared_ptr<MatrixSnapshot<R>> next_;
  std::vector<std::string> replaced_;  // tasks replaced (macro tasks using them are rebound)
  std::vector<Reference> touched_;     // entries added or replaced (their references are checked)
  std::vector<Reference> removed_;     // entries removed (nothing may still use them)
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

  /// Applies `change(MatrixEdit<R>&)` to a copy of the current matrix (one that shares all of it),
  /// checks what the change touched (every reference of an entry added or replaced resolves,
  /// nothing uses an entry removed, no macro task contains itself) and publishes it; returns the
  /// new version. When `change` or the check throws, nothing is published and the exception goes
  /// on to the caller. Edits are serialised among themselves; readers never wait for them. The
  /// cost is what the change touches (O(log n) per entry), not the size of the matrix.
  template <class F>
  std::uint64_t edit(F&& change) {
    std::lock_guard<std::mutex> lock(edit_mutex_);  // writers only: snapshot() never takes it
    auto next = std::make_shared<MatrixSnapshot<R>>(*snapshot());
    MatrixEdit<R> edit(next);
    change(edit);
    rebind(*next, std::move(edit.replaced_), edit.touched_);
    check(*next, edit.touched_, edit.removed_);
    next->version_ += 1;
    std::atomic_store(&current_, std::shared_ptr<const MatrixSnapshot<R>>(std::move(next)));
    return version();
  }

private:
  // Macro tasks that use a replaced task are rebuilt to use the new one (and so, in turn, those
  // that use them), found through the references kept in the snapshot, not by looking at every
  // task. A loop among macro tasks stops the rounds (check() then refuses it).
  static void rebind(MatrixSnapshot<R>& next, std::vector<std::string> replaced, std::vector<Reference>& touched) {
    std::unordered_set<std::string> seen;
    for (std::size_t round = 0; !replaced.empty() && round <= seen.size(); ++round) {
      std::vector<std::string> again;
      for (const auto& name : replaced) {
        const auto* found = next.users_of(Reference::Kind::task, name);
        if (!found) continue;
        const PersistentSet<std::string> users = *found;  // rebinding changes the references
        for (const std::string& key : users) {
          if (MatrixSnapshot<R>::reference_kind(key) != Reference::Kind::task) continue;
          std::string user = key.substr(1);
          const auto* entry = next.task(user);
          const auto* macro = entry ? dynamic_cast<const MacroTask<R>*>(entry->task.get()) : nullptr;
          if (!macro) continue;
          auto rebound = std::make_shared<TaskEntry<R>>(*entry);
          rebound->task = macro->rebound([&](const std::string& state) -> std::shared_ptr<const Task<R>> {
            const auto* current = next.task(state);
            return current ? current->task : nullptr;
          });
          next.put_task_entry(std::move(rebound));
          touched.push_back({Reference::Kind::task, user});
          seen.insert(user);
          if (std::find(again.begin(), again.end(), user) == again.end()) again.push_back(std::move(user));
        }
      }
      replaced = std::move(again);
    }
  }

  // What the edit touched is consistent: every reference of an entry added or replaced resolves,
  // nothing still uses an entry removed, and no macro task contains itself. (The rest of the
  // matrix was consistent before, and nothing it refers to changed.)
  static void check(const MatrixSnapshot<R>& next, const std::vector<Reference>& touched,
                    const std::vector<Reference>& removed) {
    auto info_of = [&](Reference::Kind kind, std::string_view name) -> const EntryInfo* {
      auto info = [](const auto* entry) -> const EntryInfo* { return entry ? &entry->info : nullptr; };
      switch (kind) {
        case Reference::Kind::condition:
          return info(next.condition(name));
        case Reference::Kind::posture:
          return info(next.posture(name));
        case Reference::Kind::motion:
          return info(next.motion(name));
        case Reference::Kind::task:
          return info(next.task(name));
      }
      return nullptr;
    };
    auto verify = [&](Reference::Kind kind, const std::string& name, const EntryInfo& info) {
      for (const auto& r : info.uses)
        if (!info_of(r.kind, r.name))
          throw ModelError(std::string(reference_name(kind)) + " '" + name + "' (" + info.origin.describe() +
                           ") uses " + reference_name(r.kind) + " '" + r.name +
                           "', which is not in the matrix: add it, or change the reference");
    };
    for (const auto& r : touched)
      if (const auto* info = info_of(r.kind, r.name)) verify(r.kind, r.name, *info);
    for (const auto& r : removed) {
      if (info_of(r.kind, r.name)) continue;  // put back in the same edit
      const auto* users = next.users_of(r.kind, r.name);
      if (!users) continue;  // (a set of users is dropped when it empties)
      const std::string& key = *users->begin();
      const Reference user{MatrixSnapshot<R>::reference_kind(key), key.substr(1)};
      verify(user.kind, user.name, *info_of(user.kind, user.name));  // throws: it uses `r`
    }
    // Cycles among tasks: only a task added or replaced can close a loop; depth-first from each,
    // naming the loop.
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
        if (m == 0)
          if (const auto* used = next.task(r.name)) visit(*used);
      }
      path.pop_back();
      mark[name] = 2;
    };
    auto uses_tasks = [](const TaskEntry<R>& entry) {
      return std::any_of(entry.info.uses.begin(), entry.info.uses.end(),
                         [](const Reference& r) { return r.kind == Reference::Kind::task; });
    };
    for (const auto& r : touched)
      if (r.kind == Reference::Kind::task)
        if (const auto* entry = next.task(r.name); entry && uses_tasks(*entry) && mark[r.name] == 0) visit(*entry);
  }

  std::shared_ptr<const MatrixSnapshot<R>> current_;
  std::mutex edit_mutex_;
};

}  // namespace taskmatrix
