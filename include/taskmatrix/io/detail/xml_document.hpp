#pragma once
/// \file xml_document.hpp
/// A pugixml document that remembers its file and text, so every error can say file and line.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/file_access.hpp>
#include <taskmatrix/io/detail/xml_text.hpp>

#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix::io::detail {

/// A parsed XML file with line lookup.
class XmlDocument {
public:
  /// Reads and parses `path` (read_regular_file(): a regular file, within `limits`, inside
  /// `confinement`); throws LoadError with the line of a syntax error.
  explicit XmlDocument(std::string path, const FileLimits& limits = {}, const Confinement& confinement = {})
      : file_(std::move(path)) {
    text_ = read_regular_file(file_, limits, confinement);
    parse();
  }

  /// Parses `text` as if it came from `name` (for fragments and tests).
  XmlDocument(std::string name, std::string text) : file_(std::move(name)), text_(std::move(text)) { parse(); }

  /// The document.
  const pugi::xml_document& document() const noexcept { return document_; }
  /// The file name used in messages.
  const std::string& file() const noexcept { return file_; }
  /// The raw text.
  const std::string& text() const noexcept { return text_; }

  /// 1-based line of a byte offset.
  int line_of_offset(std::ptrdiff_t offset) const noexcept {
    if (offset < 0) return 0;
    // The newlines' offsets, found once: a lookup is a binary search, not a count from the start
    // (which made loading a large file quadratic in its size).
    const std::ptrdiff_t at = std::min<std::ptrdiff_t>(offset, static_cast<std::ptrdiff_t>(text_.size()));
    return 1 + static_cast<int>(std::lower_bound(newlines_.begin(), newlines_.end(), at) - newlines_.begin());
  }
  /// 1-based line of a node.
  int line_of(const pugi::xml_node& node) const noexcept { return line_of_offset(node.offset_debug()); }

  /// Throws LoadError located at `node`.
  [[noreturn]] void fail(const pugi::xml_node& node, const std::string& message) const {
    throw LoadError(file_, line_of(node), node.name(), message);
  }

  /// The root element, which must be called `name`.
  pugi::xml_node root(const char* name) const {
    pugi::xml_node node = document_.document_element();
    if (!node) throw LoadError(file_, 1, "", "the file has no root element; expected <" + std::string(name) + ">");
    if (std::string_view(node.name()) != name) fail(node, "expected <" + std::string(name) + "> as the root element");
    return node;
  }

  /// Rejects attributes of `node` not in `allowed`, naming them and what is allowed.
  void allow_attributes(const pugi::xml_node& node, std::initializer_list<const char*> allowed) const {
    for (const auto& attribute : node.attributes()) {
      const bool ok = std::any_of(allowed.begin(), allowed.end(),
                                  [&](const char* name) { return std::string_view(attribute.name()) == name; });
      if (!ok) {
        std::string list;
        for (const char* name : allowed) list += std::string(list.empty() ? "" : ", ") + name;
        fail(node, "unknown attribute '" + std::string(attribute.name()) + "' (allowed: " + list + ")");
      }
    }
  }

  /// The element children of `node`; text other than white space among them is an error (the
  /// project's formats have no text content, only elements and attributes).
  std::vector<pugi::xml_node> elements(const pugi::xml_node& node) const {
    std::vector<pugi::xml_node> out;
    for (const auto& child : node.children()) {
      if (child.type() == pugi::node_element) {
        out.push_back(child);
      } else if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
        const std::string text = child.value();
        const auto first = text.find_first_not_of(" \t\r\n");
        if (first == std::string::npos) continue;
        const auto last = text.find_last_not_of(" \t\r\n");
        // Located at the text itself, inside the element that holds it.
        const std::ptrdiff_t at =
            child.offset_debug() < 0 ? node.offset_debug() : child.offset_debug() + static_cast<std::ptrdiff_t>(first);
        throw LoadError(file_, line_of_offset(at), node.name(),
                        "unexpected text '" + text.substr(first, std::min<std::size_t>(last - first + 1, 40)) +
                            "': the format has no text content, only elements and attributes");
      }
    }
    return out;
  }

  /// Refuses any element or text inside `node`, which takes no children.
  void no_children(const pugi::xml_node& node) const {
    const auto children = elements(node);
    if (!children.empty())
      fail(children.front(),
           "unexpected element inside <" + std::string(node.name()) + ">, which takes no children: remove it");
  }

  /// The attribute `name` of `node`, which must be present and non-empty.
  std::string required(const pugi::xml_node& node, const char* name) const {
    const auto attribute = node.attribute(name);
    if (!attribute || std::string_view(attribute.value()).empty())
      fail(node, "missing attribute '" + std::string(name) + "'");
    return attribute.value();
  }

  /// The attribute `attribute` of `node`, which must be present and a valid name (name_rule).
  std::string name(const pugi::xml_node& node, const char* attribute) const {
    std::string value = required(node, attribute);
    check_name(node, attribute, value);
    return value;
  }

  /// Refuses `value`, given by the attribute `attribute` of `node`, when it is not a valid name
  /// (name_rule): the message quotes it safely, says what is wrong and states the rule.
  void check_name(const pugi::xml_node& node, const char* attribute, std::string_view value) const {
    const std::string problem = name_problem(value);
    if (!problem.empty())
      fail(node, "attribute '" + std::string(attribute) + "': " + quoted_safely(value) + " is not a valid name: it " +
                     problem + " (" + std::string(name_rule) + "): rename it");
  }

  /// The attribute `name` of `node` as a finite number, or `fallback` when absent.
  double number(const pugi::xml_node& node, const char* name, double fallback) const {
    const auto attribute = node.attribute(name);
    if (!attribute) return fallback;
    return parse_number(node, name, attribute.value());
  }

  /// The attribute `name` of `node` as a finite number; it must be present.
  double required_number(const pugi::xml_node& node, const char* name) const {
    return parse_number(node, name, required(node, name));
  }
  /// `text` (attribute `name` of `node`, or one word of it) as a finite number; fails naming them otherwise.
  double parse_number(const pugi::xml_node& node, const char* name, const std::string& text) const {
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(value))
      fail(node, "attribute '" + std::string(name) + "' must be a finite number, not '" + text + "'");
    return value;
  }

private:
  // The text made UTF-8 first (xml_text.hpp), so lines are counted, and offsets taken, in the
  // text that is parsed; then characters XML does not allow, the syntax, and check_nodes().
  void parse() {
    text_ = utf8_text(file_, std::move(text_));
    check_characters(file_, text_);
    for (std::size_t i = 0; i < text_.size(); ++i)
      if (text_[i] == '\n') newlines_.push_back(static_cast<std::ptrdiff_t>(i));
    const pugi::xml_parse_result result = document_.load_buffer(
        text_.data(), text_.size(),
        pugi::parse_default | pugi::parse_ws_pcdata_single | pugi::parse_doctype | pugi::parse_declaration,
        pugi::encoding_utf8);
    if (!result)
      throw LoadError(file_, line_of_offset(result.offset), "", std::string("malformed XML: ") + result.description());
    check_nodes();
  }

  // Every node, without recursion: a <!DOCTYPE> is refused, an encoding the declaration names
  // must be one read here, and no element may give an attribute twice.
  void check_nodes() const {
    pugi::xml_node node = document_.first_child();
    while (node) {
      if (node.type() == pugi::node_doctype)
        throw LoadError(file_, line_of(node), "!DOCTYPE",
                        "a <!DOCTYPE> is refused (the formats use no DTD, and no entities): remove it");
      if (node.type() == pugi::node_declaration) check_encoding(node);
      if (node.type() == pugi::node_element || node.type() == pugi::node_declaration) check_duplicates(node);
      if (node.first_child()) {
        node = node.first_child();
        continue;
      }
      while (node && !node.next_sibling()) node = node.parent();
      if (node) node = node.next_sibling();
    }
  }

  // The declaration's encoding, when it names one, is UTF-8 (or ASCII), or UTF-16 (converted).
  void check_encoding(const pugi::xml_node& declaration) const {
    const auto attribute = declaration.attribute("encoding");
    if (!attribute) return;
    std::string name = attribute.value();
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const char* known : {"utf-8", "utf8", "utf-16", "utf16", "us-ascii", "ascii"})
      if (name == known) return;
    throw LoadError(file_, line_of(declaration), "?xml",
                    "encoding " + quoted_safely(attribute.value()) +
                        " is not read (UTF-8 and UTF-16 are): save the file as UTF-8 and write encoding=\"UTF-8\"");
  }

  // No attribute of `node` is given twice (XML forbids it; pugixml would keep the first).
  void check_duplicates(const pugi::xml_node& node) const {
    std::vector<std::string_view> sorted;
    for (const auto& attribute : node.attributes()) sorted.emplace_back(attribute.name());
    if (sorted.size() < 2) return;
    std::sort(sorted.begin(), sorted.end());
    const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
    if (twice == sorted.end()) return;
    throw LoadError(file_, line_of(node), node.type() == pugi::node_declaration ? "?xml" : node.name(),
                    "attribute " + quoted_safely(*twice) + " is given twice, which XML does not allow: keep one");
  }

  std::string file_;
  std::string text_;
  std::vector<std::ptrdiff_t> newlines_;  // offsets of every '\n' in text_, ascending
  pugi::xml_document document_;
};

}  // namespace taskmatrix::io::detail
