#pragma once
/// \file limits.hpp
/// The structural limits of the files the loaders read (docs/matrix-format.md, "Limits and what is
/// refused"): how deep elements may nest, and how many levels of macro tasks in macro tasks and of
/// conditions combining conditions one load builds. Past a limit a load is refused with a
/// LoadError naming the file, the line, the element and the limit, instead of recursing until the
/// stack overflows.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/io/detail/xml_document.hpp>

#include <pugixml.hpp>

#include <string>

namespace taskmatrix::io {

/// The deepest an element of a matrix file or a URDF may be nested (the root element is level 1).
inline constexpr int max_xml_depth = 256;

/// The most levels an entry of one matrix load may have: a task that is not a macro task, or a
/// condition that combines none, is 1 level; a macro task is one more than its states' deepest
/// task, and `all`, `any` and `not` one more than the deepest condition they combine. Entries
/// already in the matrix count as 1.
inline constexpr int max_nesting_depth = 64;

namespace detail {

/// Refuses `xml` when an element is nested deeper than max_xml_depth, at the first such element.
/// Walks the tree without recursion, so any depth pugixml parsed is safe to check.
inline void check_depth(const XmlDocument& xml) {
  pugi::xml_node node = xml.document().first_child();
  int depth = 1;  // of `node`
  while (node) {
    if (node.type() == pugi::node_element && depth > max_xml_depth)
      xml.fail(node, "elements nest more than " + std::to_string(max_xml_depth) +
                         " levels deep (the limit): no file of the format needs as many");
    if (node.first_child()) {
      node = node.first_child();
      ++depth;
      continue;
    }
    while (node && !node.next_sibling()) {
      node = node.parent();
      --depth;
    }
    if (node) node = node.next_sibling();
  }
}

}  // namespace detail

}  // namespace taskmatrix::io
