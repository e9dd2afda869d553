// taskmatrix.Robot: a robot loaded from its files (any URDF and chain map, or a built-in robot's
// installed folder), its joints, chains and limits, forward kinematics of a link and IK for one.
#include "common.hpp"

#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/skill/inverse_kinematics.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <fstream>

namespace taskmatrix::python {

// The robot at its rest posture (postures/rest.xml), other joints at 0 or the limit nearest it.
JointVector<R> rest_position(const Robot& robot) {
  JointVector<R> q = robot.model.constant(0).cwiseMax(robot.model.lower).cwiseMin(robot.model.upper);
  const std::string file = robot.resources.postures + "/rest.xml";
  if (std::ifstream(file).good()) io::read_posture(robot.model, file).apply_to(q);
  return q;
}

namespace {

RobotPtr load(RobotResources resources) {
  auto robot = std::make_shared<Robot>(Robot{resources, io::load_robot_model<R>(resources), {}, false});
  if (resources.exclusions.empty()) {
    robot->allowed = collision::adjacent_link_pairs(robot->model.description);
    robot->adjacent_only = true;
  } else {
    robot->allowed = collision::read_collision_exclusions(robot->model, resources);
  }
  return robot;
}

MissingMesh missing_mesh_choice(const std::string& name) {
  if (name == "refuse") return MissingMesh::refuse;
  if (name == "leave_out") return MissingMesh::leave_out;
  if (name == "visual") return MissingMesh::visual;
  throw ModelError("missing_meshes='" + name + "': write 'refuse' (the default), 'leave_out' or 'visual'");
}

RobotPtr load_robot(const std::string& urdf, const std::string& chains, const std::vector<std::string>& package_path,
                    const std::string& robot_dir, const std::string& exclusions, const std::string& missing_meshes) {
  RobotResources resources;
  resources.urdf = urdf;
  resources.chain_map = chains;
  resources.package_paths = package_path;
  resources.missing_meshes = missing_mesh_choice(missing_meshes);
  resources.exclusions = exclusions;
  std::string folder = robot_dir;
  if (folder.empty()) {
    const auto slash = chains.find_last_of('/');
    folder = slash == std::string::npos ? "." : chains.substr(0, slash);
  }
  resources.folder = folder;
  resources.postures = folder + "/postures";
  resources.motions = folder + "/motions";
  return load(resources);
}

RobotPtr builtin(const std::string& name) {
  if (name != "humanoid26" && name != "dualarm")
    throw ModelError("no built-in robot '" + name +
                     "': the built-in robots are humanoid26 and dualarm (load any other "
                     "with taskmatrix.load_robot(urdf, chains))");
  const RobotResources resources = installed_robot(name);
  if (resources.chain_map.empty())
    throw ModelError(
        "no robots folder is known: set the environment variable TASKMATRIX_ROBOTS_DIR to the folder "
        "holding humanoid26/ and dualarm/");
  return load(resources);
}

int link_index(const Robot& robot, const std::string& link) {
  if (const auto index = robot.model.description.find_link(link)) return *index;
  throw ModelError("robot '" + robot.model.name + "' has no link '" + link + "' (Robot.link_names lists them)");
}

BasePose base_from(const py::object& base) {
  if (base.is_none()) return {};
  const auto v = vector3_from(base, "base (x, y, yaw)");
  return BasePose{v.x(), v.y(), v.z()};
}

// The chains whose joints move `link`.
ChainSet chains_moving(const RobotModel<R>& model, int link) {
  ChainSet set;
  for (ChainId c = 0; c < static_cast<ChainId>(model.chains.size()); ++c)
    for (int joint : model.chains[c].joints)
      if (joint_moves_link(model, joint, link)) {
        set.insert(c);
        break;
      }
  return set;
}

}  // namespace

void bind_robot(py::module_& m) {
  py::class_<ChainInfo>(m, "Chain", "A kinematic chain of the robot (a limb, the head, the base).")
      .def_readonly("name", &ChainInfo::name, "The robot's own name for it.")
      .def_readonly("role", &ChainInfo::role, "The standard name it plays (`rightarm`), empty if none.")
      .def_readonly("joints", &ChainInfo::joints, "Indices into the robot's joint vector.")
      .def_readonly("base", &ChainInfo::base, "True for the planar base, which has no joints.")
      .def_readonly("tip_link", &ChainInfo::tip_link,
                    "The link at the end of the chain (a hand, a foot), may be empty.")
      .def("__repr__", [](const ChainInfo& c) {
        return "<Chain " + c.name + " (" + std::to_string(c.joints.size()) + " joints)>";
      });

  py::class_<IkResult<R>>(m, "IkResult", "The answer of Robot.ik: the best configuration found and how far it is off.")
      .def_property_readonly(
          "position", [](const IkResult<R>& r) { return to_numpy(r.position); },
          "The full joint vector (joints outside the chains unchanged).")
      .def_readonly("converged", &IkResult<R>::converged, "Within both tolerances.")
      .def_readonly("position_error", &IkResult<R>::position_error, "m, at `position`.")
      .def_readonly("angle_error", &IkResult<R>::angle_error, "rad (pose goals).")
      .def_readonly("iterations", &IkResult<R>::iterations, "Iterations used.")
      .def("__bool__", [](const IkResult<R>& r) { return r.converged; });

  py::class_<Robot, std::shared_ptr<Robot>>(m, "Robot",
                                            "A loaded robot: its joints, chains and limits, with forward kinematics "
                                            "and IK. Made by load_robot(), humanoid26() or dualarm().")
      .def_property_readonly(
          "name", [](const Robot& r) { return r.model.name; }, "The robot's name.")
      .def_property_readonly(
          "dof", [](const Robot& r) { return r.model.dof(); }, "Number of joints.")
      .def_property_readonly(
          "joint_names", [](const Robot& r) { return r.model.joint_names; }, "The joints in joint-vector order.")
      .def(
          "joint_index", [](const Robot& r, const std::string& name) { return r.model.joint_index(name); },
          py::arg("name"), "The index of joint `name` in the joint vector (ModelError when there is none).")
      .def_property_readonly(
          "link_names",
          [](const Robot& r) {
            std::vector<std::string> names;
            for (const auto& link : r.model.description.links) names.push_back(link.name);
            return names;
          },
          "The links, parents before children (the root first).")
      .def_property_readonly(
          "chains", [](const Robot& r) { return r.model.chains.chains(); }, "The specific chains (list of Chain).")
      .def(
          "chain", [](const Robot& r, const std::string& name) { return r.model.chains[r.model.chains.at(name)]; },
          py::arg("name"), "The chain called `name` or playing the role `name` (ModelError when there is none).")
      .def_property_readonly(
          "abstract_chains",
          [](const Robot& r) {
            py::dict out;
            for (const auto& a : r.model.chains.abstract_chains()) {
              std::vector<std::string> candidates;
              for (ChainId c : a.candidates) candidates.push_back(r.model.chains[c].name);
              out[py::str(a.name)] = candidates;
            }
            return out;
          },
          "Abstract chains (`singlearm`) and the specific chains that can play them, in order of preference.")
      .def_property_readonly(
          "lower", [](const Robot& r) { return to_numpy(r.model.lower); }, "Position lower limits.")
      .def_property_readonly(
          "upper", [](const Robot& r) { return to_numpy(r.model.upper); }, "Position upper limits.")
      .def_property_readonly(
          "max_velocity", [](const Robot& r) { return to_numpy(r.model.max_velocity); }, "|velocity| limits.")
      .def_property_readonly(
          "max_acceleration", [](const Robot& r) { return to_numpy(r.model.max_acceleration); },
          "|acceleration| limits.")
      .def_property_readonly(
          "max_effort", [](const Robot& r) { return to_numpy(r.model.max_effort); }, "|effort| limits.")
      .def_property_readonly(
          "mimics",
          [](const Robot& r) {
            py::dict out;
            for (const auto& mimic : r.model.mimics)
              out[py::str(r.model.joint_names[static_cast<std::size_t>(mimic.follower)])] = py::make_tuple(
                  r.model.joint_names[static_cast<std::size_t>(mimic.leader)], mimic.multiplier, mimic.offset);
            return out;
          },
          "The URDF's mimic joints: follower -> (leader, multiplier, offset), follower = multiplier * leader + "
          "offset. Followers are set from their leaders everywhere (fk, ik, planning, the commands); they are in "
          "no chain.")
      .def(
          "follow_mimics",
          [](const Robot& r, const py::object& q) {
            auto v = joint_vector(r.model, q, "follow_mimics: q");
            r.model.follow_mimics(v);
            return to_numpy(v);
          },
          py::arg("q"), "A copy of `q` with every mimic joint set from its leader (within its limits).")
      .def_property_readonly(
          "warnings", [](const Robot& r) { return r.model.description.warnings; },
          "What the loader noticed and worked around (a floating root, a mesh read as its hull).")
      .def_property_readonly(
          "mass", [](const Robot& r) { return r.model.description.total_mass(); }, "Total mass of all links, kg.")
      .def_property_readonly(
          "adjacent_only", [](const Robot& r) { return r.adjacent_only; },
          "True when no exclusions file was named: self-collision excludes adjacent links only.")
      .def_property_readonly(
          "folder", [](const Robot& r) { return r.resources.folder; },
          "The robot's folder (postures/ and motions/ are there).")
      .def(
          "rest_position", [](const Robot& r) { return to_numpy(rest_position(r)); },
          "The joint vector of postures/rest.xml (joints it does not set at 0, or the limit nearest 0).")
      .def(
          "posture",
          [](const Robot& r, const std::string& file) {
            JointVector<R> q = rest_position(r);
            io::read_posture(r.model, r.resources.postures + "/" + file).apply_to(q);
            return to_numpy(q);
          },
          py::arg("file"), "The rest position with the posture file `file` (in postures/) applied.")
      .def(
          "fk",
          [](const Robot& r, const std::string& link, const py::object& q, const py::object& base) {
            const int index = link_index(r, link);
            return pose_to_numpy(pose_of_link(r.model, index, joint_vector(r.model, q, "fk: q"), base_from(base)));
          },
          py::arg("link"), py::arg("q"), py::arg("base") = py::none(),
          "The pose (4x4) of `link` in the world at joint positions `q`, the base at (x, y, yaw) (default: the "
          "origin).")
      .def(
          "ik",
          [](const Robot& r, const std::string& link, const py::object& target, const py::object& seed,
             const py::object& chains, const py::object& point, double time_budget, unsigned seed_number) {
            const int index = link_index(r, link);
            const auto target_array = py::array::ensure(target);
            IkGoal goal;
            goal.link = index;
            if (!point.is_none()) goal.point = vector3_from(point, "ik: point");
            if (target_array && target_array.ndim() == 2) {
              const Eigen::Isometry3d pose = pose_from(target, "ik: target");
              goal.kind = IkGoalKind::pose;
              goal.position = pose.translation();
              goal.orientation = pose.linear();
            } else {
              goal.position = vector3_from(target, "ik: target");
            }
            const ChainSet set =
                chains.is_none() ? chains_moving(r.model, index) : r.model.chains.set_of(chains.cast<std::string>());
            if (set.empty()) throw ModelError("ik: no chain of robot '" + r.model.name + "' moves link '" + link + "'");
            InverseKinematics<R> solver(r.model, set);
            IkOptions options;
            options.time_budget = time_budget;
            options.seed = seed_number;
            const JointVector<R> start = seed.is_none() ? rest_position(r) : joint_vector(r.model, seed, "ik: seed");
            py::gil_scoped_release release;
            return solver.solve(goal, start, BasePose{}, options);
          },
          py::arg("link"), py::arg("target"), py::arg("seed") = py::none(), py::arg("chains") = py::none(),
          py::arg("point") = py::none(), py::arg("time_budget") = 0.05, py::arg("random_seed") = 1u,
          "Joint positions putting `point` (link frame, default its origin) of `link` at `target`: a position (3,) "
          "or a pose (4x4, orientation too). Moves the joints of `chains` (space-separated names; default: every "
          "chain whose joints move the link), from `seed` (default: the rest position); restarts from random "
          "configurations (seeded by random_seed) until time_budget seconds pass. The base stays at the origin.")
      .def("__repr__", [](const Robot& r) {
        return "<Robot " + r.model.name + ": " + std::to_string(r.model.dof()) + " joints, " +
               std::to_string(r.model.chains.size()) + " chains>";
      });

  m.def("load_robot", &load_robot, py::arg("urdf"), py::arg("chains"),
        py::arg("package_path") = std::vector<std::string>{}, py::arg("robot_dir") = std::string(),
        py::arg("exclusions") = std::string(), py::arg("missing_meshes") = std::string("refuse"),
        "Loads any robot from its URDF, as published, and its chain map (docs/file-formats.md): `package://` meshes "
        "are looked for in the package_path folders (and ROS_PACKAGE_PATH); a collision mesh found nowhere is "
        "refused ('refuse'), left out of collision ('leave_out') or replaced by its link's visual geometry "
        "('visual'), each in Robot.warnings; its postures and motions are in "
        "robot_dir/postures and robot_dir/motions (default: the chain map's folder); `exclusions` names its "
        "self-collision exclusions (`taskmatrix exclusions` writes them; default: adjacent links only). Raises "
        "LoadError saying where a file is wrong.");
  m.def(
      "humanoid26", [] { return builtin("humanoid26"); },
      "The project's 26-joint humanoid, from the installed robots folder (TASKMATRIX_ROBOTS_DIR).");
  m.def(
      "dualarm", [] { return builtin("dualarm"); },
      "The project's dual-arm robot on a mobile base, from the installed robots folder.");
  m.def("builtin_robot", &builtin, py::arg("name"), "A built-in robot by name: humanoid26 or dualarm.");
  m.def("robots_directory", &installed_robots_directory,
        "The installed robots folder (the built-in robots and demos.matrix.xml), or empty when none is known.");
}

}  // namespace taskmatrix::python
