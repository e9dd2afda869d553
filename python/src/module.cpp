// The taskmatrix Python module (docs/python.md): its exceptions and the conversions every part
// uses; the parts are bound in robot.cpp, matrix.cpp, tasks.cpp and session.cpp.
#include "common.hpp"

#include <taskmatrix/io/parameter_text.hpp>

#include <cmath>

namespace taskmatrix::python {

std::string describe_python_error(py::error_already_set& error) {
  std::string text = error.what();  // "ValueError: why" with pybind11's formatting
  const auto traceback = text.find("\n\nAt:");
  if (traceback != std::string::npos) text.erase(traceback);
  return text;
}

namespace {
py::array_t<double, py::array::c_style | py::array::forcecast> as_array(const py::handle& value) {
  try {
    return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
    return {};
  }
}
std::string shape_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& array) {
  if (!array) return "not numbers";
  std::string text = "shape (";
  for (py::ssize_t i = 0; i < array.ndim(); ++i) text += (i ? ", " : "") + std::to_string(array.shape(i));
  return text + (array.ndim() == 1 ? ",)" : ")");
}
}  // namespace

JointVector<R> joint_vector(const RobotModel<R>& model, const py::handle& values, const char* what) {
  const auto array = as_array(values);
  if (!array || array.ndim() != 1 || array.shape(0) != model.dof())
    throw ModelError(std::string(what) + ": robot '" + model.name + "' takes " + std::to_string(model.dof()) +
                     " joint values (a 1-D array in joint_names order), not " + shape_of(array));
  JointVector<R> q(model.dof());
  for (int i = 0; i < model.dof(); ++i) q(i) = array.at(i);
  if (!q.allFinite()) throw ModelError(std::string(what) + ": a joint value is NaN or infinite");
  return q;
}

py::array_t<double> to_numpy(const Eigen::VectorXd& vector) {
  py::array_t<double> out(vector.size());
  for (Eigen::Index i = 0; i < vector.size(); ++i) out.mutable_at(i) = vector(i);
  return out;
}

Eigen::Isometry3d pose_from(const py::handle& value, const char* what) {
  const auto array = as_array(value);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (array && array.ndim() == 1 && array.shape(0) == 3) {
    pose.translation() = Eigen::Vector3d(array.at(0), array.at(1), array.at(2));
    return pose;
  }
  if (!array || array.ndim() != 2 || array.shape(0) != 4 || array.shape(1) != 4)
    throw ModelError(std::string(what) + ": a pose is a 4x4 homogeneous transform (or a position of shape (3,)), not " +
                     shape_of(array));
  Eigen::Matrix4d matrix;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) matrix(r, c) = array.at(r, c);
  const Eigen::Matrix3d rotation = matrix.topLeftCorner<3, 3>();
  if (!rotation.allFinite() || !matrix.topRightCorner<3, 1>().allFinite() ||
      (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      std::abs(rotation.determinant() - 1) > 1e-6 || (matrix.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw ModelError(std::string(what) +
                     ": not a rigid transform (the top-left 3x3 must be a rotation, the last row 0 0 0 1)");
  pose.linear() = rotation;
  pose.translation() = matrix.topRightCorner<3, 1>();
  return pose;
}

py::array_t<double> pose_to_numpy(const Eigen::Isometry3d& pose) {
  py::array_t<double> out({4, 4});
  const Eigen::Matrix4d m = pose.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.mutable_at(r, c) = m(r, c);
  return out;
}

Eigen::Vector3d vector3_from(const py::handle& value, const char* what) {
  const auto array = as_array(value);
  if (!array || array.ndim() != 1 || array.shape(0) != 3)
    throw ModelError(std::string(what) + ": a 3-vector (x, y, z) is wanted, not " + shape_of(array));
  const Eigen::Vector3d v(array.at(0), array.at(1), array.at(2));
  if (!v.allFinite()) throw ModelError(std::string(what) + ": the vector has a NaN or infinite component");
  return v;
}

ParameterValue parameter_from(ParameterType type, const py::handle& value, const std::string& name) {
  const std::string what = "parameter '" + name + "'";
  const auto wrong = [&](const char* wanted) {
    return ModelError(what + " is a " + type_name(type) + ": give " + wanted + ", not a " +
                      std::string(py::str(py::type::of(value).attr("__name__"))));
  };
  switch (type) {
    case ParameterType::floating:
      if (py::isinstance<py::bool_>(value) || !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)))
        throw wrong("a number");
      return value.cast<double>();
    case ParameterType::integer:
      if (py::isinstance<py::bool_>(value) || !py::isinstance<py::int_>(value)) throw wrong("an int");
      return value.cast<long>();
    case ParameterType::boolean:
      if (!py::isinstance<py::bool_>(value)) throw wrong("True or False");
      return value.cast<bool>();
    case ParameterType::text:
    case ParameterType::object:
    case ParameterType::person:
      if (!py::isinstance<py::str>(value)) throw wrong("a str (a name)");
      return value.cast<std::string>();
    case ParameterType::vector3:
      if (py::isinstance<py::str>(value)) return io::parse_parameter_value(type, value.cast<std::string>());
      return vector3_from(value, what.c_str());
    case ParameterType::pose:
      return pose_from(value, what.c_str());
  }
  throw wrong("a value");
}

ParameterValue parameter_guess(const py::handle& value, const std::string& name) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) return value.cast<long>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  const auto array = as_array(value);
  if (array && array.ndim() == 1) return vector3_from(value, ("value of '" + name + "'").c_str());
  return pose_from(value, ("value of '" + name + "'").c_str());
}

py::object parameter_to_python(const ParameterValue& value) {
  return std::visit(
      [](const auto& v) -> py::object {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
          py::array_t<double> out(3);
          for (int i = 0; i < 3; ++i) out.mutable_at(i) = v(i);
          return std::move(out);
        } else if constexpr (std::is_same_v<T, Eigen::Isometry3d>) {
          return pose_to_numpy(v);
        } else {
          return py::cast(v);
        }
      },
      value);
}

Parameters parameters_for(const Task<R>& task, const py::dict& given) {
  Parameters parameters;
  for (const auto& [key, value] : given) {
    const std::string name = py::str(key);
    const ParameterSpec* spec = task.schema().find(name);
    if (!spec) {  // the schema's own refusal, which names what the task takes
      Parameters unknown;
      unknown.set(name, 0.0);
      task.schema().bind(task.name(), unknown);
      throw ModelError("task '" + task.name() + "' has no parameter '" + name + "'");  // (bind threw already)
    }
    parameters.set(name, parameter_from(spec->type, value, name));
  }
  return parameters;
}

py::dict parameters_to_dict(const Parameters& parameters) {
  py::dict out;
  for (const auto& [name, value] : parameters.entries()) out[py::str(name)] = parameter_to_python(value);
  return out;
}

std::vector<std::string> chain_names(const RobotModel<R>& model, ChainSet chains) {
  std::vector<std::string> names;
  chains.for_each([&](ChainId id) { names.push_back(model.chains[id].name); });
  return names;
}

}  // namespace taskmatrix::python

namespace tmp = taskmatrix::python;
namespace py = pybind11;

PYBIND11_MODULE(_taskmatrix, m) {
  m.doc() =
      "The task matrix for humanoid robots (the C++ library TaskMatrix, one compiled instance: robots "
      "loaded at run time). See docs/python.md.";
  // Errors: a LoadError says where (file, line, element) and what to do; a ModelError says which
  // value does not fit the robot. Both are ValueErrors, so `except ValueError` catches them too.
  static py::exception<taskmatrix::ModelError> model_error(m, "ModelError", PyExc_ValueError);
  model_error.attr("__doc__") =
      "A model, request or value that does not fit the robot it is used with (an unknown joint or chain, a "
      "vector of the wrong size). A ValueError.";
  static py::exception<taskmatrix::LoadError> load_error(m, "LoadError", PyExc_ValueError);
  load_error.attr("__doc__") =
      "A description (URDF, chain map, posture, matrix file) that cannot be loaded. Attributes: file, line "
      "(1-based; 0 when not tied to a line), element (empty when the file itself is wrong) and message "
      "(without the location). A ValueError.";
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const taskmatrix::LoadError& error) {
      py::object instance = py::reinterpret_borrow<py::object>(load_error.ptr())(error.what());
      instance.attr("file") = error.file();
      instance.attr("line") = error.line();
      instance.attr("element") = error.element();
      instance.attr("message") = error.message();
      PyErr_SetObject(load_error.ptr(), instance.ptr());
    } catch (const taskmatrix::ModelError& error) {
      PyErr_SetString(model_error.ptr(), error.what());
    }
  });
  tmp::bind_robot(m);
  tmp::bind_matrix(m);
  tmp::bind_tasks(m);
  tmp::bind_session(m);
}
