#pragma once
/// \file matrix_loader.hpp
/// The loader of one matrix document into one MatrixEdit: it collects the entries of the
/// sections, resolves them in dependency order (building each by its row of the element tables,
/// detail/matrix_elements.hpp), reads the postures and trajectory sets they name once, and puts
/// everything in the edit, or fails at the first error and leaves the edit to be dropped.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/io/detail/matrix_elements.hpp>
#include <taskmatrix/io/detail/matrix_entries.hpp>
#include <taskmatrix/io/detail/matrix_reader.hpp>
#include <taskmatrix/io/detail/word_lists.hpp>
#include <taskmatrix/io/detail/xml_document.hpp>
#include <taskmatrix/io/limits.hpp>
#include <taskmatrix/io/matrix_applicability.hpp>
#include <taskmatrix/io/matrix_context.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/task/plugin.hpp>

#include <pugixml.hpp>

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace taskmatrix::io::detail {

/// The declarative form of an element: name, attributes in order, element children recursively.
inline Definition make_definition(const pugi::xml_node& node) {
  Definition definition;
  definition.element = node.name();
  for (const auto& attribute : node.attributes())
    definition.attributes.emplace_back(attribute.name(), attribute.value());
  for (const auto& child : node.children())
    if (child.type() == pugi::node_element) definition.children.push_back(make_definition(child));
  return definition;
}

/// The loader of one document into one edit. The element builders use its public members.
template <class R>
class MatrixLoader {
public:
  /// The loader of `xml` against `context` into `edit`.
  MatrixLoader(const XmlDocument& xml, const MatrixContext<R>& context, MatrixEdit<R>& edit)
      : reader_(xml),
        context_(context),
        model_(*context.model),
        edit_(edit),
        rules_(reader_, model_, context.missing_parts == MissingParts::keep, entries_) {}
  MatrixLoader(const MatrixLoader&) = delete;
  MatrixLoader& operator=(const MatrixLoader&) = delete;

  /// Reads the whole document into the edit; throws LoadError at the first error.
  void load() {
    collect();
    for (auto& item : entries_.conditions) resolve_condition(item.name, item.node);
    for (auto& item : entries_.tasks) resolve_task(item.name, item.node);
    rules_.settle_unused_conditions();
    commit();
  }

  /// The document's elements and attributes.
  const ElementReader& reader() const noexcept { return reader_; }
  /// The context loaded against.
  const MatrixContext<R>& context() const noexcept { return context_; }
  /// The robot.
  const RobotModel<R>& model() const noexcept { return model_; }
  /// The applicability rules (MissingParts).
  const Applicability<R>& rules() const noexcept { return rules_; }

  /// The condition `name`, defined in this load (resolved now if need be) or in the matrix.
  Condition<R> resolve_condition(const std::string& name, const pugi::xml_node& from) {
    const auto it = entries_.condition_index.find(name);
    if (it == entries_.condition_index.end()) {
      if (const auto* existing = edit_.current().condition(name)) {
        below_conditions_ = std::max(below_conditions_, 1);
        return existing->condition;
      }
      reader_.fail(from, "there is no condition '" + excerpt(name) +
                             "' in this file or in the matrix: define it in <conditions>, or correct the name");
    }
    ConditionItem<R>& item = entries_.conditions[it->second];
    if (item.mark == 2) {
      below_conditions_ = std::max(below_conditions_, item.depth);
      return *item.condition;
    }
    if (item.mark == 1)
      reader_.fail(from, "conditions refer to themselves: " + loop(condition_path_, name) + ": break the cycle");
    check_nesting(static_cast<int>(condition_path_.size()) + 1, condition_path_, name, "conditions combine", from);
    item.mark = 1;
    condition_path_.push_back(name);
    const int outer = std::exchange(below_conditions_, 0);
    try {
      item.condition = build_condition(item);
    } catch (const ModelError& error) {
      reader_.fail(item.node, error.what());
    }
    rules_.settle_condition(it->second);
    condition_path_.pop_back();
    item.depth = below_conditions_ + 1;
    check_nesting(item.depth, condition_path_, name, "conditions combine", item.node);
    below_conditions_ = std::max(outer, item.depth);
    item.mark = 2;
    item.info.origin = reader_.origin(item.node);
    item.info.definition = std::make_shared<const Definition>(make_definition(item.node));
    return *item.condition;
  }

  /// The task `name`, defined in this load (built now if need be) or in the matrix.
  std::shared_ptr<const Task<R>> resolve_task(const std::string& name, const pugi::xml_node& from) {
    const auto it = entries_.task_index.find(name);
    if (it == entries_.task_index.end()) {
      if (const auto* existing = edit_.current().task(name)) {
        below_tasks_ = std::max(below_tasks_, 1);
        return existing->task;
      }
      reader_.fail(from, "there is no task '" + excerpt(name) +
                             "' in this file or in the matrix: define it in <tasks>, or correct the name");
    }
    TaskItem<R>& item = entries_.tasks[it->second];
    if (item.mark == 2) {
      below_tasks_ = std::max(below_tasks_, item.depth);
      return item.task;
    }
    if (item.mark == 1)
      reader_.fail(from, "macro tasks contain themselves: " + loop(task_path_, name) +
                             ": a macro task cannot be a state of itself, directly or through others");
    check_nesting(static_cast<int>(task_path_.size()) + 1, task_path_, name, "macro tasks nest", from);
    item.mark = 1;
    // As written, before the builder reads it (effects_of takes the <effect> children out).
    item.info.definition = std::make_shared<const Definition>(make_definition(item.node));
    task_path_.push_back(name);
    const int outer = std::exchange(below_tasks_, 0);
    try {
      item.task = rules_.settle(item, build_task(item));
    } catch (const ModelError& error) {
      reader_.fail(item.node, error.what());
    }
    task_path_.pop_back();
    item.depth = below_tasks_ + 1;
    check_nesting(item.depth, task_path_, name, "macro tasks nest", item.node);
    below_tasks_ = std::max(outer, item.depth);
    item.mark = 2;
    item.info.origin = reader_.origin(item.node);
    return item.task;
  }

  /// A posture the robot's folder has (read once per load), or, with MissingParts::keep, a
  /// stand-in for one it does not supply (noted in `needs`, decided when the entry is built) or
  /// that is for chains it lacks (a part it lacks, noted in `needs`).
  std::shared_ptr<const Posture<R>> posture(const pugi::xml_node& node, const std::string& file,
                                            std::vector<Reference>& uses, Needs& needs) {
    if (const auto it = postures_.find(file); it != postures_.end()) {
      use(uses, Reference::Kind::posture, file);
      return it->second.first;
    }
    if (const auto* existing = edit_.current().posture(file)) {
      use(uses, Reference::Kind::posture, file);
      return existing->posture;
    }
    const std::string path = confined_path(node, "posture", file, context_.posture_directory);
    try {
      auto loaded =
          std::make_shared<const Posture<R>>(read_posture(model_, path, context_.file_limits, file_confinement()));
      postures_.emplace(file, std::make_pair(loaded, path));
      use(uses, Reference::Kind::posture, file);
      return loaded;
    } catch (const ConfinementError&) {
      reader_.fail(node, outside_files("posture", file));
    } catch (const LoadError& error) {
      const std::string message = "posture '" + file + "' cannot be read (" + error.what() +
                                  "): correct the name, or add the file to " + context_.posture_directory;
      if (!rules_.excusable(node, path, "posture", file, "postures in " + context_.posture_directory, message, needs))
        reader_.fail(node, message);
      return stand_in_posture(file);
    }
  }

  /// A trajectory set the robot's folder has, like posture() (a stand-in is empty).
  std::shared_ptr<const TrajectorySet<R>> motion(const pugi::xml_node& node, const std::string& file,
                                                 std::vector<Reference>& uses, Needs& needs) {
    if (const auto it = motions_.find(file); it != motions_.end()) {
      use(uses, Reference::Kind::motion, file);
      return it->second.first;
    }
    if (const auto* existing = edit_.current().motion(file)) {
      use(uses, Reference::Kind::motion, file);
      return existing->motion;
    }
    const std::string path = confined_path(node, "trajectory set", file, context_.motion_directory);
    try {
      auto loaded = std::make_shared<const TrajectorySet<R>>(
          read_trajectory_set(model_, path, context_.file_limits, file_confinement()));
      motions_.emplace(file, std::make_pair(loaded, path));
      use(uses, Reference::Kind::motion, file);
      return loaded;
    } catch (const ConfinementError&) {
      reader_.fail(node, outside_files("trajectory set", file));
    } catch (const LoadError& error) {
      const std::string message = "trajectory set '" + file + "' cannot be read (" + error.what() +
                                  "): correct the name, or add the file to " + context_.motion_directory;
      if (!rules_.excusable(node, path, "trajectory set", file, "motions in " + context_.motion_directory, message,
                            needs))
        reader_.fail(node, message);
      return std::make_shared<const TrajectorySet<R>>();
    }
  }

  /// The posture named by `posture`, restricted to `posture-chains` when given.
  Posture<R> target_posture(const pugi::xml_node& node, std::vector<Reference>& uses, Needs& needs) {
    const std::string file = reader_.required(node, "posture", "the posture file (posture=\"wave-posture.xml\")");
    const auto part = reader_.optional(node, "posture-chains");
    if (part && rules_.note_lacking(*part, needs)) return *stand_in_posture(file);  // a part this robot lacks: not read
    const auto read = posture(node, file, uses, needs);
    if (read->chains.empty()) return *read;  // not supplied: decided when the entry is built
    Posture<R> whole = *read;
    if (!part) return whole;
    ChainSet chains;
    try {
      chains = model_.chains.set_of(*part);
    } catch (const ModelError& error) {
      reader_.fail(node, std::string("posture-chains: ") + error.what());
    }
    if (chains.size() == 0 || !whole.chains.contains(chains)) {
      reader_.fail(node, "posture-chains '" + *part + "' are not all chains of posture '" + file + "' (it covers " +
                             model_.chains.names(whole.chains) + "): name chains the posture sets");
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

  /// The tolerances `position-tolerance`, `velocity-tolerance`, `acceleration-tolerance` (positive).
  PostureTolerance tolerance(const pugi::xml_node& node) const {
    PostureTolerance t;
    auto read = [&](const char* name, double& value) {
      value = reader_.number(node, name, value);
      if (!(value > 0)) reader_.fail(node, "attribute '" + std::string(name) + "' must be a positive number");
    };
    read("position-tolerance", t.position);
    read("velocity-tolerance", t.velocity);
    read("acceleration-tolerance", t.acceleration);
    return t;
  }

  /// The plugin file `library`, relative to the matrix file, opened once per load.
  std::shared_ptr<const PluginLibrary> plugin(const pugi::xml_node& node, const std::string& library) {
    std::vector<std::string> folders = context_.plugin_folders;
    folders.push_back(directory_of(reader_.file()));
    const Confinement confinement(std::move(folders));
    const auto resolved = confinement.resolve(directory_of(reader_.file()), library);
    const std::string outside = "plugin library '" + library +
                                "' is outside the folders plugins are loaded from (the matrix file's folder and "
                                "MatrixContext::plugin_folders): name a library inside them, or add its folder to "
                                "plugin_folders";
    if (!resolved) reader_.fail(node, outside);  // before the file is touched
    const std::string path = *resolved;
    if (const auto it = plugins_.find(path); it != plugins_.end()) return it->second;
    std::shared_ptr<const PluginLibrary> opened;
    try {
      opened = PluginLibrary::open(path, confinement);
    } catch (const ConfinementError&) {
      reader_.fail(node, outside);
    } catch (const LoadError& error) {
      std::vector<std::string> known;
      for (const auto& [name, factory] : context_.procedures) {
        (void)factory;
        known.push_back(name);
      }
      reader_.fail(node, "library '" + library + "' is not built in (" +
                             (known.empty() ? std::string("none are registered") : "built in: " + listed(known)) +
                             ") and cannot be loaded as a plugin: " + error.message() + " (" + path + ")");
    }
    plugins_.emplace(path, opened);
    return opened;
  }

private:
  // The folders postures and trajectory sets may be read from: the robot's posture and motion
  // folders, the matrix file's, and MatrixContext::allowed_folders.
  Confinement file_confinement() const {
    std::vector<std::string> folders = context_.allowed_folders;
    folders.push_back(context_.posture_directory);
    folders.push_back(context_.motion_directory);
    folders.push_back(directory_of(reader_.file()));
    return Confinement(std::move(folders));
  }
  // The refusal of a `what` file named `file` outside those folders: the same words whether or
  // not such a file exists, and nothing read from it.
  std::string outside_files(const std::string& what, const std::string& file) const {
    return what + " '" + file +
           "' is outside the folders postures and trajectory sets are read from (the robot's posture and motion "
           "folders, the matrix file's folder and MatrixContext::allowed_folders): name a file inside them, or add "
           "its folder to allowed_folders";
  }
  // The path of `file` in `directory`, refused at `node` before anything is touched when it leaves
  // the allowed folders.
  std::string confined_path(const pugi::xml_node& node, const std::string& what, const std::string& file,
                            const std::string& directory) const {
    const auto path = file_confinement().resolve(directory, file);
    if (!path) reader_.fail(node, outside_files(what, file));
    return *path;
  }

  friend struct MatrixElements<R>;  // the section rows name collect_condition and collect_task

  // The top level: a <task-matrix> root holding the sections, or the sections themselves.
  void collect() {
    const auto top = reader_.elements(reader_.document().document());
    for (const auto& node : top) {
      if (node.name() != MatrixElements<R>::root) {
        collect_section(node);
        continue;
      }
      if (top.size() > 1)
        reader_.fail(node,
                     "a file with a <task-matrix> root has nothing else at the top level: put every section inside it");
      reader_.check_attributes(node, {});
      for (const auto& section : reader_.elements(node)) collect_section(section);
    }
    if (top.empty())
      throw LoadError(
          reader_.file(), 1, "",
          "the file has no elements: write <conditions> and <tasks> sections, or a <task-matrix> holding them");
  }

  void collect_section(const pugi::xml_node& section) {
    const auto& table = MatrixElements<R>::sections();
    const auto* row = find_element(table, section.name());
    if (!row)
      reader_.fail(section, section.name() == MatrixElements<R>::root
                                ? "<task-matrix> must be the root element, once"
                                : "unknown element (allowed here: " + element_names(table) +
                                      ", or a task-matrix root holding them)");
    reader_.check_attributes(section, {row->attributes});
    for (const auto& node : reader_.elements(section)) (this->*row->build)(node);
  }

  void collect_condition(const pugi::xml_node& node) {
    const std::string name =
        new_entry(node, MatrixElements<R>::conditions(), "condition", entries_.conditions, entries_.condition_index,
                  [&](const std::string& n) { return edit_.current().condition(n); });
    entries_.condition_index.emplace(name, entries_.conditions.size());
    entries_.conditions.emplace_back();
    entries_.conditions.back().node = node;
    entries_.conditions.back().name = name;
  }

  void collect_task(const pugi::xml_node& node) {
    const std::string name = new_entry(node, MatrixElements<R>::tasks(), "task", entries_.tasks, entries_.task_index,
                                       [&](const std::string& n) { return edit_.current().task(n); });
    entries_.task_index.emplace(name, entries_.tasks.size());
    entries_.tasks.emplace_back();
    entries_.tasks.back().node = node;
    entries_.tasks.back().name = name;
  }

  // The name of a `what` element (condition, task) of a section: its element must be a row of
  // `table`, its name new to the load (`items`, `index`) and to the matrix (`existing(name)`).
  template <class Table, class Items, class Existing>
  std::string new_entry(const pugi::xml_node& node, const Table& table, const std::string& what, const Items& items,
                        const std::map<std::string, std::size_t>& index, Existing existing) const {
    if (!find_element(table, node.name()))
      reader_.fail(node, "unknown " + what + " element (allowed in <" + what + "s>: " + element_names(table) + ")");
    const std::string name = reader_.name(node, "name", ("the " + what + " a name").c_str());
    if (const auto it = index.find(name); it != index.end())
      reader_.fail(node, what + " '" + name + "' is defined twice (first at line " +
                             std::to_string(reader_.line_of(items[it->second].node)) + "): give this one another name");
    if (const auto* entry = existing(name))
      reader_.fail(node, what + " '" + name + "' is already in the matrix (from " + entry->info.origin.describe() +
                             "): give this one another name, or remove the old one first");
    return name;
  }

  // A condition element, by its row of MatrixElements<R>::conditions().
  Condition<R> build_condition(ConditionItem<R>& item) {
    const auto& row =
        *find_element(MatrixElements<R>::conditions(), item.node.name());  // collect_condition checked the name
    reader_.no_children(item.node);
    reader_.check_attributes(item.node, {row.attributes});
    return row.build(*this, item);
  }

  // A task element, by its row of MatrixElements<R>::tasks(), after what every task says.
  std::shared_ptr<const Task<R>> build_task(TaskItem<R>& item) {
    const pugi::xml_node& node = item.node;
    const auto& row = *find_element(MatrixElements<R>::tasks(), node.name());  // collect_task checked the name
    reader_.check_attributes(node, {MatrixElements<R>::task_attributes, row.attributes});
    item.kind = reader_.optional(node, "kind").value_or(item.name);
    if (item.kind.empty())
      reader_.fail(node, "kind is empty: leave it out (the kind is then the name) or name the kind");
    reader_.check_name(node, "kind", item.kind);
    TaskCommon<R> common;
    common.pre = conditions_of(node, "preconditions", item.info.uses, item.needs);
    common.in = conditions_of(node, "inconditions", item.info.uses, item.needs);
    common.effects = effects_of(node, item.info.uses);
    common.tags = reader_.names(node, "tags");
    common.priority = reader_.priority(node);
    if (const auto chains = reader_.optional(node, "kinematic-chain")) rules_.note_lacking(*chains, item.needs);
    return row.build(*this, item, common);
  }

  // The conditions named by `attribute` (preconditions, inconditions), recorded as used.
  std::vector<Condition<R>> conditions_of(const pugi::xml_node& node, const char* attribute,
                                          std::vector<Reference>& uses, Needs& needs) {
    std::vector<Condition<R>> out;
    const std::string role = std::string_view(attribute) == "preconditions" ? "precondition" : "incondition";
    for (const auto& name : reader_.names(node, attribute)) {
      out.push_back(resolve_condition(name, node));
      use(uses, Reference::Kind::condition, name);
      rules_.note_condition(role, name, out.back(), needs);
    }
    return out;
  }

  // The `<effect condition="NAME" value="true|false"/>` children of a task element, recorded as
  // used, then taken out of the element so that its own builder sees only its own children.
  std::vector<Effect<R>> effects_of(const pugi::xml_node& node, std::vector<Reference>& uses) {
    std::vector<Effect<R>> out;
    pugi::xml_node element = node;  // a handle: the document is this load's own
    for (const pugi::xml_node& child : reader_.elements(node)) {
      if (std::string_view(child.name()) != "effect") continue;
      reader_.check_attributes(child, {"condition value"});
      reader_.no_children(child);
      const std::string name = reader_.name(child, "condition", "the condition it makes true or false");
      const std::string value = reader_.optional(child, "value").value_or("true");
      if (value != "true" && value != "false")
        reader_.fail(child, "value '" + excerpt(value) +
                                "' is neither true nor false: write value=\"false\" for a "
                                "condition the task makes false, or leave it out for one it makes true");
      out.push_back({resolve_condition(name, child), value == "true"});
      use(uses, Reference::Kind::condition, name);
      element.remove_child(child);
    }
    return out;
  }

  // Refuses entry `name` (at `at`, inside the entries of `path`) when it would be `depth` levels
  // deep, more than max_nesting_depth: the resolution recurses once a level.
  void check_nesting(int depth, const std::vector<std::string>& path, const std::string& name, const char* what,
                     const pugi::xml_node& at) const {
    if (depth <= max_nesting_depth) return;
    reader_.fail(at, std::string(what) + " more than " + std::to_string(max_nesting_depth) +
                         " levels deep (the limit) at '" + excerpt(name) + "'" +
                         (path.empty() ? std::string() : ", inside " + listed(path, " -> ")) +
                         ": use fewer levels (see docs/matrix-format.md, Limits)");
  }

  // The cycle through `name` in `path`, written a -> b -> a (at most a handful of names).
  static std::string loop(const std::vector<std::string>& path, const std::string& name) {
    std::vector<std::string> cycle(std::find(path.begin(), path.end(), name), path.end());
    cycle.push_back(name);
    return listed(cycle, " -> ");
  }

  std::shared_ptr<const Posture<R>> stand_in_posture(const std::string& file) const {
    return std::make_shared<const Posture<R>>(Posture<R>{file + " (not supplied)", ChainSet{}, {}, model_.constant(0)});
  }

  // Puts the postures and trajectory sets read, then the conditions and tasks, in the edit.
  void commit() {
    for (const auto& [file, loaded] : postures_)
      edit_.put_posture(file, loaded.first, EntryInfo{Origin{loaded.second, 0}, {}, nullptr});
    for (const auto& [file, loaded] : motions_)
      edit_.put_motion(file, loaded.first, EntryInfo{Origin{loaded.second, 0}, {}, nullptr});
    for (auto& item : entries_.conditions) {
      try {
        edit_.add_condition(*item.condition, item.info);
      } catch (const ModelError& error) {
        reader_.fail(item.node, error.what());
      }
    }
    for (auto& item : entries_.tasks) {
      try {
        edit_.add_task(item.task, item.kind, item.info);
      } catch (const ModelError& error) {
        reader_.fail(item.node, error.what());
      }
    }
  }

  const ElementReader reader_;
  const MatrixContext<R>& context_;
  const RobotModel<R>& model_;
  MatrixEdit<R>& edit_;
  LoadEntries<R> entries_;
  Applicability<R> rules_;
  std::vector<std::string> condition_path_, task_path_;  // the entries being resolved, outermost first
  int below_conditions_ = 0, below_tasks_ = 0;           // the deepest entry the one being resolved uses so far
  std::map<std::string, std::pair<std::shared_ptr<const Posture<R>>, std::string>> postures_;  // new ones: entry, path
  std::map<std::string, std::pair<std::shared_ptr<const TrajectorySet<R>>, std::string>>
      motions_;  // new ones: entry, path
  std::map<std::string, std::shared_ptr<const PluginLibrary>> plugins_;
};

/// Loads `xml` into `matrix` in one edit, against `context`; a ModelError from the edit becomes a
/// LoadError of the file.
template <class R>
void load_matrix_document(TaskMatrix<R>& matrix, const XmlDocument& xml, const MatrixContext<R>& context) {
  if (!context.model || &matrix.snapshot()->model() != context.model)
    throw LoadError(
        xml.file(), 0, "",
        "the context is for another robot model than the matrix's: make the MatrixContext with the matrix's model");
  check_depth(xml);  // the loader recurses into elements (make_definition): refuse a deep document first
  try {
    matrix.edit([&](MatrixEdit<R>& edit) { MatrixLoader<R>(xml, context, edit).load(); });
  } catch (const LoadError&) {
    throw;
  } catch (const ModelError& error) {
    throw LoadError(xml.file(), 0, "", error.what());
  }
}

}  // namespace taskmatrix::io::detail
