#pragma once
/// The one place text is escaped for the files twistbench writes: markdown table cells (the
/// docs' tables, compare.md, summary.md) and XML and HTML (JUnit XML, the report pages).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace twistbench {

/// `text` as one cell of a markdown table: | escaped (in code spans too, as GitHub's tables
/// need), line breaks as one space, and what could open HTML made plain: < before a letter, /,
/// ! or ? as &lt;, & before a letter or # as &amp;. A `<=`, `> 0` or `a & b` stays as written.
std::string MarkdownCell(std::string_view text);

/// `text` as XML character data (`attribute`: as an attribute value, in double quotes): & < >
/// " ' escaped (and tab, newline, carriage return in an attribute); a byte that is not valid
/// UTF-8 and a character XML 1.0 cannot carry (C0 controls, U+FFFE, U+FFFF) become U+FFFD.
/// HTML's text and attributes are escaped by it too.
std::string XmlEscape(std::string_view text, bool attribute);

/// The length of the well-formed UTF-8 sequence at `text[i]` (1 for ASCII), or 0 where there
/// is none: a stray continuation byte, an overlong form, a surrogate, a code point above
/// U+10FFFF, a sequence cut short.
std::size_t Utf8SequenceAt(std::string_view text, std::size_t i);

/// Why `text` cannot be carried into the files twistbench writes (JSON, CSV, YAML, HTML) as it
/// is, or nothing: a NUL byte, or bytes that are not valid UTF-8 (`is not valid UTF-8 (byte
/// 0xFF at byte 3)`). Names and values are checked by it when read, before any run.
std::optional<std::string> TextProblem(std::string_view text);

}  // namespace twistbench
