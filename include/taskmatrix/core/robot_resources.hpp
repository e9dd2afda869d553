#pragma once
/// \file robot_resources.hpp
/// RobotResources: where one robot's files are (its URDF, chain map, collision exclusions,
/// postures, motions and the folders its `package://` meshes resolve in). It is the one value the
/// loader (io::load_robot_model), the skills (planning::PlanningSkill, collision::GraspSkill,
/// planning::use_standard_skills) and the matrix context (io::MatrixContext) take: no function of
/// the library looks for a robot's files anywhere it was not told. The robots the install ships
/// (humanoid26, dualarm) are folders like any other, named by installed_robot().
/// Core: strings only, no dependency.

#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace taskmatrix {

/// What loading a URDF does with a collision mesh found nowhere (io::UrdfOptions::missing_meshes
/// says it in full): refuse the file (the default), leave that geometry out of collision, or take
/// the link's collision from its visual geometry. Each geometry left out or replaced is a warning.
enum class MissingMesh : std::uint8_t {
  refuse,     ///< a LoadError naming the link, the file and the places searched
  leave_out,  ///< the link is checked without it
  visual,     ///< the link's <visual> geometry stands in for it
};

/// Where one robot's files are. Every path is used as given (relative paths are relative to the
/// working directory); an empty one means the robot has no such file, and whatever needs it says
/// so (a LoadError or ModelError naming the field), never looks elsewhere.
struct RobotResources {
  std::string folder;      ///< the robot's folder, as given (informational: the fields below are what is read)
  std::string urdf;        ///< its URDF; empty: the chain map's `urdf` attribute, relative to the chain map
  std::string chain_map;   ///< its chain map (docs/file-formats.md)
  std::string exclusions;  ///< its self-collision exclusions (`taskmatrix exclusions` writes them); empty: none
  std::string postures;    ///< the folder of its posture files (`posture="x.xml"` in matrix files)
  std::string motions;     ///< the folder of its trajectory sets (`trajectory-set="x.xml"`)
  /// Folders `package://` and relative mesh names are looked for in, after the URDF's own folder.
  std::vector<std::string> package_paths;
  /// What a collision mesh its URDF names and no folder holds does (default: refuse the URDF).
  MissingMesh missing_meshes = MissingMesh::refuse;

  /// The conventional layout of a robot folder `folder` for the robot `name`: `<name>.urdf`,
  /// `<name>.chains.xml`, `<name>.collision.xml`, `postures/` and `motions/` in it. Nothing is
  /// read here; change a field for a file kept elsewhere.
  static RobotResources in_folder(std::string folder, std::string_view name) {
    RobotResources resources;
    std::string base = folder;
    if (!base.empty() && base.back() != '/') base += '/';
    const std::string stem(name);
    resources.urdf = base + stem + ".urdf";
    resources.chain_map = base + stem + ".chains.xml";
    resources.exclusions = base + stem + ".collision.xml";
    resources.postures = base + "postures";
    resources.motions = base + "motions";
    resources.folder = std::move(folder);
    return resources;
  }
};

/// The folder the install keeps its robots in: $TASKMATRIX_ROBOTS_DIR if set, else the folder the
/// TaskMatrix::robots target was configured with (it defines TASKMATRIX_ROBOTS_DIR). Read only by
/// installed_robot() and by callers who ask for it.
inline std::string installed_robots_directory() {
  if (const char* env = std::getenv("TASKMATRIX_ROBOTS_DIR"); env && *env) return env;
#ifdef TASKMATRIX_ROBOTS_DIR
  return TASKMATRIX_ROBOTS_DIR;
#else
  return {};
#endif
}

/// The resources of a robot the install ships (`humanoid26`, `dualarm`): the conventional layout
/// of `<installed_robots_directory()>/<name>`. Empty fields when no robots folder is known
/// (link TaskMatrix::robots or set TASKMATRIX_ROBOTS_DIR): the loader then says so.
inline RobotResources installed_robot(std::string_view name) {
  const std::string root = installed_robots_directory();
  if (root.empty()) {
    RobotResources none;
    none.folder = "(no robots folder: link TaskMatrix::robots or set TASKMATRIX_ROBOTS_DIR) " + std::string(name);
    return none;
  }
  return RobotResources::in_folder(root + "/" + std::string(name), name);
}

}  // namespace taskmatrix
