#pragma once
/// \file matrix_file.hpp
/// Reads and writes task matrix files (paper Figure 2): conditions, task programs and macro tasks
/// described in XML, robot-independent, loaded into a TaskMatrix<R> in one edit (all or nothing)
/// and written back from the definitions kept with each entry. The format is documented in
/// docs/matrix-format.md.
///
///     io::MatrixContext<R> context(model, resources);  // the robot's files: RobotResources
///     context.planner = planner;        // std::shared_ptr<MotionPlanningSkill<R>>
///     context.grasping = grasping;      // std::shared_ptr<GraspingSkill<R>>
///     io::add_builtin_procedures(context);  // reach.so, grasp.so, release.so, facing.so
///     TaskMatrix<R> matrix(model);
///     io::load_matrix(matrix, "robots/paper-figure2.matrix.xml", context);
///     io::save_matrix_file(*matrix.snapshot(), "out.matrix.xml");
///
/// The skills are abstract (skill/motion_planning.hpp, skill/grasping.hpp): this header needs
/// TaskMatrix::io and TaskMatrix::exec (pugixml, muParser), not FCL or OMPL.
///
/// One matrix, several robots (paper VI-D): with `context.missing_parts = io::MissingParts::keep`,
/// a task that needs a standard part the robot lacks (a hand) is kept, not applicable on this
/// robot, with the reason, instead of failing the load; with `planner_unavailable` (or
/// `grasping_unavailable`) set and no planner, so are the tasks that need one. The rule, and
/// which missing files it excuses, is in docs/matrix-format.md, "One matrix, several robots".
///
/// The pieces: matrix_context.hpp (MatrixContext, ProceduralSpec), builtin_procedures.hpp,
/// matrix_applicability.hpp (MissingParts and its rules), parameter_text.hpp, matrix_writer.hpp
/// (save_matrix), and the loader in detail/: matrix_elements.hpp (the table of elements: name,
/// attributes, builder), matrix_loader.hpp (collection, resolution, files), matrix_conditions.hpp,
/// matrix_tasks.hpp and matrix_macro.hpp (the builders).

#include <taskmatrix/condition/chain_free.hpp>
#include <taskmatrix/condition/composite.hpp>
#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/io/builtin_procedures.hpp>
#include <taskmatrix/io/detail/matrix_loader.hpp>
#include <taskmatrix/io/detail/xml_document.hpp>
#include <taskmatrix/io/matrix_applicability.hpp>
#include <taskmatrix/io/matrix_context.hpp>
#include <taskmatrix/io/matrix_writer.hpp>
#include <taskmatrix/io/parameter_text.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/motion/retiming.hpp>
#include <taskmatrix/skill/grasping.hpp>
#include <taskmatrix/skill/motion_planning.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/facing.hpp>
#include <taskmatrix/task/grasp_release.hpp>
#include <taskmatrix/task/plugin.hpp>
#include <taskmatrix/task/postural.hpp>
#include <taskmatrix/task/reach.hpp>

#include <pugixml.hpp>

#include <string>

namespace taskmatrix::io {

/// Loads the matrix file `path` into `matrix` in one edit: every condition and task it defines is
/// added, with the postures and trajectory sets they name, or, when anything is wrong, nothing is
/// and a LoadError says file, line, element and what to do. Names must be new to the matrix;
/// references may name entries already in it.
template <class R>
void load_matrix(TaskMatrix<R>& matrix, const std::string& path, const MatrixContext<R>& context) {
  const detail::XmlDocument xml(path, context.file_limits);
  detail::load_matrix_document(matrix, xml, context);
}

/// Loads matrix text `text` (a fragment added online) as if it were the file `name`; plugin
/// libraries are found relative to `name`'s folder. All or nothing, like load_matrix().
template <class R>
void load_matrix_string(TaskMatrix<R>& matrix, const std::string& name, const std::string& text,
                        const MatrixContext<R>& context) {
  const detail::XmlDocument xml(name, text);
  detail::load_matrix_document(matrix, xml, context);
}

}  // namespace taskmatrix::io
