#pragma once
/// \file matrix_applicability.hpp
/// One matrix, several robots (paper VI-D): what a task needing a standard part this robot lacks
/// does to a load (MissingParts), and, with MissingParts::keep, the rules that decide when an
/// entry is kept not applicable and why, and which files the robot does not supply it excuses.
/// docs/matrix-format.md, "One matrix, several robots", states them.

#include <taskmatrix/core/file_access.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/io/detail/matrix_entries.hpp>
#include <taskmatrix/io/detail/matrix_reader.hpp>
#include <taskmatrix/io/detail/word_lists.hpp>
#include <taskmatrix/matrix/not_applicable.hpp>

#include <pugixml.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix::io {

/// What a task needing a standard part this robot lacks (`singlehand` on a robot without hands,
/// `head` on one without a neck) does to the load.
enum class MissingParts {
  refuse,  ///< the load fails, naming the chain (the default, as before)
  keep,    ///< the task is kept, not applicable on this robot, with the reason (one matrix, several robots)
};

namespace detail {

/// The part a standard chain is, in words: `singlehand` is "hand", `lefthand` "left hand".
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

/// The applicability rules over the entries of one load: they note in each entry's Needs what
/// keeps it from applying on this robot, and decide at the end of each entry whether it applies,
/// is kept not applicable (saying why), or fails the load.
template <class R>
class Applicability {
public:
  /// The rules for `model` (`keep`: MissingParts::keep) over `entries`, failing through `reader`.
  Applicability(const ElementReader& reader, const RobotModel<R>& model, bool keep, LoadEntries<R>& entries)
      : reader_(reader), model_(model), keep_(keep), entries_(entries) {}

  /// MissingParts::keep.
  bool keep() const noexcept { return keep_; }

  /// True for a standard chain (or abstract chain) this robot does not have, or has no candidate of.
  /// An optional word (`base?`) is never lacking: a robot without that chain runs the task without it.
  bool lacks(std::string_view word) const {
    return !ChainTable::is_optional(word) && ChainTable::is_standard(word) && !model_.chains.has(word);
  }
  /// True when a word of `chains` is no chain of this robot and no standard one either (a typo).
  bool names_unknown(const std::string& chains) const {
    for (const auto& written : words_of(chains)) {
      const std::string_view word = ChainTable::chain_word(written);
      if (!model_.chains.find(word) && !model_.chains.find_abstract(word) && !ChainTable::is_standard(word))
        return true;
    }
    return false;
  }
  /// With MissingParts::keep, notes each standard part `chains` names that the robot lacks; true when any.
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
  /// Adds `reason` to `reasons`, once.
  static void note(std::vector<std::string>& reasons, const std::string& reason) {
    if (std::find(reasons.begin(), reasons.end(), reason) == reasons.end()) reasons.push_back(reason);
  }
  /// Every reason, in order: parts, skills, states, conditions, then the files not supplied.
  static std::string why_not(const Needs& needs) {
    std::vector<std::string> all = needs.parts;
    all.insert(all.end(), needs.skills.begin(), needs.skills.end());
    all.insert(all.end(), needs.states.begin(), needs.states.end());
    for (const auto& c : needs.conditions) note(all, c.reason);
    for (const auto& u : needs.unsupplied) note(all, u.reason);
    return join_words(all, "; ");
  }

  /// Whether a file that cannot be read (`path`, named `file` at `node`) may wait for the entry's
  /// applicability (MissingParts::keep only): a file that is not there is noted as not supplied;
  /// one that is for standard chains the robot lacks (its `chains` say so) is a part it lacks.
  /// Anything else wrong with a file fails (`message`).
  bool excusable(const pugi::xml_node& node, const std::string& path, const char* what, const std::string& file,
                 const std::string& where, const std::string& message, Needs& needs) const {
    if (!keep_) return false;
    struct stat status {};
    if (::stat(path.c_str(), &status) != 0 && (errno == ENOENT || errno == ENOTDIR)) {  // not there
      needs.unsupplied.push_back({node, message,
                                  std::string("needs ") + what + " '" + file + "', which " + model_.name +
                                      " does not supply (" + where + ")"});
      return true;
    }
    pugi::xml_document document;
    std::string text;
    try {
      text = read_regular_file(path);  // the load read it already: a regular file, confined
    } catch (const LoadError&) {
      return false;
    }
    if (!document.load_buffer(text.data(), text.size())) return false;
    std::vector<std::string> lacking;
    // Every element, parents first, without recursion: a file nested 100,000 deep is only long.
    std::vector<pugi::xml_node> pending{document.document_element()};
    while (!pending.empty()) {
      const pugi::xml_node element = pending.back();
      pending.pop_back();
      for (const char* attribute : {"chains", "chain"})
        for (const auto& word : words_of(element.attribute(attribute).value()))
          if (lacks(word) && std::find(lacking.begin(), lacking.end(), word) == lacking.end()) lacking.push_back(word);
      for (auto child = element.last_child(); child; child = child.previous_sibling())
        if (child.type() == pugi::node_element) pending.push_back(child);
    }
    if (lacking.empty()) return false;
    std::string parts;
    for (const auto& word : lacking) parts += std::string(parts.empty() ? "no " : " and no ") + part_name(word);
    note(needs.parts, std::string("needs ") + what + " '" + file + "', which is for " + join_words(lacking, " and ") +
                          ", and " + model_.name + " has " + parts);
    return true;
  }

  /// The task's chains must exist on this robot; with MissingParts::keep, standard ones it lacks
  /// (or whose abstract chain has no candidate here) are noted as parts it lacks instead.
  void check_chains(const pugi::xml_node& node, const Task<R>& task, Needs& needs) const {
    ChainRequest request;
    try {
      request = dynamic_cast<const NotApplicableTask<R>*>(&task) ? model_.chains.parse(task.chains())
                                                                 : task.chain_request(model_);
    } catch (const ModelError& error) {
      if (note_lacking(task.chains(), needs) || (keep_ && !needs.parts.empty() && !names_unknown(task.chains())))
        return;
      if (task.chains().empty() && !needs.unsupplied.empty())
        reader_.fail(needs.unsupplied.front().node, needs.unsupplied.front().message);
      reader_.fail(
          node, std::string("kinematic-chain: ") + error.what() + ": use chains this robot has (specific or abstract)");
    }
    if (!keep_) return;
    for (int t = 0; t < request.size; ++t) {
      const auto& term = request.terms[static_cast<std::size_t>(t)];
      if (term.abstract && model_.chains.abstract_chains()[term.index].candidates.empty())
        note_lacking(model_.chains.abstract_chains()[term.index].name, needs);
    }
  }

  /// A condition an entry uses, noted in `needs` when it is not applicable (`role`:
  /// "precondition", "incondition", "condition").
  void note_condition(const std::string& role, const std::string& name, const Condition<R>& condition,
                      Needs& needs) const {
    const auto* body = taskmatrix::detail::not_applicable_body(condition);
    if (!body) return;
    ConditionNeed need{role + " '" + name + "' is not applicable: " + body->reason, body->tentative, {}};
    if (const auto it = entries_.condition_index.find(name); it != entries_.condition_index.end())
      need.roots = entries_.conditions[it->second].roots;
    needs.conditions.push_back(std::move(need));
  }

  /// The condition of this load at `index`, as built, made not applicable here when it is: for a
  /// part the robot lacks, a file it does not supply (tentatively), or a condition it combines
  /// that is not applicable.
  void settle_condition(std::size_t index) {
    ConditionItem<R>& item = entries_.conditions[index];
    Needs& needs = item.needs;
    if (!needs.unsupplied.empty() && needs.parts.empty()) item.roots.push_back(index);
    for (const auto& c : needs.conditions)
      for (std::size_t root : c.roots)
        if (std::find(item.roots.begin(), item.roots.end(), root) == item.roots.end()) item.roots.push_back(root);
    if (!needs.parts.empty() || !needs.unsupplied.empty() || !needs.conditions.empty()) {
      const bool tentative = needs.parts.empty() && std::all_of(needs.conditions.begin(), needs.conditions.end(),
                                                                [](const ConditionNeed& c) { return c.tentative; });
      item.condition = Condition<R>(
          std::make_shared<const taskmatrix::detail::NotApplicableCondition<R>>(item.name, why_not(needs), tentative));
    }
  }

  /// A condition of this load whose posture the robot does not supply is kept not applicable,
  /// tentatively: it may be about a part the robot lacks. A task that applies here and uses it
  /// fails the load (settle()); one nothing here uses is kept, saying so.
  void settle_unused_conditions() {
    for (auto& item : entries_.conditions) {
      if (item.needs.unsupplied.empty() || !item.needs.parts.empty() || item.used) continue;
      item.condition = Condition<R>(std::make_shared<const taskmatrix::detail::NotApplicableCondition<R>>(
          item.name,
          why_not(item.needs) + " (no task that applies on " + model_.name + " uses it; one that does will be refused)",
          true));
    }
  }

  /// The task as built, kept as it is when it applies on this robot, else as a NotApplicableTask
  /// saying why. Files the robot does not supply are excused only for a task that needs a part it
  /// lacks; a condition whose file is not supplied fails the load when a task that applies uses it.
  std::shared_ptr<const Task<R>> settle(TaskItem<R>& item, std::shared_ptr<const Task<R>> task) {
    Needs& needs = item.needs;
    for (const auto& c : needs.conditions)
      for (std::size_t root : c.roots) entries_.conditions[root].used = true;
    if (!needs.own())
      for (const auto& c : needs.conditions) refuse_tentative(item, c);
    if (!needs.unsupplied.empty() && needs.parts.empty())
      reader_.fail(needs.unsupplied.front().node, needs.unsupplied.front().message);
    if (!needs.own() && needs.conditions.empty()) return task;
    const std::string reason = why_not(needs);
    if (const auto* placeholder = dynamic_cast<const NotApplicableTask<R>*>(task.get());
        placeholder && !placeholder->inner()) {
      auto out = std::make_shared<NotApplicableTask<R>>(task->name(), task->task_class(), task->chains(),
                                                        task->schema(), reason);
      out->adopt(*task);
      return out;
    }
    return std::make_shared<NotApplicableTask<R>>(std::move(task), reason);
  }

  /// A task that could not be made on this robot, known by what its element says (settle() gives
  /// it its reason).
  static std::shared_ptr<Task<R>> placeholder(const std::string& name, TaskClass task_class, std::string chains,
                                              ParameterSchema schema) {
    return std::make_shared<NotApplicableTask<R>>(name, task_class, std::move(chains), std::move(schema),
                                                  std::string());
  }

private:
  // A task that applies here uses condition `c`: when `c` is tentative (a file not supplied), the
  // load fails, at the file when it is a condition of this load.
  void refuse_tentative(const TaskItem<R>& item, const ConditionNeed& c) const {
    if (!c.tentative) return;
    if (!c.roots.empty()) {
      const ConditionItem<R>& root = entries_.conditions[c.roots.front()];
      const Unsupplied& missing = root.needs.unsupplied.front();
      reader_.fail(missing.node, missing.message + " (task '" + item.name + "', which applies on " + model_.name +
                                     ", uses condition '" + root.name + "')");
    }
    reader_.fail(item.node, c.reason + "; task '" + item.name + "' applies on " + model_.name +
                                " and needs it: supply the file, or remove the condition from the task");
  }

  const ElementReader& reader_;
  const RobotModel<R>& model_;
  const bool keep_;
  LoadEntries<R>& entries_;
};

}  // namespace detail

}  // namespace taskmatrix::io
