#pragma once
/// \file xml_text.hpp
/// The text of an XML file before it is parsed, and the names in it: the bytes made UTF-8 (a
/// UTF-8 byte-order mark dropped, UTF-16 converted, so lines are counted in the text that is
/// parsed), characters XML does not allow refused with their line (a NUL, other control
/// characters, invalid UTF-8, a reference such as `&#0;`), and the one rule every name a user
/// gives follows (name_rule), with values quoted safely for messages.

#include <taskmatrix/core/error.hpp>

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace taskmatrix::io::detail {

/// The rule for every name a file gives (task, condition, kind, tag, macro state, parameter,
/// message, posture, trajectory set, chain), as messages and docs/matrix-format.md say it.
inline constexpr std::string_view name_rule =
    "a name is one word of UTF-8: not empty, with no spaces or other white space, no control characters and "
    "no invisible formatting characters";

/// The code point of the UTF-8 sequence at `text[at]`, its length in `length`; length 0 when the
/// bytes there are not valid UTF-8 (truncated, overlong, a surrogate, past U+10FFFF).
inline char32_t utf8_at(std::string_view text, std::size_t at, std::size_t& length) noexcept {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char lead = byte(at);
  length = 0;
  if (lead < 0x80) {
    length = 1;
    return lead;
  }
  std::size_t n = 0;
  char32_t code = 0, least = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    n = 2, code = lead & 0x1F, least = 0x80;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    n = 3, code = lead & 0x0F, least = 0x800;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    n = 4, code = lead & 0x07, least = 0x10000;
  } else {
    return 0;
  }
  if (at + n > text.size()) return 0;
  for (std::size_t i = 1; i < n; ++i) {
    if ((byte(at + i) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(at + i) & 0x3F);
  }
  if (code < least || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  length = n;
  return code;
}

/// `code` as U+XXXX.
inline std::string code_point_text(char32_t code) {
  char out[16];
  std::snprintf(out, sizeof out, "U+%04X", static_cast<unsigned>(code));
  return out;
}

/// `value` as messages write a number (`1e+308`, `0.001`, `3600`).
inline std::string number_text(double value) {
  char out[32];
  std::snprintf(out, sizeof out, "%g", value);
  return out;
}

/// Whether `code` is a control character (U+0000-U+001F, U+007F-U+009F).
inline bool is_control(char32_t code) noexcept { return code < 0x20 || (code >= 0x7F && code <= 0x9F); }

/// Whether `code` is white space other than a control character (the space, no-break and other
/// Unicode spaces, the line and paragraph separators).
inline bool is_space(char32_t code) noexcept {
  return code == 0x20 || code == 0xA0 || code == 0x1680 || (code >= 0x2000 && code <= 0x200A) || code == 0x2028 ||
         code == 0x2029 || code == 0x202F || code == 0x205F || code == 0x3000;
}

/// Whether `code` is an invisible formatting character (soft hyphen, zero-width characters,
/// direction marks and overrides, the byte-order mark).
inline bool is_invisible(char32_t code) noexcept {
  return code == 0xAD || (code >= 0x200B && code <= 0x200F) || (code >= 0x202A && code <= 0x202E) ||
         (code >= 0x2060 && code <= 0x2064) || (code >= 0x2066 && code <= 0x2069) || code == 0xFEFF;
}

/// `text` in quotes for a message, at most `limit` characters of it (then "..."): control,
/// white space other than the space, invisible characters and invalid bytes are written as
/// `\u{XXXX}` or `\xNN`, so a quoted value can neither break a line nor hide itself.
inline std::string quoted_safely(std::string_view text, std::size_t limit = 80) {
  std::string out = "'";
  std::size_t shown = 0;
  for (std::size_t at = 0; at < text.size();) {
    if (shown++ == limit) return out + "'...";
    std::size_t length = 0;
    const char32_t code = utf8_at(text, at, length);
    char escape[16];
    if (length == 0) {
      std::snprintf(escape, sizeof escape, "\\x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[at])));
      out += escape;
      ++at;
      continue;
    }
    if (is_control(code) || (is_space(code) && code != 0x20) || is_invisible(code)) {
      std::snprintf(escape, sizeof escape, "\\u{%04X}", static_cast<unsigned>(code));
      out += escape;
    } else {
      out.append(text.substr(at, length));
    }
    at += length;
  }
  return out + "'";
}

/// What is wrong with `text` as a name (name_rule), as "is empty" or "holds a newline (U+000A)";
/// empty when it is a valid name.
inline std::string name_problem(std::string_view text) {
  if (text.empty()) return "is empty";
  for (std::size_t at = 0; at < text.size();) {
    std::size_t length = 0;
    const char32_t code = utf8_at(text, at, length);
    if (length == 0) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[at])));
      return std::string("is not valid UTF-8 (byte ") + byte + ")";
    }
    if (code == 0x20) return "holds a space";
    if (code == '\t') return "holds a tab (U+0009)";
    if (code == '\n' || code == '\r') return "holds a line break (" + code_point_text(code) + ")";
    if (is_control(code)) return "holds a control character (" + code_point_text(code) + ")";
    if (is_space(code)) return "holds white space (" + code_point_text(code) + ")";
    if (is_invisible(code)) return "holds an invisible formatting character (" + code_point_text(code) + ")";
    at += length;
  }
  return {};
}

/// The UTF-8 text of a file's bytes (`file` names it in errors): a UTF-8 byte-order mark is
/// dropped, UTF-16 (little or big endian, with a byte-order mark, or without one when the file
/// starts with `<`) is converted; anything else is returned as it is. Throws LoadError for
/// UTF-32 and for UTF-16 that is cut short or holds an unpaired surrogate, with its line.
inline std::string utf8_text(const std::string& file, std::string bytes) {
  const std::string_view raw(bytes);
  const auto starts = [&](std::string_view prefix) { return raw.substr(0, prefix.size()) == prefix; };
  using namespace std::string_view_literals;
  if (starts("\xEF\xBB\xBF"sv)) return bytes.substr(3);
  if (starts("\xFF\xFE\0\0"sv) || starts("\0\0\xFE\xFF"sv))
    throw LoadError(file, 1, "", "the file is UTF-32, which is not read: save it as UTF-8");
  bool big = false;
  std::size_t at = 2;
  if (starts("\xFE\xFF"sv) || starts("\0<"sv))
    big = true, at = starts("\0<"sv) ? 0 : 2;
  else if (starts("<\0"sv))
    at = 0;
  else if (!starts("\xFF\xFE"sv))
    return bytes;
  std::string out;
  out.reserve(bytes.size());
  int line = 1;
  const auto unit = [&](std::size_t i) -> char32_t {
    const auto a = static_cast<unsigned char>(raw[i]), b = static_cast<unsigned char>(raw[i + 1]);
    return big ? char32_t(a << 8 | b) : char32_t(b << 8 | a);
  };
  for (; at + 1 < raw.size(); at += 2) {
    char32_t code = unit(at);
    if (code >= 0xD800 && code <= 0xDFFF) {
      const char32_t low = at + 3 < raw.size() ? unit(at + 2) : 0;
      if (code > 0xDBFF || low < 0xDC00 || low > 0xDFFF)
        throw LoadError(file, line, "",
                        "the file is UTF-16 with an unpaired surrogate (" + code_point_text(code) +
                            "): it is damaged; save it again, as UTF-8");
      code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
      at += 2;
    }
    if (code == '\n') ++line;
    if (code < 0x80) {
      out += static_cast<char>(code);
    } else if (code < 0x800) {
      out += static_cast<char>(0xC0 | (code >> 6));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      out += static_cast<char>(0xE0 | (code >> 12));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (code >> 18));
      out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    }
  }
  if (at < raw.size())
    throw LoadError(file, line, "", "the file is UTF-16 with an odd number of bytes: it is cut short; save it again");
  return out;
}

/// Whether XML allows the character `code` in a document (XML 1.0 `Char`).
inline bool xml_char(char32_t code) noexcept {
  return code == 0x9 || code == 0xA || code == 0xD || (code >= 0x20 && code <= 0xD7FF) ||
         (code >= 0xE000 && code <= 0xFFFD) || (code >= 0x10000 && code <= 0x10FFFF);
}

/// Refuses, with a LoadError at its line and column, a character of the UTF-8 `text` (of `file`)
/// that XML does not allow: a NUL byte (what follows it would be lost), another control character
/// but tab, line feed and carriage return, bytes that are not valid UTF-8, and a character
/// reference to any of these (`&#0;`, `&#x1B;`).
inline void check_characters(const std::string& file, std::string_view text) {
  int line = 1;
  std::size_t line_start = 0;
  const auto fail = [&](std::size_t at, const std::string& what, const char* todo) {
    throw LoadError(file, line, "", what + " at column " + std::to_string(at - line_start + 1) + ": " + todo);
  };
  const auto digit = [](char c, bool hex) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (hex && c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (hex && c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t at = 0; at < text.size();) {
    const auto c = static_cast<unsigned char>(text[at]);
    if (c == '\n') {
      ++line, line_start = ++at;
      continue;
    }
    if (c == 0)
      fail(at, "the file holds a NUL byte, which XML text never does (what follows it would be lost)",
           "remove it, or save the file as UTF-8 text");
    if (c < 0x20 && c != '\t' && c != '\r')
      fail(at, "control character " + code_point_text(c) + ", which XML does not allow,", "remove it");
    if (c == '&' && at + 2 < text.size() && text[at + 1] == '#') {
      const bool hex = text[at + 2] == 'x';
      const std::size_t first = at + (hex ? 3 : 2);
      std::size_t i = first;
      unsigned long code = 0;
      for (; i < text.size() && i < first + 12 && digit(text[i], hex) >= 0; ++i)
        code = code * (hex ? 16 : 10) + static_cast<unsigned long>(digit(text[i], hex));
      if (i < text.size() && text[i] == ';' && i > first && (code > 0x10FFFF || !xml_char(static_cast<char32_t>(code))))
        fail(at,
             "character reference " + quoted_safely(text.substr(at, i + 1 - at)) + " names " +
                 (code > 0x10FFFF ? std::string("no character") : code_point_text(static_cast<char32_t>(code))) +
                 ", which XML does not allow,",
             "remove it");
    }
    std::size_t length = 1;
    if (c >= 0x80 && (utf8_at(text, at, length), length == 0))
      fail(at, "byte " + quoted_safely(text.substr(at, 1)) + " is not valid UTF-8", "save the file as UTF-8");
    at += length;
  }
}

}  // namespace taskmatrix::io::detail
