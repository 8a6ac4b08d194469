#pragma once
/// The one place text is escaped for the files twistbench writes: markdown table cells (the
/// docs' tables, compare.md, summary.md) and XML and HTML (JUnit XML, the report pages).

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

}  // namespace twistbench
