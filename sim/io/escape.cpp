#include "sim/io/escape.hpp"

#include <cctype>
#include <string>
#include <string_view>

namespace twistbench {

std::string MarkdownCell(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  const auto next = [&](std::size_t i) -> unsigned char {
    return i + 1 < text.size() ? static_cast<unsigned char>(text[i + 1]) : '\0';
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    switch (ch) {
      case '|':
        out += "\\|";
        break;
      case '<': {
        const unsigned char n = next(i);
        out += std::isalpha(n) != 0 || n == '/' || n == '!' || n == '?' ? "&lt;" : "<";
        break;
      }
      case '&': {
        const unsigned char n = next(i);
        out += std::isalpha(n) != 0 || n == '#' ? "&amp;" : "&";
        break;
      }
      case '\r':
        if (next(i) == '\n') break;  // one space for CR LF
        out += ' ';
        break;
      case '\n':
        out += ' ';
        break;
      default:
        out += ch;
    }
  }
  return out;
}

std::string XmlEscape(std::string_view text, bool attribute) {
  static constexpr const char* kReplacement = "\xEF\xBF\xBD";  // U+FFFD
  std::string out;
  out.reserve(text.size());
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char b = byte(i);
    if (b < 0x80) {
      switch (b) {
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
          out += attribute ? "&#9;" : "\t";
          break;
        case '\n':
          out += attribute ? "&#10;" : "\n";
          break;
        case '\r':
          out += "&#13;";
          break;  // a literal one would be read as a line break
        default:
          if (b < 0x20) {
            out += kReplacement;  // no C0 control but these three exists in XML 1.0
          } else {
            out += static_cast<char>(b);
          }
      }
      ++i;
      continue;
    }
    // a UTF-8 sequence: its length from the lead byte, then continuation bytes, no overlong
    // form, no surrogate, nothing above U+10FFFF
    const std::size_t n = b >= 0xC2 && b <= 0xDF   ? 2
                          : b >= 0xE0 && b <= 0xEF ? 3
                          : b >= 0xF0 && b <= 0xF4 ? 4
                                                   : 0;
    char32_t cp = n == 2 ? (b & 0x1F) : n == 3 ? (b & 0x0F) : (b & 0x07);
    bool valid = n != 0 && i + n <= text.size();
    for (std::size_t k = 1; valid && k < n; ++k) {
      const unsigned char c = byte(i + k);
      valid = (c & 0xC0) == 0x80;
      cp = (cp << 6) | (c & 0x3F);
    }
    if (valid) {
      valid = !(n == 3 && cp < 0x800) && !(n == 4 && (cp < 0x10000 || cp > 0x10FFFF)) &&
              !(cp >= 0xD800 && cp <= 0xDFFF) && cp != 0xFFFE && cp != 0xFFFF;
    }
    if (valid) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      out += kReplacement;
      ++i;  // resynchronise on the next byte
    }
  }
  return out;
}

}  // namespace twistbench
