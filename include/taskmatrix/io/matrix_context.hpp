#pragma once
/// \file matrix_context.hpp
/// What a matrix file is loaded against (MatrixContext): the robot, the folders of its postures
/// and motions, the skills the built-in tasks use, whether a missing part refuses the load, and
/// the procedural libraries by name (ProceduralFactory, given a ProceduralSpec per element).

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/file_access.hpp>
#include <taskmatrix/io/matrix_applicability.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/matrix/entries.hpp>
#include <taskmatrix/motion/retiming.hpp>
#include <taskmatrix/skill/grasping.hpp>
#include <taskmatrix/skill/motion_planning.hpp>
#include <taskmatrix/task/parameters.hpp>
#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace taskmatrix::io {

template <class R>
struct MatrixContext;

/// What a procedural factory is given to make the task of one `<procedural>` element.
template <class R>
struct ProceduralSpec {
  std::string name;            ///< the element's `name`: the task's name
  std::string library;         ///< the element's `library` (`grasp.so`)
  std::string chains;          ///< `kinematic-chain` as written; empty when absent
  ParameterSchema parameters;  ///< `parameters` as declared; empty when absent
  std::vector<std::pair<std::string, std::string>> procedural_parameters;  ///< `procedural-parameters`, in order
  const MatrixContext<R>* context = nullptr;                               ///< the robot, its skills and folders
  Origin origin;                                                           ///< where the element is
  /// Reads a posture file of the robot by file name (`grasp-posture.xml`), once per load, and
  /// records it as used by the task. Throws LoadError at the element when it cannot be read.
  /// With MissingParts::keep, a file the robot does not supply gives a stand-in with no chains
  /// (`chains.empty()`): make the task anyway; the load then fails on the file unless the task
  /// turns out not applicable on this robot for a part it lacks.
  std::function<std::shared_ptr<const Posture<R>>(const std::string&)> posture;
  /// Reads a trajectory-set file of the robot by file name, like `posture` (a stand-in is empty).
  std::function<std::shared_ptr<const TrajectorySet<R>>(const std::string&)> motion;
  /// Marks the task not applicable on this robot for `reason` (a skill the robot cannot have):
  /// make it anyway, with a stand-in, and the loader keeps it in the matrix refusing to run it.
  std::function<void(const std::string&)> not_applicable;

  /// The robot.
  const RobotModel<R>& model() const noexcept { return *context->model; }
  /// The procedural parameter `key`, or nullptr.
  const std::string* procedural(std::string_view key) const noexcept {
    for (const auto& [k, v] : procedural_parameters)
      if (k == key) return &v;
    return nullptr;
  }
  /// Throws ModelError for a procedural parameter not in `keys`, saying which ones the library takes.
  void allow_procedural(std::initializer_list<const char*> keys) const {
    for (const auto& parameter : procedural_parameters) {
      const std::string& k = parameter.first;  // not a structured binding: C++17 lambdas cannot capture one (clang)
      if (std::none_of(keys.begin(), keys.end(), [&](const char* key) { return k == key; })) {
        std::string list;
        for (const char* key : keys) list += std::string(list.empty() ? "" : ", ") + key;
        throw ModelError("library '" + library + "' has no procedural parameter '" + k + "' (" +
                         (list.empty() ? std::string("it takes none") : "it takes " + list) +
                         "): remove it or correct its name");
      }
    }
  }
};

/// Makes the task of a `<procedural>` element. The task is new: the loader then adds the
/// element's preconditions, inconditions and tags to it, and the matrix owns it. Throws
/// ModelError (or LoadError) when the element does not suit the library; the loader reports it
/// at the element.
template <class R>
using ProceduralFactory = std::function<std::shared_ptr<Task<R>>(const ProceduralSpec<R>&)>;

/// Everything a matrix file is loaded against: the robot, where its postures and motions are, the
/// skills the built-in tasks use, and the procedural libraries known by name.
template <class R>
struct MatrixContext {
  /// The context of `robot` whose files `robot_files` names: its postures and motions from there,
  /// and its collision exclusions for planning::use_standard_skills(context).
  MatrixContext(const RobotModel<R>& robot, RobotResources robot_files)
      : model(&robot),
        posture_directory(robot_files.postures),
        motion_directory(robot_files.motions),
        resources(std::move(robot_files)) {}
  /// The context of `robot` with its postures in `postures` and its motions in `motions` (and no
  /// other file: resources holds only those two).
  MatrixContext(const RobotModel<R>& robot, std::string postures, std::string motions)
      : model(&robot), posture_directory(std::move(postures)), motion_directory(std::move(motions)) {
    resources.postures = posture_directory;
    resources.motions = motion_directory;
  }

  const RobotModel<R>* model;                       ///< the robot (must outlive the tasks loaded)
  std::string posture_directory;                    ///< where `posture="x.xml"` files are
  std::string motion_directory;                     ///< where `trajectory-set="x.xml"` files are
  RobotResources resources;                         ///< the robot's files, as given (exclusions for the skills)
  std::shared_ptr<MotionPlanningSkill<R>> planner;  ///< for postural tasks and reach.so; null: see planner_unavailable
  std::shared_ptr<GraspingSkill<R>>
      grasping;  ///< for grasp.so (and reach.so's `object`); null: see grasping_unavailable
  InverseDynamicsFunction<R> inverse_dynamics;             ///< optional: effort limits in canned tasks' retiming
  std::map<std::string, ProceduralFactory<R>> procedures;  ///< by library name; any other library is a plugin file
  /// Tasks needing a standard part this robot lacks: a load error (refuse), or kept not applicable (keep).
  MissingParts missing_parts = MissingParts::refuse;
  /// Why this robot can have no planner (its collision geometry is meshes, say). With `planner`
  /// null: set, the tasks that need one are kept, not applicable, with this reason; empty, they
  /// are refused at load (a planner left unset is a mistake). try_planner() sets both.
  std::string planner_unavailable;
  /// Why this robot can have no grasping skill; as planner_unavailable, for `grasping`.
  std::string grasping_unavailable;
  /// Other folders postures and trajectory sets may be read from. A file name is taken relative
  /// to posture_directory (motion_directory) and must stay inside one of those two, the matrix
  /// file's folder, or these; anything else (an absolute path, `../` that leaves them, a
  /// symbolic link pointing out) is refused before it is read (docs/matrix-format.md, "Files the
  /// loaders read").
  std::vector<std::string> allowed_folders;
  /// Other folders plugin libraries may be loaded from, besides the matrix file's folder.
  std::vector<std::string> plugin_folders;
  /// The size cap on every file the load reads (the matrix file, postures, trajectory sets).
  FileLimits file_limits;

  /// Sets `planner` to `make()`; when that throws ModelError (a collision model the planner cannot
  /// use), leaves it null and keeps the message in planner_unavailable.
  template <class Make>
  void try_planner(Make&& make) {
    try {
      planner = make();
      planner_unavailable.clear();
    } catch (const ModelError& error) {
      planner = nullptr;
      planner_unavailable = error.what();
    }
  }
  /// Sets `grasping` to `make()`, or leaves it null and keeps why in grasping_unavailable.
  template <class Make>
  void try_grasping(Make&& make) {
    try {
      grasping = make();
      grasping_unavailable.clear();
    } catch (const ModelError& error) {
      grasping = nullptr;
      grasping_unavailable = error.what();
    }
  }
};

}  // namespace taskmatrix::io
