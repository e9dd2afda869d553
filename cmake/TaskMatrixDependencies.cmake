# Finds TaskMatrix's dependencies and gives the ones without CMake targets a target of their own.
# Used by the build and, installed, by TaskMatrixConfig.cmake, so both see the same names.
#
# taskmatrix_find_dependencies(<REQUIRED|QUIET> [component...])
#   components: simbody collision planning io exec viz plugin scenario (the core needs only Eigen, always
#   required). plugin (and io, whose matrix loader loads plugins) needs libelf (Debian's libelf-dev):
#   target TaskMatrixDeps::libelf.

include(CMakeFindDependencyMacro OPTIONAL)

macro(_taskmatrix_find mode package)
  if(NOT ${package}_FOUND)
    if("${mode}" STREQUAL "REQUIRED")
      find_package(${package} ${ARGN} REQUIRED)
    else()
      find_package(${package} ${ARGN} QUIET)
    endif()
  endif()
endmacro()

# libelf has no CMake package: its header and library, as TaskMatrixDeps::libelf.
macro(_taskmatrix_find_libelf mode)
  if(NOT TARGET TaskMatrixDeps::libelf)
    find_path(TASKMATRIX_LIBELF_INCLUDE_DIR gelf.h)
    find_library(TASKMATRIX_LIBELF_LIBRARY elf)
    if(TASKMATRIX_LIBELF_INCLUDE_DIR AND TASKMATRIX_LIBELF_LIBRARY)
      add_library(TaskMatrixDeps::libelf INTERFACE IMPORTED)
      set_target_properties(TaskMatrixDeps::libelf PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${TASKMATRIX_LIBELF_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES "${TASKMATRIX_LIBELF_LIBRARY}")
      set(TaskMatrixDeps_libelf_FOUND TRUE)
    elseif("${mode}" STREQUAL "REQUIRED")
      message(FATAL_ERROR "TaskMatrix: libelf not found (gelf.h, libelf.so): install Debian's libelf-dev")
    else()
      set(TaskMatrixDeps_libelf_FOUND FALSE)
    endif()
  endif()
endmacro()

macro(taskmatrix_find_dependencies mode)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  set(_tm_components ${ARGN})
  if("scenario" IN_LIST _tm_components)  # the scenario layer needs all of these
    list(APPEND _tm_components simbody collision planning io exec)
  endif()
  foreach(_tm_component simbody collision planning io exec viz plugin)
    if(_tm_component IN_LIST _tm_components)
      set(_tm_mode REQUIRED)
    else()
      set(_tm_mode ${mode})
    endif()
    if(_tm_component STREQUAL "simbody")
      _taskmatrix_find(${_tm_mode} Simbody)
    elseif(_tm_component STREQUAL "collision")
      _taskmatrix_find(${_tm_mode} fcl)
      _taskmatrix_find(${_tm_mode} assimp)  # mesh files
      _taskmatrix_find(${_tm_mode} Qhull)   # convex hulls of meshes
    elseif(_tm_component STREQUAL "planning")
      _taskmatrix_find(${_tm_mode} ompl)
      # OMPL's config defines variables, not a target.
      if(ompl_FOUND AND NOT TARGET TaskMatrixDeps::ompl)
        add_library(TaskMatrixDeps::ompl INTERFACE IMPORTED)
        set_target_properties(TaskMatrixDeps::ompl PROPERTIES
          INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
          INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
      endif()
    elseif(_tm_component STREQUAL "exec" OR _tm_component STREQUAL "viz")
      _taskmatrix_find(${_tm_mode} muparser)
    elseif(_tm_component STREQUAL "io")
      _taskmatrix_find(${_tm_mode} pugixml)
      _taskmatrix_find(${_tm_mode} urdfdom)
      _taskmatrix_find(${_tm_mode} console_bridge)
      _taskmatrix_find_libelf(${_tm_mode})
    elseif(_tm_component STREQUAL "plugin")
      _taskmatrix_find_libelf(${_tm_mode})
    endif()
  endforeach()
endmacro()
