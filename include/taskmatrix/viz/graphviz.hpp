#pragma once
/// \file graphviz.hpp
/// A macro task's Message-Driven Machine as a Graphviz DOT graph, to look at what a machine does
/// the way the paper draws it.
///
/// The start is a point; each state is a box `name` over `(task name)`, final states with a
/// double border (and `ends: recovered` or `ends: failed` under a final state with that outcome); *execute* transitions are solid edges labelled with the message they fire on
/// (and `[guard]` when they have one, `[C++ guard]` for a when(callable) guard), *terminate* transitions dashed red edges labelled
/// `terminate on <message>`. A state whose task is itself a macro task is drawn as a cluster
/// holding that machine, its node names prefixed with the state's path so they cannot clash.
///
///     std::ofstream("pick.dot") << graphviz(*pick);
///     render_graphviz("pick.dot", "pick.svg");  // false when Graphviz's `dot` is not installed

#include <taskmatrix/mdm/macro_task.hpp>

#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace taskmatrix {

namespace detail::graphviz {

// `text` as a DOT quoted string: quotes and backslashes escaped, line breaks as `\n`.
inline std::string dot_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        break;
      default:
        out += c;
        break;
    }
  }
  return out + '"';
}

// Machines nested deeper than this are drawn as plain states (a guard against a runaway graph).
inline constexpr int max_depth = 16;

// Writes the states and transitions of `task` with node names prefixed by `prefix`.
template <class R>
void write_machine(std::ostream& out, const MacroTask<R>& task, const std::string& prefix, int depth,
                   const std::string& indent) {
  const auto& states = task.states();
  std::vector<const MacroTask<R>*> nested(states.size(), nullptr);
  const auto id_of = [&](std::size_t i) { return prefix + states[i].name; };
  const auto cluster_of = [&](std::size_t i) { return "cluster_" + id_of(i); };
  // Edges to and from a nested machine go to its start point, clipped at the cluster's border.
  const auto anchor_of = [&](int i) {
    if (i < 0) return prefix + macro_start_state;
    const auto k = static_cast<std::size_t>(i);
    return nested[k] ? id_of(k) + "/" + macro_start_state : id_of(k);
  };

  out << indent << dot_string(prefix + macro_start_state)
      << " [shape=point, width=0.15, label=\"\", tooltip=" << dot_string("start of " + task.name()) << "];\n";
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto& state = states[i];
    const std::string label =
        state.name + "\n(" + state.task->name() + ")" +
        (state.final && state.outcome != FinalOutcome::completed ? std::string("\nends: ") + outcome_name(state.outcome)
                                                                 : std::string());
    const std::string tooltip =
        "chains: " + (state.task->chains().empty() ? std::string("none") : state.task->chains());
    if (depth < max_depth) nested[i] = dynamic_cast<const MacroTask<R>*>(state.task.get());
    if (nested[i]) {
      std::string inner = indent;
      if (state.final) {  // a cluster has one border: a final machine gets a second cluster around it
        out << indent << "subgraph " << dot_string(cluster_of(i) + "/final") << " {\n"
            << indent << "  label=\"\"; style=\"rounded\"; color=\"#333333\"; margin=4;\n";
        inner += "  ";
      }
      out << inner << "subgraph " << dot_string(cluster_of(i)) << " {\n"
          << inner << "  label=" << dot_string(label)
          << "; style=\"rounded,dashed\"; color=\"#333333\"; tooltip=" << dot_string(tooltip) << ";\n";
      write_machine(out, *nested[i], id_of(i) + "/", depth + 1, inner + "  ");
      out << inner << "}\n";
      if (state.final) out << indent << "}\n";
    } else {
      out << indent << dot_string(id_of(i)) << " [label=" << dot_string(label) << ", tooltip=" << dot_string(tooltip)
          << (state.final ? ", peripheries=2" : "") << "];\n";
    }
  }
  for (const auto& t : task.transitions()) {
    if (t.target_index < 0) continue;  // build() resolves every transition; a guard for hand-made ones
    std::string label =
        t.execute ? (t.from_index < 0 ? std::string() : t.message.text()) : "terminate on " + t.message.text();
    if (!t.guard.empty()) label += (label.empty() ? "[" : " [") + t.guard + "]";
    if (t.guard_is_callable()) label += label.empty() ? "[C++ guard]" : " [C++ guard]";
    out << indent << dot_string(anchor_of(t.from_index)) << " -> " << dot_string(anchor_of(t.target_index))
        << " [label=" << dot_string(label);
    if (!t.execute) out << ", style=dashed, color=\"#d62728\", fontcolor=\"#d62728\"";
    const bool from_cluster = t.from_index >= 0 && nested[static_cast<std::size_t>(t.from_index)];
    const bool to_cluster = nested[static_cast<std::size_t>(t.target_index)] != nullptr;
    if (t.from_index != t.target_index) {  // a loop on a cluster is drawn on its start point
      if (from_cluster) out << ", ltail=" << dot_string(cluster_of(static_cast<std::size_t>(t.from_index)));
      if (to_cluster) out << ", lhead=" << dot_string(cluster_of(static_cast<std::size_t>(t.target_index)));
    }
    out << "];\n";
  }
}

// The full path of `program` on PATH, or empty.
inline std::string find_program(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
#ifdef _WIN32
  const char separator = ';';
  const std::string file = program + ".exe";
#else
  const char separator = ':';
  const std::string& file = program;
#endif
  const std::string_view paths(path);
  for (std::size_t begin = 0; begin <= paths.size();) {
    std::size_t end = paths.find(separator, begin);
    if (end == std::string_view::npos) end = paths.size();
    const std::string_view dir = paths.substr(begin, end - begin);
    const std::filesystem::path candidate =
        std::filesystem::path(dir.empty() ? std::string(".") : std::string(dir)) / file;
    std::error_code error;
    if (std::filesystem::is_regular_file(candidate, error)) {
      const auto permissions = std::filesystem::status(candidate, error).permissions();
      using std::filesystem::perms;
      if (!error && (permissions & (perms::owner_exec | perms::group_exec | perms::others_exec)) != perms::none)
        return candidate.string();
    }
    begin = end + 1;
  }
  return {};
}

// `text` quoted for the shell std::system runs.
inline std::string shell_quoted(const std::string& text) {
#ifdef _WIN32
  return '"' + text + '"';
#else
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
#endif
}

}  // namespace detail::graphviz

/// Writes `task`'s machine as a Graphviz DOT digraph to `out`: the start as a point, states as
/// boxes `name\n(task name)` (final ones with `peripheries=2`), execute transitions as solid edges
/// labelled with their message and `[guard]`, terminate transitions as dashed red edges labelled
/// `terminate on <message>`, and states that are macro tasks as clusters holding their machines
/// (node names prefixed `state/`). Names and guards are escaped.
template <class R>
void write_graphviz(std::ostream& out, const MacroTask<R>& task) {
  namespace gv = detail::graphviz;
  out << "digraph " << gv::dot_string(task.name()) << " {\n"
      << "  compound=true;\n  rankdir=LR;\n  labelloc=t;\n  label=" << gv::dot_string("macro task " + task.name())
      << ";\n"
      << "  fontname=\"Helvetica\";\n"
      << "  node [shape=box, style=rounded, fontname=\"Helvetica\", fontsize=11];\n"
      << "  edge [fontname=\"Helvetica\", fontsize=10];\n";
  gv::write_machine(out, task, std::string(), 0, "  ");
  out << "}\n";
}

/// `task`'s machine as DOT text (see write_graphviz()).
template <class R>
std::string graphviz(const MacroTask<R>& task) {
  std::ostringstream out;
  write_graphviz(out, task);
  return out.str();
}

/// Renders the DOT file `dot_path` as SVG into `svg_path` by running Graphviz's `dot -Tsvg`
/// through std::system. True when `dot` ran and wrote a non-empty `svg_path`; false, without
/// throwing, when `dot` is not on PATH, there is no shell, or `dot` failed (it reports why on
/// standard error).
inline bool render_graphviz(const std::string& dot_path, const std::string& svg_path) {
  namespace gv = detail::graphviz;
  const std::string dot = gv::find_program("dot");
  if (dot.empty() || std::system(nullptr) == 0) return false;
  const std::string command =
      gv::shell_quoted(dot) + " -Tsvg " + gv::shell_quoted(dot_path) + " -o " + gv::shell_quoted(svg_path);
  if (std::system(command.c_str()) != 0) return false;
  std::error_code error;
  const auto size = std::filesystem::file_size(svg_path, error);
  return !error && size > 0;
}

}  // namespace taskmatrix
