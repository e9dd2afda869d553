#pragma once
/// \file snapshot.hpp
/// MatrixSnapshot<R>: one immutable version of the task matrix, its entries by name and the
/// indexes its queries intersect.
///
/// Every store of a snapshot (its entries, the name table, each posting list, the references
/// between entries) is a PersistentMap: the next version shares every node an edit did not touch,
/// so an edit costs what it changes (O(log n) per entry changed), not the size of the matrix.

#include <taskmatrix/core/persistent_map.hpp>
#include <taskmatrix/core/persistent_string_map.hpp>
#include <taskmatrix/matrix/entries.hpp>
#include <taskmatrix/matrix/entry_views.hpp>
#include <taskmatrix/matrix/not_applicable.hpp>
#include <taskmatrix/matrix/query.hpp>
#include <taskmatrix/mdm/macro_task.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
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
    const auto* slot = task_index_.find(name);
    return slot ? slot->entry : nullptr;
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
    std::size_t listed = 0;
    for (const auto& entry : tasks()) {
      if (listed == 20) break;
      known += (listed++ ? ", " : "") + entry.task->name();
    }
    throw ModelError("the task matrix has no task '" + std::string(name) + "'" +
                     (tasks_.empty() ? std::string(" (it is empty)")
                                     : " (it has " + known + (tasks_.size() > 20 ? ", ..." : "") + ")"));
  }
  /// Every task, in the order added (a replaced task keeps its place).
  EntriesInOrder<TaskEntry<R>> tasks() const noexcept { return EntriesInOrder<TaskEntry<R>>(tasks_); }
  /// Every condition, by name.
  EntriesByName<ConditionEntry<R>> conditions() const noexcept { return EntriesByName<ConditionEntry<R>>(conditions_); }
  /// Every posture, by name.
  EntriesByName<PostureEntry<R>> postures() const noexcept { return EntriesByName<PostureEntry<R>>(postures_); }
  /// Every motion, by name.
  EntriesByName<MotionEntry<R>> motions() const noexcept { return EntriesByName<MotionEntry<R>>(motions_); }

  /// The tasks that are not applicable on this robot, in the order added (each says why).
  std::vector<const TaskEntry<R>*> inapplicable() const {
    std::vector<const TaskEntry<R>*> out;
    for (const auto& entry : tasks())
      if (!entry.applicable) out.push_back(&entry);
    return out;
  }
  /// The conditions that are not applicable on this robot, by name (each says why).
  std::vector<const ConditionEntry<R>*> inapplicable_conditions() const {
    std::vector<const ConditionEntry<R>*> out;
    for (const auto& [name, entry] : conditions())
      if (!entry.applicable) out.push_back(&entry);
    return out;
  }

  /// The tasks matching `query`, in the order added: posting lists intersected, smallest first.
  /// Tasks not applicable on this robot are left out unless `query.include_inapplicable`.
  std::vector<const TaskEntry<R>*> select(const TaskQuery& query) const {
    std::vector<const PostingList*> lists;
    lists.reserve(4 + query.tags.size() + query.parameters.size());
    static const PostingList none;
    auto add = [&](const auto& index, const auto& key) {
      const auto* list = index.find(key);
      lists.push_back(list ? list : &none);
    };
    if (query.kind) add(by_kind_, *query.kind);
    for (const auto& tag : query.tags) add(by_tag_, tag);
    if (query.task_class) add(by_class_, static_cast<int>(*query.task_class));
    for (const auto& p : query.parameters) add(by_parameter_, p);
    if (query.takes) add(by_type_, static_cast<int>(*query.takes));
    if (query.runs_on) add(by_chain_, chain_key(*query.runs_on));
    std::vector<const TaskEntry<R>*> out;
    if (lists.empty()) {
      for (const auto& entry : tasks())
        if (entry.applicable || query.include_inapplicable) out.push_back(&entry);
      return out;
    }
    std::sort(lists.begin(), lists.end(), [](const auto* a, const auto* b) { return a->size() < b->size(); });
    // The smallest list walked in order; a cursor in each other list moves on to each of its ids.
    using Cursor = typename PostingList::const_iterator;
    std::array<Cursor, 7> few;  // in place for the usual query; `many` when it names more
    std::vector<Cursor> many;
    const std::size_t others = lists.size() - 1;
    if (others > few.size()) many.resize(others);
    Cursor* const cursors = others > few.size() ? many.data() : few.data();
    for (std::size_t l = 0; l < others; ++l) cursors[l] = lists[l + 1]->begin();
    lists.front()->for_each_until([&](std::uint64_t id, const TaskEntry<R>* entry) {
      for (std::size_t l = 0; l < others; ++l) {
        Cursor& cursor = cursors[l];
        cursor.seek(id);
        if (cursor == Cursor()) return false;  // a list has no more ids: nothing more can match
        if ((*cursor).first != id) return true;
      }
      if (entry->applicable || query.include_inapplicable) out.push_back(entry);
      return true;
    });
    return out;
  }

  /// The same answer by looking at every task (the benchmark's baseline; also a cross-check).
  std::vector<const TaskEntry<R>*> select_by_scan(const TaskQuery& query) const {
    std::vector<const TaskEntry<R>*> out;
    for (const auto& entry : tasks())
      if (matches(entry, query)) out.push_back(&entry);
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

  // A posting list: the tasks with one index key, by id (so in the order added).
  using PostingList = PersistentMap<std::uint64_t, const TaskEntry<R>*>;
  template <class E>
  using ByName = PersistentMap<std::string, std::shared_ptr<const E>>;

  template <class E>
  static const E* find(const ByName<E>& map, std::string_view name) {
    const auto* entry = map.find(name);
    return entry ? entry->get() : nullptr;
  }

  // The index key of a chain word: the robot's own name for a specific chain (or role), the name
  // of an abstract chain; the word itself when the robot has no such chain.
  std::string chain_key(const std::string& word) const {
    if (const auto id = model_->chains.find(word)) return model_->chains[*id].name;
    return word;
  }

  bool matches(const TaskEntry<R>& entry, const TaskQuery& query) const {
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
          add(std::string(ChainTable::chain_word(word)));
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

  // The references key of an entry: its kind as one character, then its name.
  static std::string reference_key(Reference::Kind kind, std::string_view name) {
    std::string key(1, static_cast<char>('0' + static_cast<int>(kind)));
    key += name;
    return key;
  }
  static Reference::Kind reference_kind(const std::string& key) {
    return static_cast<Reference::Kind>(key.front() - '0');
  }

  // Adds `entry` (with `id`) to the posting lists of its keys, or removes it (`add` false).
  void index(std::uint64_t id, const TaskEntry<R>& entry, bool add) {
    const Task<R>& task = *entry.task;
    const TaskEntry<R>* value = add ? &entry : nullptr;
    post(by_kind_, entry.kind, id, value);
    for (const auto& tag : task.tags()) post(by_tag_, tag, id, value);
    post(by_class_, static_cast<int>(task.task_class()), id, value);
    for (const auto& spec : task.schema().specs()) {
      post(by_parameter_, spec.name, id, value);
      post(by_type_, static_cast<int>(spec.type), id, value);
    }
    for (const auto& key : chain_keys(task)) post(by_chain_, key, id, value);
  }
  // Puts `id` (with `entry`) into the posting list of `key`, or takes it out (`entry` null).
  template <class Index, class Key>
  static void post(Index& index, const Key& key, std::uint64_t id, const TaskEntry<R>* entry) {
    if (PostingList* list = index.find_mut(key)) {
      if (entry)
        list->set(id, entry);
      else if (list->erase(id) && list->empty())
        index.erase(key);
    } else if (entry) {
      PostingList added;
      added.set(id, entry);
      index.set(typename Index::key_type(key), std::move(added));
    }
  }

  // Records (or forgets) that entry `name` of `kind` uses what `info` lists.
  void link(Reference::Kind kind, std::string_view name, const EntryInfo& info, bool add) {
    const std::string user = reference_key(kind, name);
    for (const auto& r : info.uses) {
      std::string used = reference_key(r.kind, r.name);
      if (auto* users = used_by_.find_mut(used)) {
        if (add)
          users->set(user);
        else if (users->erase(user) && users->empty())
          used_by_.erase(used);
      } else if (add) {
        PersistentSet<std::string> users;
        users.set(user);
        used_by_.set(std::move(used), std::move(users));
      }
    }
  }
  // The entries that use entry `name` of `kind`, as reference keys; nullptr when none does.
  const PersistentSet<std::string>* users_of(Reference::Kind kind, std::string_view name) const {
    return used_by_.find(reference_key(kind, name));
  }

  // Adds or replaces the task entry of `entry`'s name (a replaced task keeps its place); returns
  // whether one was replaced.
  bool put_task_entry(std::shared_ptr<const TaskEntry<R>> entry) {
    const std::string& name = entry->task->name();
    std::uint64_t id = next_id_;
    const bool replaced = remove_task_entry(name, &id);
    if (!replaced) ++next_id_;
    task_index_.set(name, TaskSlot{id, entry.get()});
    index(id, *entry, true);
    link(Reference::Kind::task, name, entry->info, true);
    tasks_.set(id, std::move(entry));
    return replaced;
  }
  // Takes task `name` out of every index (out of the name table too unless `keep_id` is given,
  // which then receives its id, for put_task_entry); returns whether there was one.
  bool remove_task_entry(std::string_view name, std::uint64_t* keep_id = nullptr) {
    const auto* found = task_index_.find(name);
    if (!found) return false;
    const std::uint64_t id = found->id;
    const std::shared_ptr<const TaskEntry<R>> old = *tasks_.find(id);
    index(id, *old, false);
    link(Reference::Kind::task, name, old->info, false);
    if (keep_id) {
      *keep_id = id;
    } else {
      tasks_.erase(id);
      task_index_.erase(name);
    }
    return true;
  }
  // Adds or replaces the entry `name` of a by-name store.
  template <class E>
  void put_named(ByName<E>& map, Reference::Kind kind, std::string name, std::shared_ptr<const E> entry) {
    remove_named(map, kind, name);
    link(kind, name, entry->info, true);
    map.set(std::move(name), std::move(entry));
  }
  // Removes the entry `name` of a by-name store; returns whether there was one.
  template <class E>
  bool remove_named(ByName<E>& map, Reference::Kind kind, std::string_view name) {
    const auto* found = map.find(name);
    if (!found) return false;
    link(kind, name, (*found)->info, false);
    map.erase(name);
    return true;
  }

  const RobotModel<R>* model_;
  std::uint64_t version_ = 0;
  std::uint64_t next_id_ = 0;  // the id of the next task added: ids only grow, so they keep the order added
  ByName<ConditionEntry<R>> conditions_;
  ByName<PostureEntry<R>> postures_;
  ByName<MotionEntry<R>> motions_;
  PersistentMap<std::uint64_t, std::shared_ptr<const TaskEntry<R>>> tasks_;  // by id
  struct TaskSlot {
    std::uint64_t id;
    const TaskEntry<R>* entry;  // held by tasks_
  };
  PersistentStringMap<TaskSlot> task_index_;  // name to id and entry
  PersistentStringMap<PostingList> by_kind_, by_tag_, by_parameter_, by_chain_;
  PersistentMap<int, PostingList> by_class_, by_type_;
  // Reference key of an entry to the reference keys of the entries that use it.
  PersistentStringMap<PersistentSet<std::string>> used_by_;
};

}  // namespace taskmatrix
