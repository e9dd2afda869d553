#pragma once
/// \file matrix_macro.hpp
/// The builder of `<macro>` (a row of MatrixElements<R>::tasks()): a Message-Driven Machine read
/// into a MacroBuilder, its children kind by kind (MatrixElements<R>::macro(), ::state()):
/// parameters first (wires name them), then the states' names (wires and transitions name any
/// state), the states, and the transitions. A machine whose states are not all applicable here
/// is kept, not applicable, by what its element says.

#include <taskmatrix/io/detail/matrix_entries.hpp>
#include <taskmatrix/io/detail/matrix_reader.hpp>
#include <taskmatrix/io/detail/word_lists.hpp>
#include <taskmatrix/io/matrix_applicability.hpp>
#include <taskmatrix/io/parameter_text.hpp>
#include <taskmatrix/matrix/not_applicable.hpp>
#include <taskmatrix/mdm/macro_task.hpp>

#include <pugixml.hpp>

#include <algorithm>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace taskmatrix::io::detail {

/// The element tables of the format (detail/matrix_elements.hpp).
template <class R>
struct MatrixElements;

/// Reads one `<macro>` element into a macro task.
template <class R>
class MacroReader {
public:
  /// The reader of `item`'s element, whose common attributes are `common`.
  MacroReader(MatrixLoader<R>& loader, TaskItem<R>& item, const TaskCommon<R>& common)
      : loader_(loader),
        reader_(loader.reader()),
        item_(item),
        common_(common),
        node_(item.node),
        builder_(item.name) {}

  /// The machine, checked; or, with MissingParts::keep and states not applicable here, a task
  /// kept not applicable.
  std::shared_ptr<const Task<R>> read() {
    if (const auto chains = reader_.optional(node_, "kinematic-chain")) builder_.chains(*chains);
    if (auto declared = reader_.parameters(node_)) schema_ = std::move(*declared);
    children_ = reader_.elements(node_);
    read_all("parameter");
    for (const auto& spec : schema_.specs()) builder_.parameter(spec.name, spec.type, spec.fallback);
    declare_states();
    read_all("state");
    for (const auto& [task_name, names] : inapplicable_states_)
      Applicability<R>::note(item_.needs.states, std::string(names.size() == 1 ? "state " : "states ") + listed(names) +
                                                     (names.size() == 1 ? " runs '" : " run '") + task_name +
                                                     "', which is not applicable on " + loader_.model().name);
    read_all("transition");
    for (const auto& c : common_.pre) builder_.require(c);
    for (const auto& c : common_.in) builder_.maintain(c);
    for (const auto& e : common_.effects) builder_.effect(e.condition, e.value);
    return build();
  }

  /// `<parameter>`: a parameter of the machine (name, type, default).
  void read_parameter(const pugi::xml_node& child) {
    check_attributes(child, MatrixElements<R>::macro());
    reader_.no_children(child);
    ParameterSpec spec;
    spec.name = reader_.name(child, "name", "the parameter a name");
    try {
      spec.type = ParameterSchema::parse_type(
          reader_.required(child, "type", "its type (float, int, bool, string, vector, pose, object, person)"));
      if (const auto fallback = reader_.optional(child, "default")) spec.fallback = parse_value(spec.type, *fallback);
      schema_.add(std::move(spec));
    } catch (const ModelError& error) {
      reader_.fail(child, error.what());
    }
  }

  /// `<state>`: a state running a task, its parameters set or wired by its children.
  void read_state(const pugi::xml_node& child) {
    const std::string name = reader_.required(child, "name", "the state a name");
    const std::string task_name = reader_.name(child, "task", "the task it runs (task=\"reach\")");
    const auto task = loader_.resolve_task(task_name, child);
    use(item_.info.uses, Reference::Kind::task, task_name);
    builder_.state(name, task);
    const auto* not_applicable = dynamic_cast<const NotApplicableTask<R>*>(task.get());
    if (not_applicable) {
      const auto group = inapplicable_index_.emplace(task_name, inapplicable_states_.size()).first->second;
      if (group == inapplicable_states_.size()) inapplicable_states_.push_back({task_name, {}});
      inapplicable_states_[group].second.push_back(name);
    }
    for (const auto& wire : reader_.elements(child)) read_state_child(wire, task_name, *task, not_applicable);
    const auto is_final = reader_.optional(child, "final");
    if (is_final && *is_final != "true" && *is_final != "false")
      reader_.fail(child, "final must be true or false, not '" + excerpt(*is_final) + "'");
    const auto outcome = reader_.optional(child, "outcome");
    if (outcome && (!is_final || *is_final != "true"))
      reader_.fail(child, "outcome says how a final state ends the machine: add final=\"true\", or drop outcome");
    if (is_final && *is_final == "true") {
      FinalOutcome how = FinalOutcome::completed;
      if (outcome && *outcome == "failed")
        how = FinalOutcome::failed;
      else if (outcome && *outcome == "recovered")
        how = FinalOutcome::recovered;
      else if (outcome && *outcome != "completed")
        reader_.fail(child, "outcome must be completed, failed or recovered, not '" + excerpt(*outcome) + "'");
      builder_.final(how);
    }
    if (child.attribute("priority")) builder_.state_priority(reader_.priority(child));
    if (child.attribute("wait")) {
      const double wait = reader_.number(child, "wait", 1.0);
      if (wait < 0) reader_.fail(child, "wait must be 0 s or more");
      builder_.wait(wait);
    }
  }

  /// `<set>` in a state: the state task's parameter `target` (`spec`) set to a constant.
  void read_set(const pugi::xml_node& wire, const std::string& target, const ParameterSpec& spec) {
    check_attributes(wire, MatrixElements<R>::state());
    const auto value = reader_.optional(wire, "value");
    if (!value) reader_.fail(wire, "missing attribute 'value': give the value to set");
    try {
      const ParameterValue parsed = parse_value(spec.type, *value);
      if (!in_range(spec, parsed))
        reader_.fail(wire, "parameter '" + target + "' is " + number_text(*number_of(parsed)) +
                               ", outside the range the state's task declares for it, " + range_text(spec) +
                               ": give a value in the range");
      builder_.set(target, parsed);
    } catch (const ModelError& error) {
      reader_.fail(wire, "parameter '" + target + "': " + error.what());
    }
  }

  /// `<wire>` in a state: the state task's parameter `target` fed by a machine parameter or by an
  /// output of a state.
  void read_wire(const pugi::xml_node& wire, const std::string& target, const ParameterSpec& spec) {
    check_attributes(wire, MatrixElements<R>::state());
    const auto parameter = reader_.optional(wire, "from-parameter");
    const auto output = reader_.optional(wire, "from-output");
    if (parameter.has_value() == output.has_value())
      reader_.fail(wire, "give exactly one of from-parameter=\"machine-parameter\" and from-output=\"state.output\"");
    if (parameter) {
      if (!schema_.find(*parameter))
        reader_.fail(wire, "'" + excerpt(*parameter) + "' is not a parameter of macro task '" + item_.name +
                               "': declare it with <parameter> or parameters=\"...\"");
      check_default(*schema_.find(*parameter), wire, target, spec);
      builder_.wire(target, from_parameter(*parameter));
      return;
    }
    const auto dot = output->rfind('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == output->size())
      reader_.fail(wire, "from-output must be written state.output (from-output=\"grasp.object\"), not '" +
                             excerpt(*output) + "'");
    const std::string state = output->substr(0, dot);
    if (!is_state(state))
      reader_.fail(wire, "from-output names state '" + excerpt(state) + "', which is not a state of this machine");
    builder_.wire(target, from_output(state, output->substr(dot + 1)));
  }

  /// `<transition>`: on a message from a state (or the start), execute or terminate a state, when
  /// its guard holds.
  void read_transition(const pugi::xml_node& child) {
    check_attributes(child, MatrixElements<R>::macro());
    reader_.no_children(child);
    const std::string from = reader_.name(child, "from", "the state whose message it listens for, or start");
    if (from != macro_start_state && !is_state(from))
      reader_.fail(child,
                   "from: there is no state '" + excerpt(from) + "' (states: " + listed(states_) + "; or start)");
    const auto on = reader_.optional(child, "on");
    if (from != macro_start_state && (!on || on->empty()))
      reader_.fail(child,
                   "missing attribute 'on': give the message it listens for (task-complete, task-failed, "
                   "goal-achieved, planning-started, force-quit or a user message)");
    const auto execute = reader_.optional(child, "execute");
    const auto terminate = reader_.optional(child, "terminate");
    if (execute.has_value() == terminate.has_value())
      reader_.fail(child, "give exactly one of execute=\"state\" and terminate=\"state\"");
    const std::string& target = execute ? *execute : *terminate;
    reader_.check_name(child, execute ? "execute" : "terminate", target);
    if (on && !on->empty()) reader_.check_name(child, "on", *on);
    if (!is_state(target))
      reader_.fail(child, std::string(execute ? "execute" : "terminate") + ": there is no state '" + excerpt(target) +
                              "' (states: " + listed(states_) + ")");
    try {
      builder_.on(from, on.value_or("task-complete"));
    } catch (const ModelError& error) {
      reader_.fail(child, error.what());
    }
    if (execute)
      builder_.execute(*execute);
    else
      builder_.terminate(*terminate);
    if (const auto when = reader_.optional(child, "when")) builder_.when(*when);
  }

private:
  // Refuses attributes of `node` that its row of `table` does not allow.
  template <class Table>
  void check_attributes(const pugi::xml_node& node, const Table& table) const {
    reader_.check_attributes(node, {find_element(table, node.name())->attributes});
  }

  // Reads every child called `element`, in order, by its row of MatrixElements<R>::macro().
  void read_all(std::string_view element) {
    const auto* row = find_element(MatrixElements<R>::macro(), element);
    for (const auto& child : children_)
      if (child.name() == element) (this->*row->build)(child);
  }

  // The names of the states, known before any is read; an element the table does not have is an error.
  void declare_states() {
    const auto& table = MatrixElements<R>::macro();
    state_names_.reserve(children_.size());
    for (const auto& child : children_) {
      const auto* row = find_element(table, child.name());
      if (!row) reader_.fail(child, "unknown element in <macro> (allowed: " + element_names(table) + ")");
      if (row->name != "state") continue;
      check_attributes(child, table);
      const std::string name = reader_.name(child, "name", "the state a name");
      if (name == macro_start_state) reader_.fail(child, "'start' names the machine's start: call the state otherwise");
      if (!state_names_.insert(name).second) reader_.fail(child, "state '" + name + "' is declared twice: rename one");
      states_.push_back(name);
    }
  }

  // The default of machine parameter `parameter`, wired at `wire` to the state task's parameter
  // `target` (`spec`), must be within the range `spec` declares: refused at the <parameter>
  // element that gives it (else at the wire).
  void check_default(const ParameterSpec& parameter, const pugi::xml_node& wire, const std::string& target,
                     const ParameterSpec& spec) const {
    if (!parameter.fallback || in_range(spec, *parameter.fallback)) return;
    pugi::xml_node at = wire;
    for (const auto& child : children_)
      if (std::string_view(child.name()) == "parameter" && child.attribute("name").value() == parameter.name)
        at = child;
    reader_.fail(at, "the default of parameter '" + parameter.name + "', " +
                         number_text(*number_of(*parameter.fallback)) + ", is outside the range " + range_text(spec) +
                         " of parameter '" + target + "' of the state's task, which it is wired to (line " +
                         std::to_string(reader_.line_of(wire)) + "): give a default in the range");
  }

  // Whether `name` is a state of the machine (declare_states() has read them all).
  bool is_state(const std::string& name) const { return state_names_.count(name) > 0; }

  // A child of a state (`set`, `wire`) feeding a parameter of the state's task.
  void read_state_child(const pugi::xml_node& wire, const std::string& task_name, const Task<R>& task,
                        const NotApplicableTask<R>* not_applicable) {
    const auto& table = MatrixElements<R>::state();
    const auto* row = find_element(table, wire.name());
    if (!row) reader_.fail(wire, "unknown element in <state> (allowed: " + element_names(table) + ")");
    reader_.no_children(wire);
    const std::string target = reader_.required(wire, "parameter", "the state task's parameter it feeds");
    const ParameterSpec* spec = task.schema().find(target);
    if (!spec && not_applicable && !not_applicable->inner())
      return;  // a task not made here: its parameters are not all known
    if (!spec) {
      const std::string takes = schema_text(task.schema());
      reader_.fail(wire, "task '" + task_name + "' has no parameter '" + excerpt(target) + "' (it takes " +
                             (takes.empty() ? "none" : takes) + "): correct the name");
    }
    (this->*row->build)(wire, target, *spec);
  }

  // MacroBuilder::build(), tagged and with its chains checked; an error at the child it is about.
  std::shared_ptr<const Task<R>> build() {
    std::shared_ptr<const MacroTask<R>> built;
    for (const auto& tag : common_.tags) builder_.tag(tag);
    builder_.priority(common_.priority);
    try {
      built = builder_.build();
    } catch (const ModelError& error) {
      if (loader_.rules().keep() && item_.needs.own()) return kept_not_applicable();  // states not made here
      reader_.fail(locate(error.what()), error.what());
    }
    loader_.rules().check_chains(node_, *built, item_.needs);
    return built;
  }

  // A machine that cannot be built here (its states are not made on this robot), kept by what
  // its element says: its chains (default: its states' chains), parameters, conditions and tags.
  std::shared_ptr<const Task<R>> kept_not_applicable() {
    std::vector<std::string> chains = words_of(reader_.optional(node_, "kinematic-chain").value_or(""));
    if (chains.empty())
      for (const auto& child : children_)
        if (std::string_view(child.name()) == "state")
          for (const auto& word : words_of(loader_.resolve_task(child.attribute("task").value(), child)->chains()))
            ChainTable::merge_word(chains, word);
    auto task = Applicability<R>::placeholder(item_.name, TaskClass::macro, join_words(chains), schema_);
    for (const auto& c : common_.pre) task->require(c);
    for (const auto& c : common_.in) task->maintain(c);
    for (const auto& tag : common_.tags) task->tag(tag);
    task->priority(common_.priority);
    loader_.rules().check_chains(node_, *task, item_.needs);
    return task;
  }

  // The child an error from MacroBuilder::build() is about: the transition whose guard it quotes,
  // the state it names, else the macro element itself.
  pugi::xml_node locate(const std::string& message) const {
    for (const auto& child : children_)
      if (std::string_view(child.name()) == "transition" && child.attribute("when") &&
          message.find("guard '" + excerpt(child.attribute("when").value()) + "'") != std::string::npos)
        return child;
    for (const auto& child : children_)
      if (std::string_view(child.name()) == "state" &&
          message.find("state '" + std::string(child.attribute("name").value()) + "'") != std::string::npos)
        return child;
    return node_;
  }

  MatrixLoader<R>& loader_;
  const ElementReader& reader_;
  TaskItem<R>& item_;
  const TaskCommon<R>& common_;
  const pugi::xml_node node_;
  MacroBuilder<R> builder_;
  ParameterSchema schema_;  // `parameters` and the <parameter> children
  std::vector<pugi::xml_node> children_;
  std::vector<std::string> states_;                                                    // the states' names, in order
  std::unordered_set<std::string> state_names_;                                        // the same, to look up
  std::vector<std::pair<std::string, std::vector<std::string>>> inapplicable_states_;  // task, its states
  std::unordered_map<std::string, std::size_t> inapplicable_index_;                    // task -> its group
};

/// `<macro>`: a macro task (MacroReader).
template <class R>
std::shared_ptr<const Task<R>> build_macro_task(MatrixLoader<R>& loader, TaskItem<R>& item,
                                                const TaskCommon<R>& common) {
  return MacroReader<R>(loader, item, common).read();
}

}  // namespace taskmatrix::io::detail
