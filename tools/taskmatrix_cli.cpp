// taskmatrix: the Task Selection Interface (paper VI). A command line over the library: query the
// task matrix, show a task and why it cannot start now, run tasks and macro tasks on a simulated
// robot, load or add XML while they run, show the execution log, draw the timeline and machines.
//
//   taskmatrix [--robot humanoid26|dualarm] [--matrix FILE]... [--dynamic] [-c COMMAND]...
//   taskmatrix --urdf ROBOT.urdf --chains CHAINS.xml [--package-path DIR]... [--robot-dir DIR]
//              [--missing-meshes refuse|leave-out|visual] ...
//
// The second form runs every command on a robot loaded at run time (RuntimeRobot) from its URDF,
// as published, and its chain map; its postures and motions are in DIR/postures and DIR/motions
// (default: the chain map's folder), `package://` meshes are looked for in the --package-path
// folders (and ROS_PACKAGE_PATH), a collision mesh found nowhere is refused (or, with
// --missing-meshes, left out or replaced by the link's visual geometry, each said on standard
// error), and self-collision excludes adjacent links only. The matrix is
// loaded in keep mode: a task the robot cannot run is listed as not applicable, with the reason.
//
// With -c, runs those commands and exits (non-zero when one failed). Without, reads commands from
// standard input, one per line (an interactive shell on a terminal, a script otherwise). Type
// `help` for the commands.
#include <taskmatrix_demo/instances.hpp>  // first: the compiled instances (declared extern)

#include <taskmatrix/scenario/table_world.hpp>

#include "robot_commands.hpp"

#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/bvh_mapping_file.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/motion/bvh_player.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/planning/standard_skills.hpp>
#include <taskmatrix/sequence/sequence_planner.hpp>
#include <taskmatrix/sim/dynamic_simulator.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/grasping.hpp>
#include <taskmatrix/task/imitation.hpp>
#include <taskmatrix/task/task_class_names.hpp>
#include <taskmatrix/viz/graphviz.hpp>
#include <taskmatrix/viz/timeline_svg.hpp>

#include <dualarm/dualarm.hpp>
#include <humanoid26/humanoid26.hpp>

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace taskmatrix;

namespace {

const char* const help_text = R"(commands:
  list [kind=K] [tag=T] [on=CHAIN] [param=P] [takes=TYPE] [class=CLASS]   tasks matching all given
  can-start                     the tasks that could be admitted now
  show TASK                     chains (what each stands for here), parameters, conditions, why not now
  run TASK [name=value ...] [priority=N] [preempt] [satisfy]
                                request it and simulate until it ends (see `limit`); anything
                                but completed (failed, recovered, ...) counts as a failed command;
                                priority=N (default: the entry's) and preempt: take its chains
                                from runs of lower priority; satisfy: when its preconditions are
                                false, plan the tasks that make them true and run those first
  plan CONDITION [false]        the tasks that make the condition true (or false) from now, and
  plan TASK [name=value ...]    the plan as a <macro> element; or those that let the task run
  start TASK [name=value ...] [priority=N] [preempt]   request it and return (then `step`)
  step SECONDS                  simulate that long
  stop ID                       force-quit run ID
  status                        what runs and what holds each chain
  load FILE                     load a matrix file into the matrix (while tasks run)
  add XML                       add the XML fragment on the rest of the line
  save FILE                     write the matrix as XML
  log                           the execution log
  timeline FILE.svg             draw the log, a row per chain
  draw MACRO FILE.dot           draw a macro task (and FILE.svg when Graphviz is installed)
  person NAME X Y Z [VX VY]     put a person in the world, walking at (VX, VY) m/s
  object NAME cylinder|box|sphere SIZES... X Y Z    put an object in the world
  table                         the pick-and-place table, cup and vase
  world                         what is in the world
  limit SECONDS                 how long `run` may simulate (default 120)
  retarget CAPTURE.bvh MAPPING.xml [OUT.xml]   motion capture onto the robot through the mapping
                                (docs/motion-capture.md), within its position, velocity and
                                acceleration limits; OUT.xml: saved as a trajectory-set file.
                                Relative names not found here are looked up in the robots folder
  imitate CAPTURE.bvh MAPPING.xml [speed=S] [stall=T] [wait=T]   the imitative mode: the capture
                                played at its frame rate (times S) on a thread of its own, as a
                                live feed, into a run that follows it on the mapped joints; the
                                simulation is paced by the clock while it runs. The run completes
                                when the clip ends, fails when no frame came for T s (stall)
  help, quit)";

// The words of a command line; "quoted words" keep their spaces.
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  bool quoted = false, any = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
      any = true;
      continue;
    }
    if (!quoted && (c == ' ' || c == '\t')) {
      if (any || !word.empty()) words.push_back(word);
      word.clear();
      any = false;
      continue;
    }
    word += c;
  }
  if (any || !word.empty()) words.push_back(word);
  return words;
}

// The nearest known word, for "did you mean".
std::string nearest(const std::string& word, const std::vector<std::string>& known) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diagonal = up;
      }
    }
    return row[b.size()];
  };
  std::string best;
  std::size_t best_distance = 3;
  for (const auto& k : known) {
    const std::size_t d = distance(word, k);
    if (d < best_distance) {
      best = k;
      best_distance = d;
    }
  }
  return best;
}

struct Options {
  std::string robot = "humanoid26";
  std::vector<std::string> matrices;
  std::vector<std::string> commands;
  bool dynamic = false;
  std::string urdf, chains, robot_dir;               // a robot loaded at run time (--urdf, --chains, --robot-dir)
  std::string exclusions;                            // its self-collision exclusions (--exclusions)
  std::vector<std::string> package_paths;            // --package-path
  MissingMesh missing_meshes = MissingMesh::refuse;  // --missing-meshes
};

// Where the robot's postures and motions are, and which self-collision pairs are excluded.
// One session on robot R in simulator S.
template <class R, class Simulator>
class Session {
public:
  Session(const RobotModel<R>& model, Simulator& sim, const Options& options, const RobotResources& folders)
      : model_(model),
        sim_(sim),
        matrix_(model),
        context_(model, folders),
        manager_(model, sim, world_, ManagerOptions{256, 65536}),
        command_(sim.hold()) {
    if (folders.exclusions.empty())  // said on standard error by start_runtime()
      taskmatrix::planning::use_standard_skills(context_, collision::adjacent_link_pairs(model.description));
    else
      taskmatrix::planning::use_standard_skills(context_);
    context_.missing_parts = io::MissingParts::keep;  // a task for a part this robot lacks is kept; `show` says why
    io::add_builtin_procedures(context_);
    for (const auto& file : options.matrices) {
      io::load_matrix(matrix_, file, context_);
      std::cout << "loaded " << file << ": the matrix has " << matrix_.snapshot()->tasks().size() << " tasks (version "
                << matrix_.version() << ")\n";
    }
  }

  // Runs one command line; false when it failed (the reason is printed).
  bool execute(const std::string& line) {
    const auto words = split(line);
    if (words.empty() || words[0].front() == '#') return true;
    try {
      return dispatch(words, line);
    } catch (const std::exception& error) {
      std::cout << "error: " << error.what() << '\n';
      return false;
    }
  }
  bool done() const noexcept { return quit_; }

private:
  bool dispatch(const std::vector<std::string>& w, const std::string& line) {
    const std::string& c = w[0];
    const std::vector<std::string> known{"list",  "can-start", "show", "run",    "start",  "step",
                                         "stop",  "status",    "plan", "load",   "add",    "save",
                                         "log",   "timeline",  "draw", "person", "object", "table",
                                         "world", "limit",     "help", "quit",   "exit",   "retarget"};
    auto need = [&](std::size_t n, const char* usage) {
      if (w.size() < n + 1) throw ModelError(std::string("'") + c + "' needs more: type " + usage);
    };
    if (c == "help") {
      std::cout << help_text << '\n';
      return true;
    }
    if (c == "quit" || c == "exit") {
      quit_ = true;
      return true;
    }
    if (c == "list") return list(w);
    if (c == "can-start") return can_start();
    if (c == "show") {
      need(1, "show TASK");
      return show(w[1]);
    }
    if (c == "run" || c == "start") {
      need(1, (c + " TASK [name=value ...]").c_str());
      return run(w, c == "run");
    }
    if (c == "plan") {
      need(1, "plan CONDITION [false], or plan TASK [name=value ...]");
      return plan(w);
    }
    if (c == "step") {
      need(1, "step SECONDS");
      simulate(number(w[1], "SECONDS"), 0);
      return true;
    }
    if (c == "stop") {
      need(1, "stop ID");
      const auto id = static_cast<TaskId>(number(w[1], "ID"));
      if (!manager_.force_quit(id)) throw ModelError("run " + w[1] + " is not running: type `status` to see what runs");
      simulate(2 * sim_.step_size(), 0);
      std::cout << "run " << id << ": " << status_name(manager_.status(id)) << '\n';
      return true;
    }
    if (c == "status") return status();
    if (c == "load") {
      need(1, "load FILE");
      io::load_matrix(matrix_, w[1], context_);
      std::cout << "loaded " << w[1] << ": " << matrix_.snapshot()->tasks().size() << " tasks (version "
                << matrix_.version() << ")\n";
      return true;
    }
    if (c == "add") {
      need(1, "add <tasks>...</tasks>");
      const std::string xml = line.substr(line.find("add") + 3);
      io::load_matrix_string(matrix_, "command line", xml, context_);
      std::cout << "added: " << matrix_.snapshot()->tasks().size() << " tasks (version " << matrix_.version() << ")\n";
      return true;
    }
    if (c == "save") {
      need(1, "save FILE");
      io::save_matrix_file(*matrix_.snapshot(), w[1]);
      std::cout << "wrote " << w[1] << '\n';
      return true;
    }
    if (c == "log") {
      manager_.log().for_each([&](const LogEntry& e) { write_trace_line(std::cout, e); });
      return true;
    }
    if (c == "timeline") {
      need(1, "timeline FILE.svg");
      write_timeline_svg_file(w[1], manager_.log(), model_.chains);
      std::cout << "wrote " << w[1] << '\n';
      return true;
    }
    if (c == "draw") {
      need(2, "draw MACRO FILE.dot");
      const auto* macro = dynamic_cast<const MacroTask<R>*>(matrix_.snapshot()->at(w[1]).task.get());
      if (!macro)
        throw ModelError("'" + w[1] + "' is not a macro task: type `list class=macro` to see the macro tasks");
      std::ofstream(w[2]) << graphviz(*macro);
      const std::string svg = w[2].size() > 4 && w[2].substr(w[2].size() - 4) == ".dot"
                                  ? w[2].substr(0, w[2].size() - 4) + ".svg"
                                  : w[2] + ".svg";
      std::cout << "wrote " << w[2]
                << (render_graphviz(w[2], svg) ? " and " + svg : std::string(" (install graphviz for the .svg)"))
                << '\n';
      return true;
    }
    if (c == "person") {
      need(4, "person NAME X Y Z [VX VY]");
      Person p{w[1], Eigen::Vector3d(number(w[2], "X"), number(w[3], "Y"), number(w[4], "Z"))};
      world_.people.erase(
          std::remove_if(world_.people.begin(), world_.people.end(), [&](const Person& q) { return q.name == p.name; }),
          world_.people.end());
      world_.people.push_back(p);
      walking_.erase(p.name);
      if (w.size() >= 7) walking_[p.name] = Eigen::Vector2d(number(w[5], "VX"), number(w[6], "VY"));
      return true;
    }
    if (c == "object") return object(w);
    if (c == "imitate") {
      need(2, "imitate CAPTURE.bvh MAPPING.xml [speed=S] [stall=T] [wait=T]");
      return imitate(w);
    }
    if (c == "retarget") {
      need(2, "retarget CAPTURE.bvh MAPPING.xml [OUT.xml]");
      return retarget(w);
    }
    if (c == "table") {
      table();
      return true;
    }
    if (c == "world") {
      for (const auto& o : world_.objects)
        std::cout << "  object " << o.name << " at " << o.pose.translation().transpose() << (o.held_by ? " (held)" : "")
                  << '\n';
      for (const auto& p : world_.people)
        std::cout << "  person " << p.name << " at " << p.position.transpose() << '\n';
      return true;
    }
    if (c == "limit") {
      need(1, "limit SECONDS");
      limit_ = number(w[1], "SECONDS");
      return true;
    }
    const std::string guess = nearest(c, known);
    throw ModelError("unknown command '" + c + "'" + (guess.empty() ? "" : ": did you mean '" + guess + "'?") +
                     " (type help)");
  }

  static double number(const std::string& text, const char* what) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') throw ModelError("'" + text + "' is not a number (" + what + ")");
    return value;
  }

  bool list(const std::vector<std::string>& w) {
    TaskQuery q;
    for (std::size_t i = 1; i < w.size(); ++i) {
      const auto eq = w[i].find('=');
      if (eq == std::string::npos)
        throw ModelError("'" + w[i] +
                         "' is not a filter: write kind=K, tag=T, on=CHAIN, param=P, takes=TYPE or class=CLASS");
      const std::string key = w[i].substr(0, eq), value = w[i].substr(eq + 1);
      if (key == "kind")
        q.of_kind(value);
      else if (key == "tag")
        q.tagged(value);
      else if (key == "on")
        q.on(value);
      else if (key == "param")
        q.with_parameter(value);
      else if (key == "takes")
        q.taking(ParameterSchema::parse_type(value));
      else if (key == "class")
        q.of_class(parse_task_class(value));
      else
        throw ModelError("unknown filter '" + key + "': use kind, tag, on, param, takes or class");
    }
    const auto snapshot = matrix_.snapshot();
    for (const auto* entry : snapshot->select(q)) print_line(*entry);
    std::string others;
    for (const auto* entry : snapshot->select(q.including_inapplicable()))
      if (!entry->applicable) others += (others.empty() ? "" : ", ") + entry->task->name();
    if (!others.empty())
      std::cout << "  (not applicable on " << model_.name << ": " << others << "; `show TASK` says why)\n";
    return true;
  }

  void print_line(const TaskEntry<R>& entry) const {
    const auto& t = *entry.task;
    std::cout << "  " << t.name() << "  [" << task_class_name(t.task_class()) << "]  kind " << entry.kind
              << "  chains '" << t.chains() << "'";
    if (!t.tags().empty()) {
      std::cout << "  tags";
      for (const auto& tag : t.tags()) std::cout << ' ' << tag;
    }
    std::cout << '\n';
  }

  // What the task's chain request stands for on this robot: a specific chain under the robot's
  // own name, an abstract one as its candidates in order of preference (`singlearm=arm_r|arm_l`).
  void print_chains(const Task<R>& t) const {
    ChainRequest request;
    try {
      request = t.chain_request(model_);
    } catch (const ModelError& error) {
      std::cout << "  chains on " << model_.name << ": none (" << error.what() << ")\n";
      return;
    }
    std::cout << "  chains on " << model_.name << ":";
    if (request.size == 0) std::cout << " none";
    for (int i = 0; i < request.size; ++i) {
      const ChainRequest::Term term = request.terms[static_cast<std::size_t>(i)];
      if (!term.abstract) {
        std::cout << ' ' << model_.chains[term.index].name;
        continue;
      }
      const AbstractChain& chain = model_.chains.abstract_chains()[term.index];
      std::cout << ' ' << chain.name << '=';
      if (chain.candidates.empty()) std::cout << "(none on this robot)";
      for (std::size_t c = 0; c < chain.candidates.size(); ++c)
        std::cout << (c > 0 ? "|" : "") << model_.chains[chain.candidates[c]].name;
    }
    if (request.left_out > 0)  // the optional words this robot has no chain for
      ChainTable::for_each_word(t.chains(), [&](std::string_view word) {
        if (ChainTable::is_optional(word) && !model_.chains.has(ChainTable::chain_word(word)))
          std::cout << ' ' << word << "=(none on this robot: left out)";
      });
    std::cout << '\n';
  }

  bool can_start() {
    const auto snapshot = matrix_.snapshot();
    for (const auto& entry : snapshot->tasks())
      if (snapshot->can_start(entry, sim_.state(), world_, manager_.chains_in_use()).can_start) print_line(entry);
    return true;
  }

  bool show(const std::string& name) {
    const auto snapshot = matrix_.snapshot();
    const auto* found = snapshot->task(name);
    const auto& entry = found ? *found : snapshot->at(name);  // at(): the error naming what there is
    const auto& t = *entry.task;
    const auto* kept = dynamic_cast<const NotApplicableTask<R>*>(&t);  // the task as it would be
    const Task<R>& as_declared = kept && kept->inner() ? *kept->inner() : t;
    print_line(entry);
    print_chains(as_declared);
    std::cout << "  defined at " << entry.info.origin.describe() << '\n';
    if (!entry.applicable) std::cout << "  not applicable on " << model_.name << ": " << entry.why_not << '\n';
    std::cout << "  parameters:";
    if (t.schema().specs().empty()) std::cout << " none";
    for (const auto& spec : t.schema().specs())
      std::cout << ' ' << spec.name << '=' << type_name(spec.type) << (spec.fallback ? "" : " (required)");
    std::cout << "\n  preconditions:";
    if (t.preconditions().empty()) std::cout << " none";
    for (const auto& c : t.preconditions()) std::cout << ' ' << c.name();
    std::cout << "\n  inconditions:";
    if (t.inconditions().empty()) std::cout << " none";
    for (const auto& c : t.inconditions()) std::cout << ' ' << c.name();
    std::cout << '\n';
    if (const auto* macro = dynamic_cast<const MacroTask<R>*>(&as_declared)) {
      std::cout << "  states:";
      for (const auto& s : macro->states())
        std::cout << ' ' << s.name << "(" << s.task->name() << ")" << (s.final ? "*" : "");
      std::cout << "\n  transitions: " << macro->transitions().size() << '\n';
    }
    const Startable now = snapshot->can_start(entry, sim_.state(), world_, manager_.chains_in_use());
    std::cout << "  now: " << (now.can_start ? std::string("it can start") : "it cannot start: " + now.reason) << '\n';
    return true;
  }

  // The request options among words `from`.. (`priority=N`, `preempt`); the rest are parameters.
  static RequestOptions request_options(const std::vector<std::string>& w, std::size_t from) {
    RequestOptions options;
    for (std::size_t i = from; i < w.size(); ++i) {
      if (w[i] == "preempt") options.preempt = true;
      if (w[i].rfind("priority=", 0) != 0) continue;
      const std::string value = w[i].substr(9);
      std::size_t used = 0;
      int priority = 0;
      try {
        priority = std::stoi(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (value.empty() || used != value.size())
        throw ModelError("priority must be a whole number (priority=5), not '" + value + "'");
      options.priority = priority;
    }
    return options;
  }

  Parameters parameters(const Task<R>& task, const std::vector<std::string>& w, std::size_t from) const {
    Parameters p;
    for (std::size_t i = from; i < w.size(); ++i) {
      if (w[i] == "preempt" || w[i] == "satisfy" || w[i].rfind("priority=", 0) == 0) continue;  // request options
      const auto eq = w[i].find('=');
      if (eq == std::string::npos)
        throw ModelError("'" + w[i] +
                         "' is not a parameter: write name=value (vectors quoted: target=\"0.4 -0.2 1.0\")");
      const std::string name = w[i].substr(0, eq);
      const ParameterSpec* spec = task.schema().find(name);
      if (!spec) {
        std::string known;
        for (const auto& s : task.schema().specs()) known += " " + s.name + "=" + type_name(s.type);
        throw ModelError("task '" + task.name() + "' has no parameter '" + name +
                         "' (it takes:" + (known.empty() ? " nothing" : known) + ")");
      }
      p.set(name, io::parse_parameter_value(spec->type, w[i].substr(eq + 1)));
    }
    return p;
  }

  // A plan from now to `goal`, printed; throws ModelError saying why when there is none.
  sequence::SequencePlan<R> plan_from_now(const sequence::Goal<R>& goal, const std::string& name) const {
    const ConditionContext<R> now{model_, sim_.state(), world_, manager_.chains_in_use()};
    auto found = sequence::plan(*matrix_.snapshot(), now, goal, name);
    if (!found) throw ModelError("no plan: " + found.reason);
    std::cout << "plan: " << found.describe() << '\n';
    return found;
  }

  // `path`, or, when it is relative and not found from here, the robots folder's file of that name.
  static std::string located(const std::string& path) {
    if (path.empty() || path.front() == '/' || ::access(path.c_str(), F_OK) == 0) return path;
    const std::string shipped = io::robots_directory() + "/" + path;
    return ::access(shipped.c_str(), F_OK) == 0 ? shipped : path;
  }

  // imitate CAPTURE.bvh MAPPING.xml [speed=S] [stall=T] [wait=T]: the capture played into a stream
  // an ImitationTask run follows, the simulation paced by the clock until the run ends.
  bool imitate(const std::vector<std::string>& w) {
    BvhPlayOptions play;
    std::vector<std::string> rest(w.begin(), w.begin() + 3);
    for (std::size_t i = 3; i < w.size(); ++i) {
      if (w[i].rfind("speed=", 0) == 0)
        play.speed = number(w[i].substr(6), "speed");
      else
        rest.push_back(w[i]);
    }
    const BvhMotion clip = io::read_bvh(located(w[1]));
    const BvhMapping<R> mapping = io::read_bvh_mapping(model_, located(w[2]));
    BvhFrameMapper<R> mapper(model_, clip, mapping);
    auto stream = std::make_shared<JointStream>(mapper.joints().size());
    auto task = std::make_shared<ImitationTask<R>>("imitate-" + mapping.name, model_, stream, mapper.joints());
    const Parameters given = parameters(*task, rest, 3);
    const Admission admission = manager_.request(task, given);
    if (!admission) {
      std::cout << "refused: " << admission.reason << '\n';
      return false;
    }
    std::cout << "run " << admission.id << " imitating " << clip.frames() << " frames at " << 1 / clip.frame_time
              << " fps x " << play.speed << '\n';
    BvhPlayer<R> player(clip, std::move(mapper), stream);
    player.start(play);
    simulate(limit_, admission.id, true);
    player.stop();
    const TaskStatus status = manager_.status(admission.id);
    std::cout << "run " << admission.id << " " << status_name(status) << " after " << stream->published() << " frames";
    const std::string why = manager_.reason(admission.id);
    std::cout << (why.empty() ? "" : ": " + why) << '\n';
    return status == TaskStatus::completed;
  }

  // retarget CAPTURE.bvh MAPPING.xml [OUT.xml]: what retarget_bvh made of the capture, saved with OUT.
  bool retarget(const std::vector<std::string>& w) {
    const auto result = io::retarget_bvh_file(model_, located(w[1]), located(w[2]), model_.constant(0));
    const auto& motion = result.motion;
    std::size_t waypoints = 0;
    for (const auto& trajectory : motion.trajectories()) waypoints += trajectory.times().size();
    const std::string chains = model_.chains.names(motion.chains());
    std::ostringstream line;
    line.setf(std::ios::fixed);
    line.precision(2);
    line << "retargeted '" << motion.name() << "' onto " << chains << ": " << waypoints << " way-points over "
         << motion.duration() << " s, " << result.factor << "x the capture's time ("
         << (result.limiting.empty() ? std::string("within every limit as captured") : "limited by " + result.limiting)
         << "), " << result.clamped << " positions clamped";
    if (result.clamped) line << " (at most " << result.worst_excess << " rad past " << result.worst_joint << ")";
    std::cout << line.str() << '\n';
    if (w.size() > 3) {
      io::save_trajectory_set(model_, motion, w[3]);
      std::cout << "wrote " << w[3] << '\n';
    }
    return true;
  }

  bool plan(const std::vector<std::string>& w) {
    const auto snapshot = matrix_.snapshot();
    sequence::Goal<R> goal;
    if (const auto* condition = snapshot->condition(w[1])) {
      if (w.size() > 3 || (w.size() == 3 && w[2] != "false" && w[2] != "true"))
        throw ModelError("type: plan CONDITION [false]");
      goal = sequence::Goal<R>::holds(condition->condition, w.size() < 3 || w[2] == "true");
    } else if (const auto* entry = snapshot->task(w[1])) {
      goal = sequence::Goal<R>::run(entry->task, parameters(*entry->task, w, 2));
    } else {
      throw ModelError("'" + w[1] + "' is neither a condition nor a task of the matrix: type `list` for the tasks");
    }
    const auto found = plan_from_now(goal, "plan-" + w[1]);
    if (found.definition) std::cout << io::definition_xml(*found.definition);
    if (!found.reason.empty()) std::cout << found.reason << '\n';
    return true;
  }

  bool run(const std::vector<std::string>& w, bool wait) {
    const auto snapshot = matrix_.snapshot();
    const auto& entry = snapshot->at(w[1]);
    std::shared_ptr<const Task<R>> task = entry.task;
    Parameters given = parameters(*entry.task, w, 2);
    if (std::find(w.begin() + 2, w.end(), "satisfy") != w.end() &&
        !snapshot->can_start(entry, sim_.state(), world_, manager_.chains_in_use()).can_start) {
      const auto found = plan_from_now(sequence::Goal<R>::run(entry.task, given), "satisfy-" + w[1]);
      task = found.macro;
      given = {};  // the plan sets them on its last state
    }
    const Admission admission = manager_.request(task, given, request_options(w, 2));
    if (!admission) {
      std::cout << "refused: " << admission.reason << '\n';
      return false;
    }
    std::cout << "run " << admission.id << " admitted, granted";
    admission.granted.for_each([&](ChainId id) { std::cout << ' ' << model_.chains[id].name; });
    std::cout << '\n';
    if (!wait) return true;
    simulate(limit_, admission.id);
    const TaskStatus status = manager_.status(admission.id);
    std::cout << "run " << admission.id << " " << status_name(status) << " at " << sim_.time() << " s";
    const std::string why = manager_.reason(admission.id);
    std::cout << (why.empty() ? "" : ": " + why) << '\n';
    return status == TaskStatus::completed;
  }

  // Simulates `seconds` (or until run `until` ends), printing log entries as they come.
  // `paced`: no faster than the clock (for a run fed from another thread in real time).
  void simulate(double seconds, TaskId until, bool paced = false) {
    robot_kinematics_data<R> kinematics(model_);
    const double begin = sim_.time(), end = begin + seconds;
    const auto wall = std::chrono::steady_clock::now();
    while (sim_.time() < end - 1e-9 && !(until != 0 && ended(manager_.status(until)))) {
      if (paced)
        std::this_thread::sleep_until(wall + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                 std::chrono::duration<double>(sim_.time() - begin)));
      for (auto& person : world_.people)
        if (const auto it = walking_.find(person.name); it != walking_.end())
          person.position.template head<2>() += it->second * sim_.step_size();
      manager_.service();
      manager_.tick(sim_.time(), command_);
      sim_.step(command_);
      robot_kinematics<R>::forward(model_, kinematics, sim_.state().position, sim_.state().base);
      carry_held_objects(model_, kinematics, world_);
      for (; printed_ < manager_.log().size(); ++printed_) write_trace_line(std::cout, manager_.log()[printed_]);
    }
    manager_.service();
    for (; printed_ < manager_.log().size(); ++printed_) write_trace_line(std::cout, manager_.log()[printed_]);
  }

  bool status() {
    std::cout << "  t = " << sim_.time() << " s, matrix version " << matrix_.version() << '\n';
    manager_.for_each_running([&](TaskId id, const std::string& name, ChainSet granted, TaskId parent) {
      std::cout << "  run " << id << " " << name << (parent ? " (in run " + std::to_string(parent) + ")" : "")
                << " holds";
      granted.for_each([&](ChainId c) { std::cout << ' ' << model_.chains[c].name; });
      std::cout << '\n';
    });
    for (int c = 0; c < model_.chains.size(); ++c) {
      const TaskId holder = manager_.holder(static_cast<ChainId>(c));
      std::cout << "  " << model_.chains[static_cast<ChainId>(c)].name << ": "
                << (holder ? "run " + std::to_string(holder) : std::string("free")) << '\n';
    }
    return true;
  }

  bool object(const std::vector<std::string>& w) {
    if (w.size() < 3)
      throw ModelError("type: object NAME cylinder RADIUS LENGTH X Y Z (or box SX SY SZ X Y Z, sphere RADIUS X Y Z)");
    const std::string& kind = w[2];
    const std::size_t sizes = kind == "box" ? 3 : kind == "cylinder" ? 2 : kind == "sphere" ? 1 : 0;
    if (sizes == 0) throw ModelError("unknown shape '" + kind + "': use cylinder, box or sphere");
    if (w.size() != 3 + sizes + 3)
      throw ModelError("'" + kind + "' needs " + std::to_string(sizes) + " sizes and X Y Z");
    std::vector<double> v;
    for (std::size_t i = 3; i < w.size(); ++i) v.push_back(number(w[i], "a size or coordinate"));
    const Shape shape = kind == "box"        ? Shape::box(v[0], v[1], v[2])
                        : kind == "cylinder" ? Shape::cylinder(v[0], v[1])
                                             : Shape::sphere(v[0]);
    world_.objects.push_back(
        {w[1], Eigen::Isometry3d(Eigen::Translation3d(v[sizes], v[sizes + 1], v[sizes + 2])), shape, {}});
    return true;
  }

  // The demos' table (include/taskmatrix/scenario/table_world.hpp): by the right shoulder as it is now, 25 cm
  // outboard, a cup on it and a vase behind; raised to where the arm takes the cup when the robot
  // can plan and grasp (table_world_in_reach).
  void table() {
    double raised = 0;
    WorldState table = context_.grasping && context_.planner
                           ? scenario::table_world_in_reach(model_, sim_.state().position, 0.0, *context_.grasping,
                                                            *context_.planner, 0.014, &raised)
                           : scenario::table_world(model_, sim_.state().position, 0.0);
    if (raised > 0) std::cout << "  the table raised " << raised << " m, to where the arm takes the cup\n";
    for (auto& object : table.objects) world_.objects.push_back(std::move(object));
    const Eigen::Vector3d cup = world_.find_object("cup")->pose.translation(), place = scenario::place_for(world_);
    std::cout << "  the cup is at " << cup.transpose() << "; a place 25 cm along the table: \"" << place.x() << ' '
              << place.y() << ' ' << place.z() << "\"\n";
  }

  const RobotModel<R>& model_;
  Simulator& sim_;
  WorldState world_;
  TaskMatrix<R> matrix_;
  io::MatrixContext<R> context_;
  ExecutionManager<R> manager_;
  RobotCommand<R> command_;
  std::map<std::string, Eigen::Vector2d> walking_;
  std::size_t printed_ = 0;
  double limit_ = 120;
  bool quit_ = false;
};

template <class R, class Simulator>
int session(const RobotModel<R>& model, Simulator& sim, const Options& options, const RobotResources& folders) {
  Session<R, Simulator> s(model, sim, options, folders);
  if (!options.commands.empty()) {
    for (const auto& command : options.commands) {
      std::cout << "> " << command << '\n';
      if (!s.execute(command)) return 1;
      if (s.done()) break;
    }
    return 0;
  }
  const bool terminal = isatty(STDIN_FILENO);
  if (terminal) std::cout << "taskmatrix on " << model.name << ": type help for the commands\n";
  int failures = 0;
  std::string line;
  while (!s.done()) {
    if (terminal) std::cout << "taskmatrix> " << std::flush;
    if (!std::getline(std::cin, line)) break;
    if (!terminal) std::cout << "> " << line << '\n';
    failures += s.execute(line) ? 0 : 1;
  }
  return terminal || failures == 0 ? 0 : 1;
}

// Runs the session on `model` from its rest posture (`<postures>/rest.xml`; where there is none,
// every joint at 0 or the limit nearest it), in the simulator the options ask for.
template <class R>
int simulate(const RobotModel<R>& model, const Options& options, const RobotResources& folders) {
  RobotState<R> rest(model);
  rest.position = model.constant(0).cwiseMax(model.lower).cwiseMin(model.upper);
  const std::string rest_file = folders.postures + "/rest.xml";
  if (std::ifstream(rest_file).good())
    io::read_posture(model, rest_file).apply_to(rest.position);
  else
    std::cerr << "taskmatrix: no " << rest_file << ": the robot starts with every joint at 0 (or its nearest limit)\n";
  if (options.dynamic) {
    DynamicSimulator<R> sim(model, 0.002, rest);
    return session(model, sim, options, folders);
  }
  KinematicSimulator<R> sim(model, 0.005, rest);
  return session(model, sim, options, folders);
}

// A built-in robot (--robot), from the installed robots folder.
template <class R>
int start(const Options& options) {
  const RobotResources resources = installed_robot(R::name);
  const RobotModel<R> model = io::load_robot_model<R>(resources);
  return simulate(model, options, resources);
}

// The files of a robot loaded at run time (--urdf, --chains, --package-path, --exclusions,
// --robot-dir: postures/ and motions/ there, default the chain map's folder).
RobotResources runtime_resources(const Options& options) {
  RobotResources resources;
  resources.urdf = options.urdf;
  resources.chain_map = options.chains;
  resources.package_paths = options.package_paths;
  resources.missing_meshes = options.missing_meshes;
  resources.exclusions = options.exclusions;
  std::string folder = options.robot_dir;
  if (folder.empty()) {
    const auto slash = options.chains.find_last_of('/');
    folder = slash == std::string::npos ? "." : options.chains.substr(0, slash);
  }
  resources.folder = folder;
  resources.postures = folder + "/postures";
  resources.motions = folder + "/motions";
  return resources;
}

// A robot loaded at run time (--urdf, --chains): what the loader noticed is said on standard error.
int start_runtime(const Options& options) {
  const RobotResources resources = runtime_resources(options);
  const RobotModel<RuntimeRobot> model = io::load_robot_model<RuntimeRobot>(resources);
  for (const auto& warning : model.description.warnings) std::cerr << "taskmatrix: " << warning << '\n';
  if (resources.exclusions.empty())
    std::cerr << "taskmatrix: no --exclusions file: only adjacent links are excluded from self-collision checks "
                 "(`taskmatrix exclusions` writes a robot's file)\n";
  return simulate(model, options, resources);
}

// Installed (the program in <prefix>/bin, its robots in <prefix>/share/taskmatrix/robots), the
// robots folder is the install's: TASKMATRIX_ROBOTS_DIR is set to it unless the user set it.
void use_installed_robots_folder() {
#ifdef TASKMATRIX_CLI_ROBOTS_FROM_BIN
  if (const char* set = std::getenv("TASKMATRIX_ROBOTS_DIR"); set && *set) return;
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return;
  std::string bin(exe, static_cast<std::size_t>(n));
  bin = bin.substr(0, bin.find_last_of('/'));
  const std::string robots = bin + "/" + TASKMATRIX_CLI_ROBOTS_FROM_BIN;
  if (std::ifstream(robots + "/demos.matrix.xml").good()) ::setenv("TASKMATRIX_ROBOTS_DIR", robots.c_str(), 0);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  use_installed_robots_folder();
  CLI::App app{
      "taskmatrix: query the task matrix and run its tasks on a simulated robot (the Task Selection Interface)"};
  Options options;
  auto* robot = app.add_option("--robot", options.robot, "the robot: humanoid26 or dualarm")
                    ->check(CLI::IsMember({"humanoid26", "dualarm"}));
  auto* urdf = app.add_option("--urdf", options.urdf, "a robot loaded at run time: its URDF, as published")
                   ->check(CLI::ExistingFile)
                   ->excludes(robot);
  auto* chains = app.add_option("--chains", options.chains, "the chain map of the --urdf robot")
                     ->check(CLI::ExistingFile)
                     ->excludes(robot);
  chains->needs(urdf);  // --urdf needs --chains too, but for `init` (checked below)
  app.add_option("--package-path", options.package_paths,
                 "a folder where the --urdf robot's package:// meshes are looked for (repeatable)")
      ->check(CLI::ExistingDirectory)
      ->needs(urdf);
  const std::map<std::string, MissingMesh> missing_mesh_choices{
      {"refuse", MissingMesh::refuse}, {"leave-out", MissingMesh::leave_out}, {"visual", MissingMesh::visual}};
  app.add_option("--missing-meshes", options.missing_meshes,
                 "what a collision mesh of the --urdf robot found nowhere does: refuse the URDF (default), "
                 "leave-out (no collision for it), visual (the link's visual geometry instead); each said on "
                 "standard error")
      ->transform(CLI::CheckedTransformer(missing_mesh_choices))
      ->needs(urdf);
  app.add_option("--robot-dir", options.robot_dir,
                 "the --urdf robot's folder of postures/ and motions/ (default: the chain map's folder)")
      ->check(CLI::ExistingDirectory)
      ->needs(urdf);
  app.add_option("--exclusions", options.exclusions,
                 "the --urdf robot's self-collision exclusions (`taskmatrix exclusions` writes them; default: "
                 "adjacent links only)")
      ->check(CLI::ExistingFile)
      ->needs(urdf);
  app.add_option("-m,--matrix", options.matrices, "a matrix file to load first (repeatable)")->check(CLI::ExistingFile);
  app.add_option("-c,--command", options.commands,
                 "a command to run instead of reading standard input (repeatable; `help` lists them)");
  app.add_flag("--dynamic", options.dynamic, "simulate with Simbody instead of the kinematic simulator");
  // The robot commands: `taskmatrix exclusions ...` and `taskmatrix check ...` (tools/robot_commands.hpp).
  std::string output;
  int samples = 100000;
  std::uint64_t seed = 1;
  auto* exclusions = app.add_subcommand(
      "exclusions",
      "write a robot's self-collision exclusions (the --robot's own file, or -o FILE for a --urdf robot)");
  exclusions->add_option("-o,--output", output, "the exclusions file to write (user pairs in it are kept)");
  exclusions->add_option("--samples", samples, "random configurations sampled (default 100000)")
      ->check(CLI::Range(1, 100000000));
  exclusions->add_option("--seed", seed, "the sampling seed (default 1)");
  auto* check = app.add_subcommand(
      "check", "check a robot before running tasks on it: mirror signs, postures (load, limits, self-collision)");
  exclusions->fallthrough();  // the robot options (--urdf, --chains, ...) may come after the command's name
  check->fallthrough();
  std::string init_output;
  auto* init = app.add_subcommand("init",
                                  "write a first chain map (and rest posture) for a --urdf robot from its "
                                  "joints' names: chains, mirror signs from the axes, the base");
  init->add_option("-o,--output", init_output, "the chain map to write (postures/rest.xml goes beside it)")->required();
  init->fallthrough();
  CLI11_PARSE(app, argc, argv);
  try {
    if (*init) {
      if (options.urdf.empty()) {
        std::cerr << "taskmatrix init: say which URDF: --urdf ROBOT.urdf\n";
        return 2;
      }
      io::UrdfOptions urdf_options;
      urdf_options.mesh_folders = options.package_paths;
      urdf_options.missing_meshes = options.missing_meshes;
      return tools::init_robot(options.urdf, urdf_options, init_output);
    }
    if (!options.urdf.empty() && options.chains.empty()) {
      std::cerr << "taskmatrix: --urdf needs --chains (write one with `taskmatrix init --urdf ... -o ...`)\n";
      return 2;
    }
    if (*exclusions || *check) {
      RobotResources resources = options.urdf.empty() ? installed_robot(options.robot) : runtime_resources(options);
      const auto model = io::load_robot_model<RuntimeRobot>(resources);
      for (const auto& warning : model.description.warnings) std::cerr << "taskmatrix: " << warning << '\n';
      if (*check) return tools::check_robot(model, resources) == 0 ? 0 : 1;
      if (output.empty()) output = options.urdf.empty() ? resources.exclusions : "";
      if (output.empty()) {
        std::cerr << "taskmatrix exclusions: say where to write them: -o " << model.name << ".collision.xml\n";
        return 2;
      }
      tools::write_exclusions(model, output, samples, seed);
      return 0;
    }
    if (!options.urdf.empty()) return start_runtime(options);
    return options.robot == "dualarm" ? start<robots::DualArm>(options) : start<robots::Humanoid26>(options);
  } catch (const std::exception& error) {
    std::cerr << "taskmatrix: " << error.what() << '\n';
    return 1;
  }
}
