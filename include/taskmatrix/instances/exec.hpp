#pragma once
/// \file exec.hpp
/// Opt-in compiled instances of the execution layer (muParser): the task matrix, macro tasks
/// (MacroTask, MacroRun, MacroBuilder) and the execution manager. Link TaskMatrix::exec. The
/// matrix XML loader (which also needs io) has its own pair in matrix_file.hpp. See
/// instances.hpp for how to opt in.

#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/instances/instances.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/mdm/macro_task.hpp>

/// The execution layer's instances for robot `R`, each preceded by `KW`.
#define TASKMATRIX_EXEC_INSTANCES_WITH(KW, R)          \
  KW class ::taskmatrix::MatrixSnapshot<R>;            \
  KW class ::taskmatrix::MatrixEdit<R>;                \
  KW class ::taskmatrix::TaskMatrix<R>;                \
  KW class ::taskmatrix::MacroTask<R>;                 \
  KW class ::taskmatrix::MacroRun<R>;                  \
  KW class ::taskmatrix::MacroBuilder<R>;              \
  KW class ::taskmatrix::detail::manager::RunTable<R>; \
  KW class ::taskmatrix::ExecutionManager<R>;

/// In every translation unit that uses robot `R`: the execution layer's instances are compiled elsewhere.
#define TASKMATRIX_DECLARE_EXEC_INSTANCES(R) TASKMATRIX_EXEC_INSTANCES_WITH(TASKMATRIX_INSTANCE_DECLARE, R)
/// In exactly one translation unit of the program: compiles the execution layer's instances for robot `R`.
#define TASKMATRIX_DEFINE_EXEC_INSTANCES(R) TASKMATRIX_EXEC_INSTANCES_WITH(TASKMATRIX_INSTANCE_DEFINE, R)
