#pragma once
/// \file macro_task.hpp
/// Macro tasks as Message-Driven Machines (paper IV and VI-B). An MDM is a Task: it has its own
/// parameters, chains (the union its states may need, reserved for its whole run), pre- and
/// inconditions, and it can be a state of another MDM. Its states map many-to-one onto task
/// programs; several can be active at once. Transitions fire on a message from a named state
/// (`task-complete`, `goal-achieved`, `task-failed`, `planning-started`, `force-quit`, user
/// messages) when their guard holds, and either *execute* (start) or *terminate* (stop) a state.
/// Marked final states end the machine when they end. Guards are muParser expressions
/// (`when("holding > 0")`) or C++ callables (`when(callable)`) over the machine's guard variables
/// (mdm/guard_variables.hpp): its numeric parameters, its states' progress and its world view;
/// state parameters are wired from the machine's parameters and the outputs of finished states.
///
/// The ExecutionManager runs the machine: it delivers messages in the tick (allocation-free: the
/// string guards are compiled to byte code when the run is made) and starts the states the
/// machine asks for between ticks, in service().
///
///     auto pick = MacroBuilder<R>("pick-and-place")
///       .parameter("object", ParameterType::object).parameter("place", ParameterType::vector3)
///       .state("let-go", release).state("reach", reach).wire("object", from_parameter("object"))
///       ...
///       .on_start().execute("let-go").when("holding > 0")
///       .on_start().execute("reach").when("holding == 0")
///       .on("let-go", messages::task_complete).execute("reach")
///       .build();

#include <taskmatrix/mdm/detail/guard.hpp>
#include <taskmatrix/mdm/guard_variables.hpp>
#include <taskmatrix/mdm/transition.hpp>
#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace taskmatrix {

/// Where a state's parameter comes from.
struct Wire {
  /// The kinds of source.
  enum class Source { constant, parameter, output };
  std::string target;                ///< the state task's parameter
  Source source = Source::constant;  ///< what feeds it
  std::string name;                  ///< the machine's parameter, or the output's name
  std::string state;                 ///< for outputs: the state that produced it
  ParameterValue value;              ///< for constants
};

/// A wire source: the machine's parameter `name`.
struct FromParameter {
  std::string name;
};
/// A wire source: output `name` of the last finished run of state `state`.
struct FromOutput {
  std::string state, name;
};
/// The machine's parameter `name`, for wire().
inline FromParameter from_parameter(std::string name) { return {std::move(name)}; }
/// Output `name` of state `state`, for wire().
inline FromOutput from_output(std::string state, std::string name) { return {std::move(state), std::move(name)}; }

/// How a machine ends when one of its final states completes.
enum class FinalOutcome : std::uint8_t {
  completed,  ///< it did its job (the normal path)
  failed,     ///< it did not: a path that gives up cleanly, but whose caller must know
  recovered,  ///< a recovery path: the job was not done, but the failure was caught and the robot
              ///< left safe; the run's reason names the failure it recovered from
};

/// The word for `outcome` in matrix files (`completed`, `failed`, `recovered`).
inline const char* outcome_name(FinalOutcome outcome) noexcept {
  return outcome == FinalOutcome::failed ? "failed" : outcome == FinalOutcome::recovered ? "recovered" : "completed";
}

/// One state: a name, the task it runs, how its parameters are wired, whether it is final.
template <class R>
struct MacroState {
  std::string name;                                ///< unique in the machine
  std::shared_ptr<const Task<R>> task;             ///< the task program (a primitive task or a macro task)
  std::vector<Wire> wires;                         ///< its parameters
  bool final = false;                              ///< ending it ends the machine
  FinalOutcome outcome = FinalOutcome::completed;  ///< final: how the machine ends when it completes
  double wait = 1.0;                               ///< s it may wait to be admitted (a precondition settling)
  /// Its run's priority (empty: its machine's). While it runs, its machine's top-level run stands
  /// at the highest priority of its running states, so a critical state shields its machine from
  /// preemption (ExecutionManager: priorities).
  std::optional<int> priority{};
};

/// What a guard can read, besides the machine's numeric parameters: the machine's world view.
template <class R>
struct MacroView {
  const WorldState& world;  ///< the world
  ChainSet granted;         ///< the machine's chains
  double elapsed = 0;       ///< s since the machine started
  int failures = 0;         ///< task-failed messages received from states so far
};

/// A guard variable defined in C++: `double(const MacroView<R>&)`, evaluated before each guard
/// (in the tick: it must not allocate).
template <class R>
using MacroVariable = std::function<double(const MacroView<R>&)>;

template <class R>
class MacroRun;

/// A macro task: a Message-Driven Machine. Built by MacroBuilder, immutable afterwards.
template <class R>
class MacroTask : public Task<R> {
public:
  /// The chains it needs on `model`: those declared (MacroBuilder::chains, the file's
  /// `kinematic-chain`); when none were, every distinct term of its states' tasks' own requests on
  /// this robot, so a state whose chains come from the robot (a canned task playing the robot's
  /// bow.xml) is covered too. An abstract term one of whose candidates another state names
  /// specifically is covered by it (the bow's two arms cover the wave's `singlearm`); a state that
  /// cannot run here gives the chains it declares. Throws ModelError when the terms are more than a
  /// request holds (then declare the machine's chains).
  ChainRequest chain_request(const RobotModel<R>& model) const override {
    if (declared_chains_) return Task<R>::chain_request(model);
    ChainRequest merged;
    auto add = [&](const ChainRequest::Term& term) {
      for (int k = 0; k < merged.size; ++k) {
        const auto& other = merged.terms[static_cast<std::size_t>(k)];
        if (other.abstract == term.abstract && other.index == term.index) return;
      }
      if (merged.size == max_request_terms)
        throw ModelError("macro task '" + this->name() + "': its states need more than " +
                         std::to_string(max_request_terms) + " chains: declare the machine's chains");
      merged.terms[static_cast<std::size_t>(merged.size++)] = term;
    };
    for (const auto& state : states_) {
      ChainRequest request;
      try {
        request = state.task->chain_request(model);
      } catch (const ModelError&) {  // not applicable here: what it declares, if this robot has it
        if (state.task->chains().empty()) continue;
        try {
          request = model.chains.parse(state.task->chains());
        } catch (const ModelError&) {
          continue;
        }
      }
      for (int i = 0; i < request.size; ++i) add(request.terms[static_cast<std::size_t>(i)]);
    }
    ChainRequest out;  // without the abstract terms a specific term covers
    for (int i = 0; i < merged.size; ++i) {
      const auto& term = merged.terms[static_cast<std::size_t>(i)];
      bool covered = false;
      if (term.abstract)
        for (ChainId candidate : model.chains.abstract_chains()[term.index].candidates)
          for (int k = 0; k < merged.size; ++k)
            covered = covered || (!merged.terms[static_cast<std::size_t>(k)].abstract &&
                                  merged.terms[static_cast<std::size_t>(k)].index == candidate);
      if (!covered) out.terms[static_cast<std::size_t>(out.size++)] = term;
    }
    if (out.size == 0) return Task<R>::chain_request(model);  // the declared words (or their error)
    return out;
  }
  /// The states, in the order declared.
  const std::vector<MacroState<R>>& states() const noexcept { return states_; }
  /// The transitions, in the order declared (the order they fire in on one message).
  const std::vector<Transition>& transitions() const noexcept { return transitions_; }
  /// The indices of the transitions from state `state` (-1: the start), in declared order: a
  /// message looks only at these.
  const std::vector<int>& transitions_from(int state) const noexcept {
    return by_source_[static_cast<std::size_t>(state + 1)];
  }
  /// The transitions from state `state` (-1: the start) listening for messages of `kind`, as
  /// dispatch reads them, in declared order: [first, second). A table indexed by (state, kind):
  /// a message looks at no transition of another kind.
  std::pair<const CompiledTransition*, const CompiledTransition*> dispatch_from(int state,
                                                                                MessageKind kind) const noexcept {
    const DispatchCell& cell = dispatch_cell(state, kind);
    return {compiled_.data() + cell.begin, compiled_.data() + cell.begin + cell.count};
  }
  /// The same as one cell of the table indexed by (state, kind), with what its first transition
  /// does copied in.
  const DispatchCell& dispatch_cell(int state, MessageKind kind) const noexcept {
    return cells_[cell_index(state, kind)];
  }
  /// Where cell (state, kind) is in dispatch_cells(): a row of `cell_row` cells per source state
  /// (the start first), a power of two, so that the index is a shift and an or.
  static std::size_t cell_index(int state, MessageKind kind) noexcept {
    return static_cast<std::size_t>(state + 1) * cell_row + static_cast<std::size_t>(kind);
  }
  /// The table dispatch_cell() reads (MacroRun keeps a pointer to it).
  const DispatchCell* dispatch_cells() const noexcept { return cells_.data(); }
  /// The compiled transitions the cells index, flat.
  const CompiledTransition* compiled_transitions() const noexcept { return compiled_.data(); }
  /// How many kinds of message there are.
  static constexpr std::size_t message_kinds = static_cast<std::size_t>(MessageKind::user) + 1;
  /// The length of a row of the dispatch table: message_kinds, rounded up to a power of two.
  static constexpr std::size_t cell_row = message_kinds <= 8 ? 8 : 16;
  static_assert(message_kinds <= cell_row, "a row of the dispatch table holds every kind of message");
  /// The index of state `name`, or -1.
  int state_index(std::string_view name) const noexcept {
    for (std::size_t i = 0; i < states_.size(); ++i)
      if (states_[i].name == name) return static_cast<int>(i);
    return -1;
  }
  /// The names guards may use, in the order of the variable table: `t` (s since the machine
  /// started), `holding` (objects held by the machine's hands), `failures` (task-failed messages
  /// from its states so far), the numeric parameters, `<state>_active` (1 while the state runs)
  /// and `<state>_done` (how often it completed) for each state, then the C++ variables. Dashes
  /// in names are written as underscores (`get-ready` is `get_ready_done`).
  const std::vector<std::string>& variable_names() const noexcept { return variable_names_; }
  /// Where each kind of variable sits in that table.
  const GuardLayout& guard_layout() const noexcept { return layout_; }
  /// True when some transition of this machine (not of machines among its states) has a C++
  /// guard: such a machine cannot be written as a matrix file.
  bool has_callable_guard() const noexcept {
    return std::any_of(transitions_.begin(), transitions_.end(),
                       [](const Transition& t) { return t.guard_is_callable(); });
  }
  /// The numeric parameters guards read, by parameter name, in table order.
  const std::vector<std::string>& parameter_variables_of() const noexcept { return parameter_variables_; }
  /// The C++ variables, in table order.
  const std::vector<std::pair<std::string, MacroVariable<R>>>& user_variables_of() const noexcept {
    return user_variables_;
  }

  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override;

  /// The same machine with each state's task looked up again by name (`lookup(name)`, null: keep
  /// the one it has): how the task matrix makes machines use a task that was replaced. The
  /// replacement must take the parameters the machine wires; throws ModelError when it does not.
  std::shared_ptr<const MacroTask<R>> rebound(
      const std::function<std::shared_ptr<const Task<R>>(const std::string&)>& lookup) const {
    auto copy = std::shared_ptr<MacroTask<R>>(new MacroTask<R>(*this));
    for (auto& state : copy->states_) {
      auto replacement = lookup(state.task->name());
      if (!replacement || replacement == state.task) continue;
      for (const auto& wire : state.wires)
        if (!replacement->schema().find(wire.target))
          throw ModelError("macro task '" + this->name() + "', state '" + state.name + "': the new '" +
                           replacement->name() + "' has no parameter '" + wire.target + "', which the machine sets");
      for (const auto& spec : replacement->schema().specs())
        if (!spec.fallback &&
            std::none_of(state.wires.begin(), state.wires.end(), [&](const Wire& w) { return w.target == spec.name; }))
          throw ModelError("macro task '" + this->name() + "', state '" + state.name + "': the new '" +
                           replacement->name() + "' needs parameter '" + spec.name +
                           "', which the machine does not give it");
      state.task = std::move(replacement);
    }
    return copy;
  }

private:
  template <class>
  friend class MacroBuilder;
  MacroTask(std::string name, std::string chains, ParameterSchema schema)
      : Task<R>(std::move(name), TaskClass::macro, std::move(chains), std::move(schema)) {}

  std::vector<MacroState<R>> states_;
  bool declared_chains_ = true;  // false: chain_request() takes its states' requests
  std::vector<Transition> transitions_;
  std::vector<std::vector<int>> by_source_;   // transitions by source state + 1
  std::vector<CompiledTransition> compiled_;  // the same, flat, by (source state + 1, kind) (dispatch_from)
  std::vector<DispatchCell> cells_;           // each (source + 1, kind) span of compiled_, its first entry copied
  // Guard variables: built-in (t, holding, failures), the numeric parameters, the states', the
  // user variables (GuardLayout).
  std::vector<std::string> variable_names_;
  GuardLayout layout_;
  std::vector<std::string> parameter_variables_;  // parameter name for each parameter variable
  std::vector<std::pair<std::string, MacroVariable<R>>> user_variables_;
};

/// A readable C++ builder for macro tasks: the transition table reads like the paper's figures.
template <class R>
class MacroBuilder {
public:
  /// Starts a machine called `name`.
  explicit MacroBuilder(std::string name) : name_(std::move(name)) {}

  /// The machine's chains (space-separated, specific or abstract). By default: every distinct
  /// chain word its states' tasks declare.
  MacroBuilder& chains(std::string chains) {
    chains_ = std::move(chains);
    has_chains_ = true;
    return *this;
  }
  /// A semantic tag of the machine, for queries of the task matrix (`tagged("greeting")`).
  MacroBuilder& tag(std::string word) {
    tags_.push_back(std::move(word));
    return *this;
  }
  /// A parameter of the machine; numeric ones (float, int, bool) can be read by guards.
  MacroBuilder& parameter(std::string name, ParameterType type, std::optional<ParameterValue> fallback = std::nullopt) {
    schema_.add({std::move(name), type, std::move(fallback)});
    return *this;
  }
  /// A guard variable computed in C++ (`double(const MacroView<R>&)`; must not allocate).
  MacroBuilder& variable(std::string name, MacroVariable<R> function) {
    user_variables_.emplace_back(std::move(name), std::move(function));
    return *this;
  }
  /// A precondition of the machine.
  MacroBuilder& require(Condition<R> condition) {
    pre_.push_back(std::move(condition));
    return *this;
  }
  /// An incondition of the machine.
  MacroBuilder& maintain(Condition<R> condition) {
    in_.push_back(std::move(condition));
    return *this;
  }
  /// An effect of the machine: once it completes, `condition` holds (`value` true) or does not.
  MacroBuilder& effect(Condition<R> condition, bool value = true) {
    effects_.push_back({std::move(condition), value});
    return *this;
  }

  /// A state called `name` running `task`. Following wire()/set()/final() calls apply to it.
  MacroBuilder& state(std::string name, std::shared_ptr<const Task<R>> task) {
    if (!task) throw ModelError("macro task '" + name_ + "': state '" + name + "' has no task");
    states_.push_back({std::move(name), std::move(task), {}, false, FinalOutcome::completed, 1.0});
    return *this;
  }
  /// Wires the last state's parameter `target` to the machine's parameter.
  MacroBuilder& wire(std::string target, FromParameter source) {
    last_state("wire").wires.push_back({std::move(target), Wire::Source::parameter, std::move(source.name), {}, {}});
    return *this;
  }
  /// Wires the last state's parameter `target` to an output of a finished state.
  MacroBuilder& wire(std::string target, FromOutput source) {
    last_state("wire").wires.push_back(
        {std::move(target), Wire::Source::output, std::move(source.name), std::move(source.state), {}});
    return *this;
  }
  /// Sets the last state's parameter `target` to a constant.
  MacroBuilder& set(std::string target, ParameterValue value) {
    last_state("set").wires.push_back({std::move(target), Wire::Source::constant, {}, {}, std::move(value)});
    return *this;
  }
  /// Marks the last state final: when it ends, the machine ends. If the state completed, the
  /// machine ends with `outcome`: completed (the default), failed, or recovered (a recovery
  /// path; the run's reason then names the failure it recovered from). A final state that fails
  /// or is stopped fails the machine whatever its outcome.
  MacroBuilder& final(FinalOutcome outcome = FinalOutcome::completed) {
    MacroState<R>& state = last_state("final");
    state.final = true;
    state.outcome = outcome;
    return *this;
  }
  /// The last state's priority (default: its machine's): while it runs, its machine cannot be
  /// preempted by a request of this priority or lower.
  MacroBuilder& state_priority(int priority) {
    last_state("state_priority").priority = priority;
    return *this;
  }
  /// The machine's priority when its request gives none (Task::priority).
  MacroBuilder& priority(int priority) {
    priority_ = priority;
    return *this;
  }
  /// How long the last state may wait to be admitted once a transition executes it (default 1 s):
  /// a precondition that holds only once the robot has settled (a posture's at-rest check). After
  /// that, not starting is a task-failed of the state.
  MacroBuilder& wait(double seconds) {
    if (!(seconds >= 0)) throw ModelError("macro task '" + name_ + "': wait() needs a time of 0 s or more");
    last_state("wait").wait = seconds;
    return *this;
  }

  /// A transition on the machine's start (completes with execute()/terminate()).
  MacroBuilder& on_start() { return on(macro_start_state, messages::task_complete); }
  /// A transition on `message` from state `from` (completes with execute()/terminate()).
  MacroBuilder& on(std::string from, std::string_view message) {
    Transition t;
    t.from = std::move(from);
    t.message = MessagePattern::parse(message);
    t.target.clear();
    transitions_.push_back(std::move(t));
    open_ = true;
    return *this;
  }
  /// The last transition starts `state`.
  MacroBuilder& execute(std::string state) { return act(true, std::move(state)); }
  /// The last transition stops `state` (if it is running).
  MacroBuilder& terminate(std::string state) { return act(false, std::move(state)); }
  /// The last transition fires only when `expression` (muParser) is non-zero. Replaces a guard
  /// set before.
  MacroBuilder& when(std::string expression) {
    Transition& t = last_transition();
    t.guard = std::move(expression);
    t.function.reset();
    return *this;
  }
  /// The last transition fires only when `guard(variables)` is true: a C++ guard, called with a
  /// GuardVariables view of the same variables a string guard reads (`v.done("wave") < 3`,
  /// `v["holding"] == 0`). Called in the tick: it must not allocate, block or do I/O; a throw
  /// counts as a guard that does not hold. Replaces a guard set before. Such a machine cannot be
  /// written as a matrix file (has_callable_guard()).
  template <class F,
            class = std::enable_if_t<std::is_invocable_r_v<bool, const std::decay_t<F>&, const GuardVariables&>>>
  MacroBuilder& when(F&& guard) {
    Transition& t = last_transition();
    auto function = std::make_shared<const GuardFunction>(std::forward<F>(guard));
    if (!*function) throw ModelError("macro task '" + name_ + "': when() was given an empty C++ guard");
    t.function = std::move(function);
    t.guard.clear();
    return *this;
  }

  /// Checks everything and makes the machine. Throws ModelError naming the state, transition or
  /// guard that is wrong and what to do about it.
  std::shared_ptr<const MacroTask<R>> build() const {
    const std::string where = "macro task '" + name_ + "'";
    if (states_.empty()) throw ModelError(where + " has no states");
    if (open_ && transitions_.back().target.empty())
      throw ModelError(where + ": the last transition has no execute() or terminate()");
    std::string chains = chains_;
    if (!has_chains_) {
      std::vector<std::string> words;
      for (const auto& state : states_)
        ChainTable::for_each_word(state.task->chains(),
                                  [&](std::string_view word) { ChainTable::merge_word(words, word); });
      for (const auto& word : words) chains += (chains.empty() ? "" : " ") + word;
    }
    auto task = std::shared_ptr<MacroTask<R>>(new MacroTask<R>(name_, chains, schema_));
    for (const auto& c : pre_) task->require(c);
    for (const auto& c : in_) task->maintain(c);
    for (const auto& e : effects_) task->effect(e.condition, e.value);
    for (const auto& word : tags_) task->tag(word);
    task->priority(priority_);
    task->states_ = states_;
    task->declared_chains_ = has_chains_;
    // Each name's first state, looked up in constant time: a large machine builds in linear time.
    std::unordered_map<std::string_view, int> index(2 * states_.size());
    for (std::size_t i = states_.size(); i-- > 0;) index[states_[i].name] = static_cast<int>(i);
    const auto index_of = [&](const std::string& name) {
      const auto it = index.find(name);
      return it == index.end() ? -1 : it->second;
    };
    bool any_final = false;
    for (std::size_t i = 0; i < states_.size(); ++i) {
      const auto& state = states_[i];
      if (state.name == macro_start_state)
        throw ModelError(where + ": 'start' names the machine's start; call the state otherwise");
      if (index_of(state.name) != static_cast<int>(i))
        throw ModelError(where + ": state '" + state.name + "' is declared twice");
      any_final = any_final || state.final;
      const auto& schema = state.task->schema();
      for (const auto& wire : state.wires) {
        const std::string at = where + ", state '" + state.name + "'";
        if (!schema.find(wire.target))
          throw ModelError(at + ": task '" + state.task->name() + "' has no parameter '" + wire.target + "'");
        if (wire.source == Wire::Source::parameter && !schema_.find(wire.name))
          throw ModelError(at + ": parameter '" + wire.target + "' is wired to '" + wire.name +
                           "', which is not a parameter of the machine (declare it with parameter())");
        if (wire.source == Wire::Source::output && index_of(wire.state) < 0)
          throw ModelError(at + ": parameter '" + wire.target + "' is wired to an output of '" + wire.state +
                           "', which is not a state");
      }
      for (const auto& spec : schema.specs())
        if (!spec.fallback &&
            std::none_of(state.wires.begin(), state.wires.end(), [&](const Wire& w) { return w.target == spec.name; }))
          throw ModelError(where + ", state '" + state.name + "': task '" + state.task->name() + "' needs parameter '" +
                           spec.name + "'; wire it (wire(\"" + spec.name +
                           "\", from_parameter(...)) or from_output(...)) or set() it");
    }
    if (!any_final) throw ModelError(where + " has no final state: mark the state that ends it with final()");
    task->transitions_ = transitions_;
    bool any_start = false;
    for (auto& t : task->transitions_) {
      const std::string at = where + ", transition on " + t.message.text() + " from '" + t.from + "'";
      t.from_index = t.from == macro_start_state ? -1 : index_of(t.from);
      if (t.from != macro_start_state && t.from_index < 0)
        throw ModelError(at + ": there is no state '" + t.from + "'");
      t.target_index = index_of(t.target);
      if (t.target_index < 0)
        throw ModelError(at + ": there is no state '" + t.target + "' to " + (t.execute ? "execute" : "terminate"));
      any_start = any_start || (t.from_index < 0 && t.execute);
    }
    if (!any_start) throw ModelError(where + " never starts a state: add on_start().execute(...)");
    task->by_source_.resize(states_.size() + 1);
    for (std::size_t i = 0; i < task->transitions_.size(); ++i)
      task->by_source_[static_cast<std::size_t>(task->transitions_[i].from_index + 1)].push_back(static_cast<int>(i));
    for (const auto& from : task->by_source_)
      for (std::size_t kind = 0; kind < MacroTask<R>::cell_row; ++kind) {  // the row's padding stays empty
        DispatchCell cell;
        cell.begin = static_cast<std::uint32_t>(task->compiled_.size());
        for (const int i : from) {
          const Transition& t = task->transitions_[static_cast<std::size_t>(i)];
          if (static_cast<std::size_t>(t.message.kind) == kind)
            task->compiled_.push_back({t.message.kind, t.execute, t.has_guard(), t.target_index, i});
        }
        cell.count = static_cast<std::uint32_t>(task->compiled_.size()) - cell.begin;
        if (cell.count > 0) {
          const CompiledTransition& first = task->compiled_[cell.begin];
          cell.target = first.target;
          cell.execute = first.execute;
          cell.plain = !first.guarded && first.kind != MessageKind::user;
        }
        task->cells_.push_back(cell);
      }
    define_variables(*task, where);
    for (const auto& t : task->transitions_)
      if (!t.guard.empty())
        detail::Guard::check(t.guard, task->variable_names_,
                             where + ", transition on " + t.message.text() + " from '" + t.from + "'");
    return task;
  }

private:
  // The guard variables, in GuardLayout's order.
  void define_variables(MacroTask<R>& task, const std::string& where) const {
    task.variable_names_ = {"t", "holding", "failures"};  // GuardLayout::time, ::holding, ::failures
    for (const auto& spec : schema_.specs())
      if (spec.type == ParameterType::floating || spec.type == ParameterType::integer ||
          spec.type == ParameterType::boolean) {
        task.variable_names_.push_back(detail::guard_name(spec.name));
        task.parameter_variables_.push_back(spec.name);
      }
    for (const auto& state : states_) {
      task.variable_names_.push_back(detail::guard_name(state.name) + "_active");
      task.variable_names_.push_back(detail::guard_name(state.name) + "_done");
    }
    for (const auto& [name, function] : user_variables_) {
      if (!function) throw ModelError(where + ": variable '" + name + "' has no function");
      if (detail::guard_name(name) != name)
        throw ModelError(where + ": variable '" + name + "' must be a name of letters, digits and underscores");
      task.variable_names_.push_back(name);
    }
    std::unordered_set<std::string_view> seen(2 * task.variable_names_.size());
    for (const auto& name : task.variable_names_)
      if (!seen.insert(name).second)
        throw ModelError(where + ": guard variable '" + std::string(name) +
                         "' stands for two things (a parameter, a state or a variable): rename one");
    task.user_variables_ = user_variables_;
    task.layout_ = GuardLayout{task.parameter_variables_.size(), states_.size(), user_variables_.size()};
  }
  Transition& last_transition() {
    if (transitions_.empty()) throw ModelError("macro task '" + name_ + "': when() needs a transition before it");
    return transitions_.back();
  }
  MacroState<R>& last_state(const char* what) {
    if (states_.empty()) throw ModelError("macro task '" + name_ + "': " + what + "() needs a state() before it");
    return states_.back();
  }
  MacroBuilder& act(bool execute, std::string state) {
    if (!open_)
      throw ModelError("macro task '" + name_ + "': execute()/terminate() needs on() or on_start() before it");
    transitions_.back().execute = execute;
    transitions_.back().target = std::move(state);
    open_ = false;
    return *this;
  }

  std::string name_;
  std::vector<std::string> tags_;
  std::string chains_;
  bool has_chains_ = false;
  ParameterSchema schema_;
  std::vector<Condition<R>> pre_, in_;
  std::vector<Effect<R>> effects_;
  std::vector<MacroState<R>> states_;
  std::vector<Transition> transitions_;
  std::vector<std::pair<std::string, MacroVariable<R>>> user_variables_;
  bool open_ = false;
  int priority_ = 0;
};

}  // namespace taskmatrix

#include <taskmatrix/mdm/macro_run.hpp>
