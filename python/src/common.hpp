#pragma once
// The Python module's shared declarations (docs/python.md). The module is one instance of the
// library's templates: RuntimeRobot, a robot whose sizes are known when its files load, which
// every robot (the built-in ones included) is loaded as; compile-time sizes buy nothing across the
// Python boundary, where every vector is a numpy array checked against the robot's size. The
// heavy templates are compiled once, in taskmatrix_demo_instances (declared extern by
// instances.hpp, included first).
#include <taskmatrix_demo/instances.hpp>

#include <taskmatrix/collision/allowed_collisions.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/core/robot_resources.hpp>
#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/task/task_class_names.hpp>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

namespace taskmatrix::python {

namespace py = pybind11;
using R = RuntimeRobot;

/// A robot as Python holds it: its files, its model and its self-collision exclusions (the
/// exclusions file it names, or adjacent links only when it names none).
struct Robot {
  RobotResources resources;              ///< its files
  RobotModel<R> model;                   ///< the loaded model
  collision::AllowedCollisions allowed;  ///< its self-collision exclusions
  bool adjacent_only = false;            ///< true when no exclusions file was named
};
using RobotPtr = std::shared_ptr<Robot>;  // const by convention (pybind11 holds it as is)

/// A Python object that may be released on any thread: its reference is dropped with the GIL.
class GilObject {
public:
  /// Holds `object` (taken with the GIL held).
  explicit GilObject(py::object object) : object_(std::move(object)) {}
  GilObject(const GilObject&) = delete;
  GilObject& operator=(const GilObject&) = delete;
  ~GilObject() {
    if (!Py_IsInitialized()) {
      object_.release();  // the interpreter is gone: nothing to give back
      return;
    }
    py::gil_scoped_acquire gil;
    object_ = py::object();
  }
  /// The object (use with the GIL held).
  const py::object& get() const noexcept { return object_; }

private:
  py::object object_;
};

/// The message of the Python exception being handled (`ValueError: bad`), for a C++ exception
/// that the manager contains like any task's failure. Call with the GIL held.
std::string describe_python_error(py::error_already_set& error);

/// The robot at its rest posture (postures/rest.xml), other joints at 0 or the limit nearest it.
JointVector<R> rest_position(const Robot& robot);
/// A joint vector from a Python sequence or numpy array of `model`'s size; ModelError, naming
/// `what` and the sizes, otherwise.
JointVector<R> joint_vector(const RobotModel<R>& model, const py::handle& values, const char* what);
/// A numpy copy of `vector`.
py::array_t<double> to_numpy(const Eigen::VectorXd& vector);
/// A 4x4 homogeneous transform from a numpy array (or nested sequence) of shape (4, 4), or a
/// translation from one of shape (3,); ModelError otherwise.
Eigen::Isometry3d pose_from(const py::handle& value, const char* what);
/// The 4x4 numpy matrix of `pose`.
py::array_t<double> pose_to_numpy(const Eigen::Isometry3d& pose);
/// A 3-vector from a sequence of 3 numbers; ModelError otherwise.
Eigen::Vector3d vector3_from(const py::handle& value, const char* what);

/// A parameter value of `type` from a Python value; ModelError saying what was expected.
ParameterValue parameter_from(ParameterType type, const py::handle& value, const std::string& name);
/// A parameter value from a Python value of any type (for MacroBuilder.set): float, int, bool,
/// str, a 3-vector or a 4x4 pose.
ParameterValue parameter_guess(const py::handle& value, const std::string& name);
/// The Python value of a parameter.
py::object parameter_to_python(const ParameterValue& value);
/// Parameters for `task` from a dict of Python values, each converted by the task's schema;
/// ModelError for a name the task does not take (naming what it takes).
Parameters parameters_for(const Task<R>& task, const py::dict& given);
/// The parameters as a dict.
py::dict parameters_to_dict(const Parameters& parameters);

/// The task behind a Python value: a taskmatrix.TaskHandle, a matrix Entry, or an instance of a
/// subclass of taskmatrix.Task (wrapped: see tasks.cpp). TypeError otherwise.
std::shared_ptr<const Task<R>> task_from(const py::handle& value);
/// The condition behind a Python value: a taskmatrix.Condition. TypeError otherwise.
Condition<R> condition_from(const py::handle& value);

/// The names of the chains in `chains`.
std::vector<std::string> chain_names(const RobotModel<R>& model, ChainSet chains);

/// A task as Python sees it (a matrix entry's task, a macro task, a Python task once wrapped).
struct TaskHandle {
  std::shared_ptr<const Task<R>> task;   ///< the task
  const RobotModel<R>* model = nullptr;  ///< the robot it was loaded for; null: any robot (Python tasks)
  /// What the task refers to and must outlive it (its matrix and robot: a task's skills refer to
  /// the robot's model), kept by whoever keeps the handle, sessions that run it included.
  std::shared_ptr<const void> keep;
};
/// What the task behind `value` must not outlive (see TaskHandle::keep), or null.
std::shared_ptr<const void> keep_of(const py::handle& value);
/// The robot the task behind `value` was loaded for (a TaskHandle's or an Entry's), or null for
/// one that runs on any robot (a Python task).
const RobotModel<R>* model_of(const py::handle& value);
/// Throws ModelError unless the task behind `value` may run on `model` (its postures and motions
/// index that robot's joints: running it on another would read outside them).
void check_robot_of(const py::handle& value, const RobotModel<R>& model, const char* where);

void bind_robot(py::module_& m);
void bind_matrix(py::module_& m);
void bind_tasks(py::module_& m);
void bind_session(py::module_& m);

}  // namespace taskmatrix::python
