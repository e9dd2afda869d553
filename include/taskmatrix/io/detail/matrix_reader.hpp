#pragma once
/// \file matrix_reader.hpp
/// Reading one element of a matrix file: its attributes (required, optional, numbers) and element
/// children, every error a LoadError at the element; and the rows of the element tables
/// (ElementSpec, detail/matrix_elements.hpp) with the check of an element's attributes against
/// its row, whose "allowed: ..." is written from the row.

#include <taskmatrix/core/chain_table.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/io/detail/xml_document.hpp>
#include <taskmatrix/matrix/entries.hpp>
#include <taskmatrix/task/parameters.hpp>

#include <pugixml.hpp>

#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix::io::detail {

/// One row of an element table: an element, the attributes it takes, and what reads it.
template <class Builder>
struct ElementSpec {
  std::string_view name;        ///< the element's name
  std::string_view attributes;  ///< the attributes it takes, space-separated, in the order messages list them
  Builder build;                ///< what reads the element (a function, or a member of the reader of its parent)
};

/// The row of `table` for the element called `name`, or nullptr.
template <class Table>
const typename Table::value_type* find_element(const Table& table, std::string_view name) {
  for (const auto& row : table)
    if (row.name == name) return &row;
  return nullptr;
}

/// The names of the elements of `table`, in order, joined by ", " (`parameter, state, transition`).
template <class Table>
std::string element_names(const Table& table) {
  std::string out;
  for (const auto& row : table) out += std::string(out.empty() ? "" : ", ") + std::string(row.name);
  return out;
}

/// The elements and attributes of one matrix document, read with errors located at the element.
class ElementReader {
public:
  /// Reads elements of `xml`, which must outlive the reader.
  explicit ElementReader(const XmlDocument& xml) : xml_(xml) {}

  /// The document.
  const XmlDocument& document() const noexcept { return xml_; }
  /// The file name used in messages.
  const std::string& file() const noexcept { return xml_.file(); }
  /// 1-based line of `node`.
  int line_of(const pugi::xml_node& node) const noexcept { return xml_.line_of(node); }
  /// Where `node` is, for the entry it defines.
  Origin origin(const pugi::xml_node& node) const { return Origin{xml_.file(), xml_.line_of(node)}; }

  /// Throws LoadError at `node`.
  [[noreturn]] void fail(const pugi::xml_node& node, const std::string& message) const { xml_.fail(node, message); }

  /// Refuses an attribute of `node` that no word of `lists` names; the message lists them all, in
  /// order ("allowed: name, of"), or says the element takes none.
  void check_attributes(const pugi::xml_node& node, std::initializer_list<std::string_view> lists) const {
    for (const auto& attribute : node.attributes()) {
      const std::string_view given = attribute.name();
      bool ok = false;
      for (const auto list : lists) ok = ok || has_word(list, given);
      if (ok) continue;
      std::string names;
      for (const auto list : lists)
        ChainTable::for_each_word(
            list, [&](std::string_view name) { names += std::string(names.empty() ? "" : ", ") + std::string(name); });
      fail(node, "unknown attribute '" + std::string(attribute.name()) + "' (" +
                     (names.empty() ? std::string("it takes none") : "allowed: " + names) +
                     "): remove it or correct its spelling");
    }
  }

  /// True when `word` is one of the space-separated words of `list` (a search, not a split: the
  /// loader asks this for every attribute of every element).
  static bool has_word(std::string_view list, std::string_view word) noexcept {
    if (word.empty()) return false;
    for (std::size_t at = list.find(word); at != std::string_view::npos; at = list.find(word, at + 1)) {
      const std::size_t end = at + word.size();
      if ((at == 0 || list[at - 1] == ' ') && (end == list.size() || list[end] == ' ')) return true;
    }
    return false;
  }

  /// The attribute `name` of `node`, when it has one (perhaps empty).
  std::optional<std::string> optional(const pugi::xml_node& node, const char* name) const {
    const auto attribute = node.attribute(name);
    if (!attribute) return std::nullopt;
    return std::string(attribute.value());
  }

  /// The attribute `name` of `node`, which must be there and not empty: else "give `what`".
  std::string required(const pugi::xml_node& node, const char* name, const char* what) const {
    const auto attribute = node.attribute(name);
    if (!attribute || std::string_view(attribute.value()).empty())
      fail(node, "missing attribute '" + std::string(name) + "': give " + what);
    return attribute.value();
  }

  /// The attribute `attribute` of `node`, which must be there and a valid name (name_rule): else
  /// "give `what`", or what is wrong with the name.
  std::string name(const pugi::xml_node& node, const char* attribute, const char* what) const {
    std::string value = required(node, attribute, what);
    xml_.check_name(node, attribute, value);
    return value;
  }

  /// The words of the attribute `attribute` of `node` (none when it is absent), each a valid name.
  std::vector<std::string> names(const pugi::xml_node& node, const char* attribute) const {
    std::vector<std::string> words;
    ChainTable::for_each_word(node.attribute(attribute).value(), [&](std::string_view word) {
      xml_.check_name(node, attribute, word);
      words.emplace_back(word);
    });
    return words;
  }

  /// Refuses `value`, given by the attribute `attribute` of `node`, when it is not a valid name.
  void check_name(const pugi::xml_node& node, const char* attribute, std::string_view value) const {
    xml_.check_name(node, attribute, value);
  }

  /// The schema the attribute `parameters` of `node` declares (`duration=float period=float`), its
  /// parameter names valid names; nothing when the attribute is absent.
  std::optional<ParameterSchema> parameters(const pugi::xml_node& node) const {
    const auto text = optional(node, "parameters");
    if (!text) return std::nullopt;
    ParameterSchema schema;
    try {
      schema = ParameterSchema::parse(*text);
    } catch (const ModelError& error) {
      fail(node, std::string("parameters: ") + error.what());
    }
    for (const auto& spec : schema.specs()) check_name(node, "parameters", spec.name);
    return schema;
  }

  /// The attribute `name` of `node` as a finite number, or `fallback` when absent.
  double number(const pugi::xml_node& node, const char* name, double fallback) const {
    return xml_.number(node, name, fallback);
  }

  /// The attribute `priority` of `node`: a whole number from -1000 to 1000 (0 when absent).
  int priority(const pugi::xml_node& node) const {
    if (!node.attribute("priority")) return 0;
    const double value = number(node, "priority", 0);
    if (value != std::floor(value) || value < -1000 || value > 1000)
      fail(node, "priority must be a whole number from -1000 to 1000 (higher wins), not '" +
                     excerpt(node.attribute("priority").value()) + "'");
    return static_cast<int>(value);
  }

  /// The element children of `node`; text is an error (XmlDocument::elements).
  std::vector<pugi::xml_node> elements(const pugi::xml_node& node) const { return xml_.elements(node); }

  /// Refuses any element or text inside `node`.
  void no_children(const pugi::xml_node& node) const { xml_.no_children(node); }

private:
  const XmlDocument& xml_;
};

}  // namespace taskmatrix::io::detail
