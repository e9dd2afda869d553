#pragma once
/// \file matrix_writer.hpp
/// Writes a matrix snapshot as a matrix file: each entry loaded from one is written back as the
/// Definition kept with it (the element as written, attributes in order), so what is saved loads
/// again to the same matrix.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/io/detail/word_lists.hpp>
#include <taskmatrix/matrix/entries.hpp>
#include <taskmatrix/matrix/snapshot.hpp>

#include <pugixml.hpp>

#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace taskmatrix::io {

namespace detail {

/// Appends `definition` to `parent` as the element it describes, children recursively.
inline void write_definition(pugi::xml_node parent, const Definition& definition) {
  pugi::xml_node node = parent.append_child(definition.element.c_str());
  for (const auto& [key, value] : definition.attributes) node.append_attribute(key.c_str()).set_value(value.c_str());
  for (const auto& child : definition.children) write_definition(node, child);
}

}  // namespace detail

/// Writes `snapshot` as a matrix file: a `<task-matrix>` root with `<conditions>` (by name) and
/// `<tasks>` (in the order added), each entry as its Definition. Entries made in C++ (no
/// Definition) are not written; a comment at the top lists them. Postures and trajectory sets
/// are not written: the entries name their files.
template <class R>
void save_matrix(const MatrixSnapshot<R>& snapshot, std::ostream& out) {
  pugi::xml_document document;
  pugi::xml_node root = document.append_child("task-matrix");
  pugi::xml_node conditions = root.append_child("conditions");
  pugi::xml_node tasks = root.append_child("tasks");
  std::vector<std::string> skipped;
  for (const auto& [name, entry] : snapshot.conditions()) {
    if (entry.info.definition)
      detail::write_definition(conditions, *entry.info.definition);
    else
      skipped.push_back("condition '" + name + "'");
  }
  for (const auto& entry : snapshot.tasks()) {
    if (entry.info.definition)
      detail::write_definition(tasks, *entry.info.definition);
    else
      skipped.push_back("task '" + entry.task->name() + "'");
  }
  if (!skipped.empty()) {
    std::string text = " Not written (made in C++, without a definition): " + detail::join_words(skipped, ", ") + " ";
    for (std::size_t at = text.find("--"); at != std::string::npos; at = text.find("--", at))
      text.replace(at, 2, "- -");
    document.insert_child_before(pugi::node_comment, root).set_value(text.c_str());
  }
  document.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
}

/// `definition` as matrix-file XML (one element, its children indented), to print or to put in
/// a `<tasks>` section: a planned sequence's `<macro>`, say (sequence/sequence_planner.hpp).
inline std::string definition_xml(const Definition& definition) {
  pugi::xml_document document;
  detail::write_definition(document, definition);
  std::ostringstream out;
  document.save(out, "  ", pugi::format_default | pugi::format_no_declaration, pugi::encoding_utf8);
  return out.str();
}

/// save_matrix() to the file `path`; throws LoadError when it cannot be written.
template <class R>
void save_matrix_file(const MatrixSnapshot<R>& snapshot, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw LoadError(path, 0, "", "cannot open the file for writing: check the folder exists and is writable");
  save_matrix(snapshot, out);
  out.flush();
  if (!out) throw LoadError(path, 0, "", "writing the file failed (disk full?)");
}

}  // namespace taskmatrix::io
