#pragma once
// The matrix as the Python module holds it (matrix.cpp binds it; session.cpp runs its tasks).
#include "common.hpp"

namespace taskmatrix::python {

/// A task matrix for one robot, with the context its files load against (the robot's folders,
/// the standard skills, the built-in procedures; a task for a part the robot lacks is kept as
/// not applicable).
struct Matrix {
  /// An empty matrix for `robot`.
  explicit Matrix(RobotPtr robot);
  RobotPtr robot;                ///< the robot (kept alive: the tasks refer to its model)
  TaskMatrix<R> matrix;          ///< the matrix
  io::MatrixContext<R> context;  ///< what its files load against
};

/// One task entry of a snapshot, which it keeps alive.
struct Entry {
  std::shared_ptr<const MatrixSnapshot<R>> snapshot;  ///< the version it is from
  const TaskEntry<R>* entry = nullptr;                ///< the entry, in that version
  std::shared_ptr<const Matrix> matrix;               ///< its matrix (and so its robot), kept alive
};

}  // namespace taskmatrix::python
