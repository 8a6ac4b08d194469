#include "sim/io/escape.hpp"

#include <cctype>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>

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

std::size_t Utf8SequenceAt(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  if (b < 0x80) return 1;
  // its length from the lead byte, then continuation bytes, no overlong form, no surrogate,
  // nothing above U+10FFFF
  const std::size_t n = b >= 0xC2 && b <= 0xDF   ? 2
                        : b >= 0xE0 && b <= 0xEF ? 3
                        : b >= 0xF0 && b <= 0xF4 ? 4
                                                 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  char32_t cp = n == 2 ? (b & 0x1F) : n == 3 ? (b & 0x0F) : (b & 0x07);
  for (std::size_t k = 1; k < n; ++k) {
    const unsigned char c = byte(i + k);
    if ((c & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (c & 0x3F);
  }
  const bool valid = !(n == 3 && cp < 0x800) && !(n == 4 && (cp < 0x10000 || cp > 0x10FFFF)) &&
                     !(cp >= 0xD800 && cp <= 0xDFFF);
  return valid ? n : 0;
}

std::optional<std::string> TextProblem(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '\0') return fmt::format("holds a NUL byte (at byte {})", i);
    const std::size_t n = Utf8SequenceAt(text, i);
    if (n == 0) {
      return fmt::format("is not valid UTF-8 (byte 0x{:02X} at byte {})",
                         static_cast<unsigned char>(text[i]), i);
    }
    i += n;
  }
  return std::nullopt;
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
    const std::size_t n = Utf8SequenceAt(text, i);
    const bool valid = n != 0 && !(n == 3 && text.substr(i, 3) == "\xEF\xBF\xBE") &&
                       !(n == 3 && text.substr(i, 3) == "\xEF\xBF\xBF");  // U+FFFE, U+FFFF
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
