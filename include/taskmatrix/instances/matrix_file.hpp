#pragma once
/// \file matrix_file.hpp
/// Opt-in compiled instances of the matrix XML loader and its built-in procedures (muParser,
/// pugixml, urdfdom): link TaskMatrix::exec and TaskMatrix::io. See instances.hpp for how to opt in.

#include <taskmatrix/instances/instances.hpp>
#include <taskmatrix/io/builtin_procedures.hpp>
#include <taskmatrix/io/matrix_context.hpp>
#include <taskmatrix/io/matrix_file.hpp>

#include <string>

/// The matrix loader's instances for robot `R`, each preceded by `KW`: non-inline function
/// templates, so their declaration spares the whole loader (XML, guards, procedures).
#define TASKMATRIX_MATRIX_FILE_INSTANCES_WITH(KW, R)                                                                  \
  KW struct ::taskmatrix::io::MatrixContext<R>;                                                                       \
  KW void taskmatrix::io::add_builtin_procedures<R>(::taskmatrix::io::MatrixContext<R>&);                             \
  KW void taskmatrix::io::load_matrix<R>(::taskmatrix::TaskMatrix<R>&, const std::string&,                            \
                                         const ::taskmatrix::io::MatrixContext<R>&);                                  \
  KW void taskmatrix::io::load_matrix_string<R>(::taskmatrix::TaskMatrix<R>&, const std::string&, const std::string&, \
                                                const ::taskmatrix::io::MatrixContext<R>&);

/// In every translation unit that uses robot `R`: the matrix loader's instances are compiled elsewhere.
#define TASKMATRIX_DECLARE_MATRIX_FILE_INSTANCES(R) \
  TASKMATRIX_MATRIX_FILE_INSTANCES_WITH(TASKMATRIX_INSTANCE_DECLARE, R)
/// In exactly one translation unit of the program: compiles the matrix loader's instances for robot `R`.
#define TASKMATRIX_DEFINE_MATRIX_FILE_INSTANCES(R) TASKMATRIX_MATRIX_FILE_INSTANCES_WITH(TASKMATRIX_INSTANCE_DEFINE, R)
