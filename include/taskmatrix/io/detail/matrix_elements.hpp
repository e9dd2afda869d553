#pragma once
/// \file matrix_elements.hpp
/// The elements of the task matrix format, in one table per place they may appear: each row
/// names an element, the attributes it takes and what reads it. The loader dispatches on these
/// rows, checks attributes against them, and writes its "allowed: ..." messages from them; adding
/// an element is adding a row (and its builder). docs/matrix-format.md describes each element.

#include <taskmatrix/io/detail/matrix_conditions.hpp>
#include <taskmatrix/io/detail/matrix_entries.hpp>
#include <taskmatrix/io/detail/matrix_macro.hpp>
#include <taskmatrix/io/detail/matrix_reader.hpp>
#include <taskmatrix/io/detail/matrix_tasks.hpp>

#include <pugixml.hpp>

#include <array>
#include <memory>
#include <string>
#include <string_view>

namespace taskmatrix::io::detail {

/// The element tables of the format, for robot `R`.
template <class R>
struct MatrixElements {
  /// Collects the entries of one section.
  using SectionReader = void (MatrixLoader<R>::*)(const pugi::xml_node&);
  /// Makes the condition of one condition element.
  using ConditionBuilder = Condition<R> (*)(MatrixLoader<R>&, ConditionItem<R>&);
  /// Makes the task of one task element.
  using TaskBuilder = std::shared_ptr<const Task<R>> (*)(MatrixLoader<R>&, TaskItem<R>&, const TaskCommon<R>&);
  /// Reads one child of `<macro>` into the machine.
  using MacroPartReader = void (MacroReader<R>::*)(const pugi::xml_node&);
  /// Reads one child of a macro `<state>`: it feeds the state task's parameter (name, spec).
  using StatePartReader = void (MacroReader<R>::*)(const pugi::xml_node&, const std::string&, const ParameterSpec&);

  /// The optional root, holding the sections; it takes no attributes.
  static constexpr std::string_view root = "task-matrix";

  /// The sections, at the top level or in the root.
  static const std::array<ElementSpec<SectionReader>, 2>& sections() {
    static const std::array<ElementSpec<SectionReader>, 2> table{{
        {"conditions", "", &MatrixLoader<R>::collect_condition},
        {"tasks", "", &MatrixLoader<R>::collect_task},
    }};
    return table;
  }

  /// The elements of `<conditions>`.
  static const std::array<ElementSpec<ConditionBuilder>, 6>& conditions() {
    static const std::array<ElementSpec<ConditionBuilder>, 6> table{{
        {"postural", "name posture posture-chains position-tolerance velocity-tolerance acceleration-tolerance",
         &build_postural_condition<R>},
        {"chains-free", "name chains", &build_chains_free_condition<R>},
        {"balance", "name margin contact-height feet", &build_balance_condition<R>},
        {"all", "name of", &build_all_condition<R>},
        {"any", "name of", &build_any_condition<R>},
        {"not", "name of", &build_not_condition<R>},
    }};
    return table;
  }

  /// The attributes every element of `<tasks>` takes, before those of its row.
  static constexpr std::string_view task_attributes = "name kind tags preconditions inconditions priority";

  /// The elements of `<tasks>`.
  static const std::array<ElementSpec<TaskBuilder>, 5>& tasks() {
    static const std::array<ElementSpec<TaskBuilder>, 5> table{{
        {"postural",
         "kinematic-chain posture posture-chains position-tolerance velocity-tolerance acceleration-tolerance "
         "parameters",
         &build_postural_task<R>},
        {"pcanned", "kinematic-chain trajectory-set parameters", &build_canned_task<R, true>},
        {"acanned", "kinematic-chain trajectory-set parameters", &build_canned_task<R, false>},
        {"procedural", "library kinematic-chain parameters procedural-parameters task", &build_procedural_task<R>},
        {"macro", "kinematic-chain parameters", &build_macro_task<R>},
    }};
    return table;
  }

  /// The children of `<macro>`, read kind by kind (MacroReader).
  static const std::array<ElementSpec<MacroPartReader>, 3>& macro() {
    static const std::array<ElementSpec<MacroPartReader>, 3> table{{
        {"parameter", "name type default", &MacroReader<R>::read_parameter},
        {"state", "name task final outcome wait priority", &MacroReader<R>::read_state},
        {"transition", "from on execute terminate when", &MacroReader<R>::read_transition},
    }};
    return table;
  }

  /// The children of a macro `<state>`.
  static const std::array<ElementSpec<StatePartReader>, 2>& state() {
    static const std::array<ElementSpec<StatePartReader>, 2> table{{
        {"set", "parameter value", &MacroReader<R>::read_set},
        {"wire", "parameter from-parameter from-output", &MacroReader<R>::read_wire},
    }};
    return table;
  }
};

}  // namespace taskmatrix::io::detail
