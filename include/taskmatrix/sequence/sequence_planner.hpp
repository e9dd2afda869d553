#pragma once
/// \file sequence_planner.hpp
/// A planner for sequences of tasks (the paper's future work, VII): given a goal (conditions to
/// make true, or a task to run whose preconditions are false now) and the state now, it searches
/// the matrix's tasks by their preconditions and effects (effects.hpp) and returns a macro task
/// that runs them and reaches the goal, or the reason none exists within its bounds.
///
/// The steps run at once where nothing orders them: a step waits for an earlier one when the two
/// may claim a chain in common (an abstract chain counts as every chain it may stand for; chains
/// sharing joints count as one), or when one needs, sets or undoes a condition the other needs or
/// sets. The last step (the goal's task, or the step that completes the goal) waits for all the
/// others, so the machine ends when everything has. Two arms' postural tasks before a task that
/// needs both postures rise together; the wave after get-ready-to-wave still follows it.
///
/// The plan is an ordinary macro task: request it from the ExecutionManager, draw it, put it in
/// the matrix, or write its `definition` into a matrix file. The matrix does not change.
///
/// The search is A* over the truth values of the conditions involved, each task costing one, so
/// the plan found is a shortest one; it expands at most PlanOptions::max_expansions states and
/// plans at most PlanOptions::max_tasks tasks. A task is a step of a plan only when it is
/// applicable on the robot and needs no parameter that has no default (the planner cannot choose
/// a target); the goal's own task takes the parameters the goal gives.
///
///     auto plan = sequence::plan(*matrix.snapshot(), now, sequence::Goal<R>::run(wave, {}));
///     if (plan) manager.request(plan.macro);  // get-ready-to-wave, then wave
///     else std::cout << plan.reason;         // "no task makes 'ready-to-wave' true ..."

#include <taskmatrix/matrix/entries.hpp>
#include <taskmatrix/matrix/snapshot.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/sequence/effects.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <queue>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace taskmatrix::sequence {

/// The bounds of a search.
struct PlanOptions {
  int max_tasks = 8;            ///< most tasks a plan may have before the goal's own task
  int max_expansions = 100000;  ///< most states the search expands before it gives up
};

/// What a plan must reach: every condition in `conditions` at its value, then, when `task` is
/// set, that task run with `parameters` (its preconditions join the conditions).
template <class R>
struct Goal {
  std::vector<Effect<R>> conditions;    ///< each must have its value at the end
  std::shared_ptr<const Task<R>> task;  ///< run last, or null
  Parameters parameters;                ///< the parameters `task` runs with

  /// The goal that `condition` holds (or, with `value` false, does not).
  static Goal holds(Condition<R> condition, bool value = true) {
    Goal goal;
    goal.conditions.push_back({std::move(condition), value});
    return goal;
  }
  /// The goal of running `task` with `parameters`, its preconditions satisfied first.
  static Goal run(std::shared_ptr<const Task<R>> task, Parameters parameters = {}) {
    Goal goal;
    goal.task = std::move(task);
    goal.parameters = std::move(parameters);
    return goal;
  }
};

/// The answer of plan(): the tasks in order and the macro task running them, or why none.
template <class R>
struct SequencePlan {
  bool found = false;                                 ///< a plan reaches the goal
  std::string reason;                                 ///< why not (or, found, what was already true)
  std::vector<std::shared_ptr<const Task<R>>> steps;  ///< in the order found; the goal's task last
  /// For each step, the earlier steps it starts after (by index into `steps`; empty: with the
  /// machine). Steps neither waits for run at once. A step waited for through another is not listed.
  std::vector<std::vector<int>> after;
  std::shared_ptr<const MacroTask<R>> macro;     ///< the steps as a machine (null when no step)
  std::shared_ptr<const Definition> definition;  ///< the same as a `<macro>` element
  int expanded = 0;                              ///< states the search expanded
  /// True when a plan was found.
  explicit operator bool() const noexcept { return found; }
  /// The steps' task names in order, `get-ready-to-wave -> wave`: ` -> ` before a step that waits
  /// for the one before it (directly or through others), ` + ` before one that runs beside it
  /// (`raise-left + raise-right -> cheer`).
  std::string describe() const {
    std::string out;
    for (std::size_t s = 0; s < steps.size(); ++s) {
      if (s > 0) out += waits(s, s - 1) ? " -> " : " + ";
      out += steps[s]->name();
    }
    return out.empty() ? std::string("(nothing to do)") : out;
  }
  /// True when step `later` waits for step `earlier`, directly or through others.
  bool waits(std::size_t later, std::size_t earlier) const {
    if (later >= after.size()) return later > earlier;  // no order given: in sequence
    for (int k : after[later])
      if (static_cast<std::size_t>(k) == earlier || waits(static_cast<std::size_t>(k), earlier)) return true;
    return false;
  }
};

namespace detail {

/// A parameter value as a matrix file writes it (io::parse_value reads it back).
inline std::string value_text(const ParameterValue& value) {
  char buffer[160];
  if (const double* d = std::get_if<double>(&value)) {
    std::snprintf(buffer, sizeof buffer, "%.17g", *d);
    return buffer;
  }
  if (const long* i = std::get_if<long>(&value)) return std::to_string(*i);
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const std::string* s = std::get_if<std::string>(&value)) return *s;
  if (const Eigen::Vector3d* v = std::get_if<Eigen::Vector3d>(&value)) {
    std::snprintf(buffer, sizeof buffer, "%.17g %.17g %.17g", v->x(), v->y(), v->z());
    return buffer;
  }
  const auto& pose = std::get<Eigen::Isometry3d>(value);
  const Eigen::Vector3d ypr = pose.linear().eulerAngles(2, 1, 0);  // yaw, pitch, roll: z * y * x
  std::snprintf(buffer, sizeof buffer, "%.17g %.17g %.17g %.17g %.17g %.17g", pose.translation().x(),
                pose.translation().y(), pose.translation().z(), ypr(2), ypr(1), ypr(0));
  return buffer;
}

/// A step the search may take: a task, the conditions it needs (by index, with their value) and
/// what it changes.
struct Action {
  int entry = -1;                             ///< index into the planner's tasks
  std::vector<std::pair<int, bool>> needs;    ///< conditions that must have these values
  std::vector<std::pair<int, bool>> changes;  ///< conditions it sets
};

/// The search: conditions numbered, actions built, A* run.
template <class R>
class Search {
public:
  Search(const MatrixSnapshot<R>& snapshot, const ConditionContext<R>& now, const Goal<R>& goal, PlanOptions options)
      : snapshot_(snapshot), now_(now), goal_(goal), options_(options) {}

  SequencePlan<R> run(const std::string& name) {
    SequencePlan<R> out;
    if (goal_.task)
      if (const auto* entry = snapshot_.task(goal_.task->name());
          entry && entry->task == goal_.task && !entry->applicable) {
        out.reason =
            "task '" + goal_.task->name() + "' is not applicable on " + snapshot_.model().name + ": " + entry->why_not;
        return out;
      }
    collect();
    std::vector<char> start(conditions_.size());
    for (std::size_t c = 0; c < conditions_.size(); ++c) start[c] = conditions_[c].holds(now_) ? 1 : 0;
    std::vector<int> path;
    if (!search(start, path, out.expanded)) {
      out.reason = why_none(start, out.expanded);
      return out;
    }
    out.found = true;
    path_ = path;
    for (int a : path)
      out.steps.push_back(tasks_[static_cast<std::size_t>(actions_[static_cast<std::size_t>(a)].entry)]);
    if (goal_.task) out.steps.push_back(goal_.task);
    if (out.steps.empty()) {
      out.reason = "the goal holds already: nothing to do";
      return out;
    }
    build(name, out);
    return out;
  }

private:
  int index_of(const Condition<R>& condition) {
    const auto [it, added] = by_name_.emplace(condition.name(), static_cast<int>(conditions_.size()));
    if (added) conditions_.push_back(condition);
    return it->second;
  }

  // Numbers every condition the goal, the tasks' preconditions and their effects name, then
  // makes an action of every task that may be a step.
  void collect() {
    for (const auto& literal : goal_.conditions) goal_needs_.emplace_back(index_of(literal.condition), literal.value);
    if (goal_.task)
      for (const auto& c : goal_.task->preconditions()) goal_needs_.emplace_back(index_of(c), true);
    for (const auto& [name, entry] : snapshot_.conditions())
      if (entry.applicable) index_of(entry.condition);
    for (const auto& entry : snapshot_.tasks()) {
      if (!entry.applicable) continue;
      const auto& specs = entry.task->schema().specs();
      if (std::any_of(specs.begin(), specs.end(), [](const ParameterSpec& s) { return !s.fallback; })) {
        needs_parameters_.push_back(entry.task->name());
        continue;
      }
      for (const auto& c : entry.task->preconditions()) index_of(c);
      for (const auto& e : entry.task->effects()) index_of(e.condition);
      tasks_.push_back(entry.task);
    }
    for (std::size_t t = 0; t < tasks_.size(); ++t) {
      Action action;
      action.entry = static_cast<int>(t);
      for (const auto& c : tasks_[t]->preconditions()) action.needs.emplace_back(index_of(c), true);
      const std::vector<int> moved = joints_moved(snapshot_.model(), *tasks_[t]);
      for (std::size_t c = 0; c < conditions_.size(); ++c) {
        const Change change = effect_on(*tasks_[t], conditions_[c], moved);
        if (change != Change::none) action.changes.emplace_back(static_cast<int>(c), change == Change::makes_true);
      }
      if (!action.changes.empty()) actions_.push_back(std::move(action));
    }
  }

  static bool satisfied(const std::vector<char>& state, const std::vector<std::pair<int, bool>>& needs) {
    for (const auto& [c, value] : needs)
      if ((state[static_cast<std::size_t>(c)] != 0) != value) return false;
    return true;
  }

  // A* with cost one per task and the heuristic 1 while the goal does not hold (admissible):
  // a shortest sequence, the one with fewer unmet goal conditions first among equals.
  bool search(const std::vector<char>& start, std::vector<int>& path, int& expanded) {
    struct Node {
      std::vector<char> state;
      int parent = -1, action = -1, cost = 0;
    };
    std::vector<Node> nodes{{start, -1, -1, 0}};
    auto unmet = [&](const std::vector<char>& state) {
      int n = 0;
      for (const auto& [c, value] : goal_needs_) n += (state[static_cast<std::size_t>(c)] != 0) != value;
      return n;
    };
    using Key = std::tuple<int, int, int>;  // f, unmet, node
    std::priority_queue<Key, std::vector<Key>, std::greater<Key>> open;
    std::set<std::vector<char>> seen{start};
    open.emplace(unmet(start) > 0 ? 1 : 0, unmet(start), 0);
    while (!open.empty() && expanded < options_.max_expansions) {
      const int n = std::get<2>(open.top());
      open.pop();
      ++expanded;
      if (satisfied(nodes[static_cast<std::size_t>(n)].state, goal_needs_)) {
        for (int at = n; nodes[static_cast<std::size_t>(at)].parent >= 0;
             at = nodes[static_cast<std::size_t>(at)].parent)
          path.insert(path.begin(), nodes[static_cast<std::size_t>(at)].action);
        return true;
      }
      if (nodes[static_cast<std::size_t>(n)].cost >= options_.max_tasks) continue;
      for (std::size_t a = 0; a < actions_.size(); ++a) {
        const Action& action = actions_[a];
        if (!satisfied(nodes[static_cast<std::size_t>(n)].state, action.needs)) continue;
        std::vector<char> next = nodes[static_cast<std::size_t>(n)].state;
        for (const auto& [c, value] : action.changes) next[static_cast<std::size_t>(c)] = value ? 1 : 0;
        if (!seen.insert(next).second) continue;
        const int cost = nodes[static_cast<std::size_t>(n)].cost + 1, left = unmet(next);
        nodes.push_back({std::move(next), n, static_cast<int>(a), cost});
        open.emplace(cost + (left > 0 ? 1 : 0), left, static_cast<int>(nodes.size() - 1));
      }
    }
    return false;
  }

  // Why no plan: the first goal condition no task can bring to its value (ignoring what tasks
  // undo), with what the tasks that could would need; else the bounds.
  std::string why_none(const std::vector<char>& start, int expanded) const {
    std::vector<std::set<bool>> reachable(conditions_.size());
    for (std::size_t c = 0; c < conditions_.size(); ++c) reachable[c].insert(start[c] != 0);
    auto can = [&](const std::vector<std::pair<int, bool>>& needs) {
      for (const auto& [c, value] : needs)
        if (!reachable[static_cast<std::size_t>(c)].count(value)) return false;
      return true;
    };
    for (bool grew = true; grew;) {
      grew = false;
      for (const auto& action : actions_)
        if (can(action.needs))
          for (const auto& [c, value] : action.changes)
            grew = reachable[static_cast<std::size_t>(c)].insert(value).second || grew;
    }
    for (const auto& [c, value] : goal_needs_) {
      if (reachable[static_cast<std::size_t>(c)].count(value)) continue;
      const Condition<R>& condition = conditions_[static_cast<std::size_t>(c)];
      std::string out = "no task makes condition '" + condition.name() + "' " + (value ? "true" : "false");
      if (value) {
        const auto report = condition.explain(now_);
        if (!report.reason.empty()) out += " (false now: " + report.reason + ")";
      }
      std::vector<std::string> blocked;
      for (const auto& action : actions_)
        for (const auto& [changed, to] : action.changes)
          if (changed == c && to == value)
            blocked.push_back("'" + tasks_[static_cast<std::size_t>(action.entry)]->name() + "'");
      if (!blocked.empty()) out += "; the tasks that would, " + join(blocked) + ", need conditions no task makes true";
      if (!needs_parameters_.empty())
        out += "; left out as steps because they need parameters: " + join(needs_parameters_);
      return out;
    }
    return "no sequence of at most " + std::to_string(options_.max_tasks) + " tasks reaches the goal (" +
           std::to_string(expanded) + " states searched): raise PlanOptions::max_tasks or max_expansions";
  }

  static std::string join(const std::vector<std::string>& words) {
    std::string out;
    for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
    return out;
  }

  // The chains a task may claim: its specific chains, and every chain its abstract ones may stand for.
  std::vector<ChainId> chains_of(const Task<R>& task) const {
    const auto& table = snapshot_.model().chains;
    const ChainRequest request = task.chain_request(snapshot_.model());
    std::vector<ChainId> out;
    for (int t = 0; t < request.size; ++t) {
      const auto& term = request.terms[static_cast<std::size_t>(t)];
      if (!term.abstract)
        out.push_back(term.index);
      else
        for (ChainId c : table.abstract_chains()[term.index].candidates) out.push_back(c);
    }
    return out;
  }

  // For each step, the earlier steps it must follow (the file comment), reduced: a step followed
  // through another is left out.
  std::vector<std::vector<int>> order(const SequencePlan<R>& out) const {
    const std::size_t n = out.steps.size();
    const auto& table = snapshot_.model().chains;
    std::vector<std::vector<ChainId>> chains(n);
    for (std::size_t s = 0; s < n; ++s) chains[s] = chains_of(*out.steps[s]);
    auto shares = [&](std::size_t a, std::size_t b) {
      for (ChainId x : chains[a])
        for (ChainId y : chains[b]) {
          if (x == y) return true;
          const auto& joints = table[y].joints;
          for (int j : table[x].joints)
            if (std::find(joints.begin(), joints.end(), j) != joints.end()) return true;
        }
      return false;
    };
    auto touch = [](const std::vector<std::pair<int, bool>>& a, const std::vector<std::pair<int, bool>>& b) {
      for (const auto& x : a)
        for (const auto& y : b)
          if (x.first == y.first) return true;
      return false;
    };
    std::vector<std::vector<int>> direct(n);
    std::vector<std::vector<char>> before(n, std::vector<char>(n, 0));  // [j][i]: i precedes j, directly or not
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t i = 0; i < j; ++i) {
        bool follows = j + 1 == n || shares(i, j);
        if (!follows && j < path_.size()) {  // both searched steps (the goal's task is the last)
          const Action& a = actions_[static_cast<std::size_t>(path_[i])];
          const Action& b = actions_[static_cast<std::size_t>(path_[j])];
          follows = touch(a.changes, b.needs) || touch(a.changes, b.changes) || touch(a.needs, b.changes);
        }
        if (!follows) continue;
        direct[j].push_back(static_cast<int>(i));
        before[j][i] = 1;
        for (std::size_t k = 0; k < n; ++k)
          if (before[i][k]) before[j][k] = 1;
      }
    }
    std::vector<std::vector<int>> reduced(n);
    for (std::size_t j = 0; j < n; ++j)
      for (int i : direct[j])
        if (std::none_of(direct[j].begin(), direct[j].end(), [&](int k) {
              return k != i && before[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
            }))
          reduced[j].push_back(i);
    return reduced;
  }

  // The macro task and its `<macro>` element: one state per step, started with the machine or
  // when the last of the steps it follows completes (a guard on the others' `_done`); the last
  // step is final. A failed step fails the machine (no transition).
  void build(const std::string& name, SequencePlan<R>& out) const {
    MacroBuilder<R> builder(name);
    auto definition = std::make_shared<Definition>();
    definition->element = "macro";
    definition->attributes.emplace_back("name", name);
    std::vector<std::string> names;
    std::map<std::string, int> seen;
    for (std::size_t s = 0; s < out.steps.size(); ++s) {
      const auto& task = out.steps[s];
      const int repeat = ++seen[task->name()];
      names.push_back(repeat == 1 ? task->name() : task->name() + "-" + std::to_string(repeat));
      builder.state(names.back(), task);
      Definition state{"state", {{"name", names.back()}, {"task", task->name()}}, {}};
      if (goal_.task && s + 1 == out.steps.size())
        for (const auto& [parameter, value] : goal_.parameters.entries()) {
          builder.set(parameter, value);
          state.children.push_back({"set", {{"parameter", parameter}, {"value", value_text(value)}}, {}});
        }
      if (s + 1 == out.steps.size()) {
        builder.final();
        state.attributes.emplace_back("final", "true");
      }
      definition->children.push_back(std::move(state));
    }
    out.after = order(out);
    for (std::size_t s = 0; s < names.size(); ++s) {
      const auto& after = out.after[s];
      if (after.empty()) {
        builder.on_start().execute(names[s]);
        definition->children.push_back({"transition",
                                        {{"from", std::string(macro_start_state)},
                                         {"on", std::string(messages::task_complete)},
                                         {"execute", names[s]}},
                                        {}});
        continue;
      }
      for (int from : after) {
        std::string guard;  // the others it follows have completed
        for (int other : after)
          if (other != from)
            guard += (guard.empty() ? "" : " && ") +
                     taskmatrix::detail::guard_name(names[static_cast<std::size_t>(other)]) + "_done > 0";
        builder.on(names[static_cast<std::size_t>(from)], messages::task_complete).execute(names[s]);
        Definition transition{"transition",
                              {{"from", names[static_cast<std::size_t>(from)]},
                               {"on", std::string(messages::task_complete)},
                               {"execute", names[s]}},
                              {}};
        if (!guard.empty()) {
          builder.when(guard);
          transition.attributes.emplace_back("when", guard);
        }
        definition->children.push_back(std::move(transition));
      }
    }
    out.macro = builder.build();
    out.definition = std::move(definition);
  }

  const MatrixSnapshot<R>& snapshot_;
  const ConditionContext<R>& now_;
  const Goal<R>& goal_;
  PlanOptions options_;
  std::vector<Condition<R>> conditions_;
  std::map<std::string, int> by_name_;
  std::vector<std::shared_ptr<const Task<R>>> tasks_;
  std::vector<std::string> needs_parameters_;
  std::vector<Action> actions_;
  std::vector<std::pair<int, bool>> goal_needs_;
  std::vector<int> path_;  // the plan's searched steps (actions), in order
};

}  // namespace detail

/// Plans a sequence of the matrix's tasks from the state `now` to `goal`, as a macro task called
/// `name`. Never throws for a goal it cannot reach: the plan says why.
template <class R>
SequencePlan<R> plan(const MatrixSnapshot<R>& snapshot, const ConditionContext<R>& now, const Goal<R>& goal,
                     const std::string& name = "plan", PlanOptions options = {}) {
  return detail::Search<R>(snapshot, now, goal, options).run(name);
}

}  // namespace taskmatrix::sequence
