#pragma once
/// \file svg_text.hpp
/// Text in the pictures' SVG and HTML: escaping that always gives a well-formed document, numbers
/// with decimal points whatever the locale, and text widths estimated without font metrics.

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

namespace taskmatrix::detail::svg {

// Appends `text` to `out` as XML character data or attribute text: & < > " ' escaped, characters
// XML 1.0 forbids (most controls, U+FFFE/U+FFFF) and malformed UTF-8 (a name cut by a FixedString
// in the middle of a character) replaced, so that the document always parses.
inline void append_escaped(std::string& out, std::string_view text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const auto continuation = [&](std::size_t i) { return i < text.size() && (byte(i) & 0xC0u) == 0x80u; };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = byte(i);
    if (c < 0x80u) {
      switch (c) {
        case '&':
          out += "&amp;";
          break;
        case '<':
          out += "&lt;";
          break;
        case '>':
          out += "&gt;";
          break;
        case '"':
          out += "&quot;";
          break;
        case '\'':
          out += "&apos;";
          break;
        case '\t':
        case '\n':
        case '\r':
          out += static_cast<char>(c);
          break;
        default:
          out += c < 0x20u ? ' ' : static_cast<char>(c);
          break;
      }
      ++i;
      continue;
    }
    std::size_t length = 0;
    if (c >= 0xC2u && c <= 0xDFu)
      length = 2;
    else if (c >= 0xE0u && c <= 0xEFu)
      length = 3;
    else if (c >= 0xF0u && c <= 0xF4u)
      length = 4;
    bool valid = length > 0;
    for (std::size_t k = 1; valid && k < length; ++k) valid = continuation(i + k);
    if (valid && length >= 3) {
      const unsigned char second = byte(i + 1);
      if (c == 0xE0u && second < 0xA0u) valid = false;                                     // overlong
      if (c == 0xEDu && second >= 0xA0u) valid = false;                                    // surrogates
      if (c == 0xF0u && second < 0x90u) valid = false;                                     // overlong
      if (c == 0xF4u && second >= 0x90u) valid = false;                                    // beyond U+10FFFF
      if (c == 0xEFu && second == 0xBFu && (byte(i + 2) & 0xFEu) == 0xBEu) valid = false;  // U+FFFE, U+FFFF
    }
    if (valid) {
      out.append(text.data() + i, length);
      i += length;
    } else {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
    }
  }
}

// `text` escaped.
inline std::string escaped(std::string_view text) {
  std::string out;
  append_escaped(out, text);
  return out;
}

// `value` with `decimals` decimals, whatever the C locale says (an SVG needs decimal points).
inline std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "0";
  long long scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  const long long scaled = std::llround(std::fabs(value) * static_cast<double>(scale));
  std::string text = (value < 0 && scaled != 0 ? "-" : "") + std::to_string(scaled / scale);
  if (decimals > 0) {
    std::string fraction = std::to_string(scaled % scale);
    text += '.' + std::string(static_cast<std::size_t>(decimals) - fraction.size(), '0') + fraction;
  }
  return text;
}

// A coordinate or length, px.
inline std::string px(double value) { return fixed(value, 2); }

// Characters (UTF-8 code points) in `text`.
inline std::size_t characters(std::string_view text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0u) != 0x80u ? 1 : 0;
  return n;
}

// The width `text` takes at `size` px, estimated (no font metrics in a header-only writer).
inline double text_width(std::string_view text, double size) {
  return 0.6 * size * static_cast<double>(characters(text));
}

}  // namespace taskmatrix::detail::svg
