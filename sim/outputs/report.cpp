#include "sim/outputs/report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "controller/metrics.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/csv.hpp"
#include "sim/io/read_file.hpp"
#include "sim/study/batch.hpp"
#include "sim/study/compare.hpp"

namespace twistbench::report {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const char* FolderKindName(FolderKind kind) {
  switch (kind) {
    case FolderKind::kRun:
      return "run";
    case FolderKind::kStudy:
      return "study";
    case FolderKind::kCompare:
      return "compare";
    case FolderKind::kTune:
      return "tune";
  }
  return "run";
}

std::string Base64(std::string_view bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int shift : {18, 12, 6, 0}) out += kDigits[(n >> shift) & 63];
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    unsigned n = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += rest == 2 ? kDigits[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

namespace {

// a folder's file that a page cannot be made of: what is wrong, naming the file
struct Failure {
  std::string message;
};

std::string Html(std::string_view text) { return XmlEscape(text, false); }

// a metric's one-line Markdown doc as HTML: `code` spans become <code>, the rest is text
std::string DocHtml(std::string_view markdown) {
  std::string out;
  bool code = false;
  std::size_t start = 0;
  for (std::size_t at = markdown.find('`'); at != std::string_view::npos;
       at = markdown.find('`', start)) {
    out += Html(markdown.substr(start, at - start));
    out += code ? "</code>" : "<code>";
    code = !code;
    start = at + 1;
  }
  out += Html(markdown.substr(start));
  if (code) out += "</code>";
  return out;
}

// a number as a table shows it: 4 significant digits, "–" for null or not finite
std::string Cell(const Json& value) {
  if (value.is_number_integer()) return value.dump();  // a seed or a count, every digit
  if (value.is_number()) {
    const double x = value.get<double>();
    if (!std::isfinite(x)) return "&ndash;";
    return fmt::format("{:.4g}", x);
  }
  if (value.is_null()) return "&ndash;";
  if (value.is_string()) return Html(value.get<std::string>());
  return Html(value.dump());
}

bool ReadFile(const fs::path& path, std::string& text) {
  std::string why;
  std::optional<std::string> read = ReadRegularFile(path, kMaxLogFileBytes, "a page's input", why);
  if (!read) return false;
  text = *std::move(read);
  return true;
}

std::string ReadText(const fs::path& path) {
  std::string why;
  std::optional<std::string> text = ReadRegularFile(path, kMaxLogFileBytes, "a page's input", why);
  if (!text) throw Failure{fmt::format("{}: {}", path.string(), why)};
  return *std::move(text);
}

// the 1-based line and column of byte `offset` of `text`
std::pair<int, int> LineColumn(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

Json ReadJson(const fs::path& path) {
  const std::string text = ReadText(path);
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // e.byte is 1-based: the byte at which parsing stopped
    const auto [line, column] = LineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
    throw Failure{
        fmt::format("{}:{}:{}: not valid JSON ({})", path.string(), line, column, e.what())};
  }
}

// j[key] of the type `is` accepts, or a Failure naming the file and key
const Json& Field(const Json& j, const char* key, bool (Json::*is)() const noexcept,
                  const char* type, const fs::path& file, const std::string& where = "") {
  const std::string name = where.empty() ? key : where + "." + key;
  if (!j.is_object() || !j.contains(key)) {
    throw Failure{fmt::format("{}: {}: missing", file.string(), name)};
  }
  const Json& v = j.at(key);
  if (!(v.*is)()) throw Failure{fmt::format("{}: {}: expected {}", file.string(), name, type)};
  return v;
}

std::string Str(const Json& j, const char* key, const fs::path& file,
                const std::string& where = "") {
  return Field(j, key, &Json::is_string, "a string", file, where).get<std::string>();
}

// a PNG file as written whole: the signature, the IHDR chunk first and the IEND chunk last (a
// file cut short, or one that is not a PNG, would show as a broken image)
bool WholePng(std::string_view bytes) {
  static constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);
  static constexpr std::string_view kIend("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  return bytes.size() >= 8 + 25 + 12 && bytes.substr(0, 8) == kSignature &&
         bytes.substr(12, 4) == "IHDR" && bytes.substr(bytes.size() - 12) == kIend;
}

// the PNG files of `dir` in name order, as figures; `images` counts them
std::string Gallery(const fs::path& dir, int& images) {
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    // a name starting with '.' is a temporary file a plot script was writing
    if (entry.path().extension() == ".png" && entry.path().filename().string().front() != '.' &&
        entry.is_regular_file(ec)) {
      files.push_back(entry.path());
    }
  }
  if (files.empty()) return "";
  std::sort(files.begin(), files.end());
  std::string out = "<div class=\"gallery\">\n";
  for (const fs::path& f : files) {
    std::string bytes;
    const std::string caption = Html(f.stem().string());
    if (!ReadFile(f, bytes) || !WholePng(bytes)) {
      out += fmt::format("<p class=\"bad\">{}: not a whole PNG file; not shown</p>\n",
                         Html(f.filename().string()));
      continue;
    }
    out += fmt::format(
        "<figure><img src=\"data:image/png;base64,{}\" alt=\"{}\">"
        "<figcaption>{}</figcaption></figure>\n",
        Base64(bytes), caption, caption);
    ++images;
  }
  return out + "</div>\n";
}

// a section of images, or nothing when the folder has none
std::string ImageSection(const fs::path& dir, const char* title, const char* id, int& images,
                         const char* missing) {
  std::string gallery = Gallery(dir, images);
  if (gallery.empty()) {
    return missing == nullptr
               ? ""
               : fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n<p>{}</p>\n</section>\n", id, title,
                             missing);
  }
  return fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n{}</section>\n", id, title, gallery);
}

std::string StatusClass(const std::string& status) { return status == "ok" ? "ok" : "bad"; }

constexpr const char* kStyle =
    R"(:root{--fg:#1b1f24;--muted:#57606a;--line:#d0d7de;--head:#f6f8fa;--ok:#1a7f37;--bad:#cf222e}
*{box-sizing:border-box}
body{font:16px/1.5 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:var(--fg);background:#fff;max-width:75rem;margin:0 auto;padding:1rem}
header p,figcaption,footer{color:var(--muted)}
h1{font-size:1.6rem;margin:.2rem 0}h2{font-size:1.3rem;border-bottom:1px solid var(--line);padding-bottom:.2rem;margin-top:2rem}h3{font-size:1.05rem}
nav ul{display:flex;flex-wrap:wrap;gap:.4rem 1rem;list-style:none;padding:0}
.scroll{overflow-x:auto;max-width:100%}
table{border-collapse:collapse;font-variant-numeric:tabular-nums;margin:.5rem 0}
th,td{border:1px solid var(--line);padding:.25rem .55rem;text-align:right;vertical-align:top}
th{background:var(--head)}th code{overflow-wrap:anywhere}th:first-child,td:first-child,td.text,th.text{text-align:left}
td.doc{text-align:left;min-width:16rem}
.doc{color:var(--muted);font-size:.9rem}
code,pre{font-family:ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;font-size:.9em}
pre{background:var(--head);padding:.75rem;overflow-x:auto;border:1px solid var(--line)}
.ok{color:var(--ok);font-weight:600}.bad{color:var(--bad);font-weight:600}
.gallery{display:grid;grid-template-columns:repeat(auto-fill,minmax(min(100%,26rem),1fr));gap:1rem}
figure{margin:0}img{display:block;max-width:100%;height:auto;border:1px solid var(--line)}
details{margin:.4rem 0}summary{cursor:pointer}
)";

std::string Page(const std::string& title, const std::string& header, const std::string& nav,
                 const std::string& body) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>{}</title>\n<style>\n{}</style>\n</head>\n<body>\n<header>\n{}</header>\n"
      "<nav><ul>{}</ul></nav>\n<main>\n{}</main>\n<footer><p>Written by <code>twistbench "
      "report</code> from the folder's own files.</p></footer>\n</body>\n</html>\n",
      Html(title), kStyle, header, nav, body);
}

std::string NavItem(const char* id, const char* text) {
  return fmt::format("<li><a href=\"#{}\">{}</a></li>", id, text);
}

// ---- a run ----

std::string RunReport(const fs::path& dir, int& images) {
  const fs::path metrics_file = dir / "metrics.json";
  const Json m = ReadJson(metrics_file);
  const std::string name = Str(m, "scenario", metrics_file);
  const std::string controller = Str(m, "controller", metrics_file);
  const std::string status = Str(m, "status", metrics_file);
  const std::string reason = Str(m, "reason", metrics_file);
  const Json& values = Field(m, "metrics", &Json::is_object, "an object", metrics_file);
  const Json empty = Json::object();
  const Json& feedback =
      m.contains("feedback_view") && m["feedback_view"].is_object() ? m["feedback_view"] : empty;

  std::string header = fmt::format("<h1>Run {}</h1>\n", Html(name));
  header +=
      fmt::format("<p>Controller <code>{}</code>, status <span class=\"{}\">{}</span>{}</p>\n",
                  Html(controller), StatusClass(status), Html(status),
                  reason.empty() ? "" : " (" + Html(reason) + ")");
  std::string facts;
  for (const char* key :
       {"seed", "period_s", "physics_rate_hz", "duration_s", "periods", "transient_s"}) {
    if (m.contains(key))
      facts += fmt::format("{}<code>{}</code> {}", facts.empty() ? "" : ", ", key, Cell(m[key]));
  }
  if (!facts.empty()) header += "<p>" + facts + "</p>\n";

  std::string nav = NavItem("metrics", "Metrics");
  std::string body = "<section id=\"metrics\">\n<h2>Metrics</h2>\n";
  body +=
      "<p>True errors after the transient; the feedback view is the same metric of the "
      "errors as the controller saw them (odometry, sensors).</p>\n";
  body +=
      "<div class=\"scroll\"><table>\n<thead><tr><th>metric</th><th>value</th>"
      "<th>feedback view</th><th class=\"text\">unit</th><th class=\"text\">definition</th>"
      "</tr></thead>\n<tbody>\n";
  for (const auto& [key, value] : values.items()) {
    const MetricInfo* info = FindMetric(key);
    body += fmt::format(
        "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td class=\"text\">{}</td>"
        "<td class=\"doc\">{}</td></tr>\n",
        Html(key), Cell(value), feedback.contains(key) ? Cell(feedback[key]) : "",
        info ? Html(info->unit) : "", info ? DocHtml(info->doc) : "");
  }
  body += "</tbody>\n</table></div>\n</section>\n";

  if (m.contains("disturbances") && m["disturbances"].is_array() && !m["disturbances"].empty()) {
    nav += NavItem("disturbances", "Disturbances");
    body +=
        "<section id=\"disturbances\">\n<h2>Disturbances</h2>\n<div class=\"scroll\"><table>\n"
        "<thead><tr><th>#</th><th class=\"text\">type</th><th>start [s]</th><th>end [s]</th>"
        "<th>active periods</th><th class=\"text\">zero magnitude</th></tr></thead>\n<tbody>\n";
    for (const Json& d : m["disturbances"]) {
      const auto get = [&](const char* key) { return d.contains(key) ? Cell(d[key]) : ""; };
      body += fmt::format(
          "<tr><td>{}</td><td class=\"text\"><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td>"
          "<td class=\"text\">{}</td></tr>\n",
          get("index"), get("type"), get("start_s"), get("end_s"), get("active_periods"),
          d.value("zero_magnitude", false) ? "yes" : "no");
    }
    body += "</tbody>\n</table></div>\n</section>\n";
  }

  const std::string plots = ImageSection(dir / "plots", "Plots", "plots", images,
                                         "No plots in this folder (run without <code>--no-plots"
                                         "</code>, with Debian's python3-matplotlib).");
  nav += NavItem("plots", "Plots");
  body += plots;
  const std::string shots =
      ImageSection(dir / "snapshots", "Snapshots", "snapshots", images, nullptr);
  if (!shots.empty()) nav += NavItem("snapshots", "Snapshots");
  body += shots;

  std::string yaml;
  if (ReadFile(dir / "scenario.yaml", yaml)) {
    nav += NavItem("scenario", "Scenario");
    body += fmt::format(
        "<section id=\"scenario\">\n<h2>Scenario</h2>\n<p>The effective scenario "
        "(<code>scenario.yaml</code>: every default and override written out; "
        "<code>twistbench run</code> reruns it).</p>\n<pre>{}</pre>\n</section>\n",
        Html(yaml));
  }
  return Page(fmt::format("twistbench: run {}", name), header, nav, body);
}

// ---- a study ----

// A study's groups as a grid: controllers in the study's order, sweep points in the summary's
// order ("all" first), each a value per sweep key, and the group of each point and controller.
struct StudyGrid {
  std::vector<std::string> controllers, keys;
  std::vector<std::vector<std::string>> points;
  std::map<std::pair<std::vector<std::string>, std::string>, const Json*> cell;

  // the table of one quantity: a row per sweep point (a column per sweep key), a column per
  // controller, each cell `cell_text` of its group
  template <typename CellText>
  std::string Table(const CellText& cell_text) const {
    std::string out = "<div class=\"scroll\"><table>\n<thead><tr>";
    if (keys.empty()) out += "<th>point</th>";
    for (const std::string& k : keys) out += fmt::format("<th><code>{}</code></th>", Html(k));
    for (const std::string& c : controllers)
      out += fmt::format("<th><code>{}</code></th>", Html(c));
    out += "</tr></thead>\n<tbody>\n";
    for (const std::vector<std::string>& p : points) {
      out += "<tr>";
      for (std::size_t k = 0; k < std::max<std::size_t>(keys.size(), 1); ++k) {
        out += "<td>" + (p.empty() ? std::string(k == 0 ? "all" : "") : Html(p[k])) + "</td>";
      }
      for (const std::string& c : controllers) {
        const auto found = cell.find({p, c});
        out += "<td>" + (found == cell.end() ? std::string() : cell_text(*found->second)) + "</td>";
      }
      out += "</tr>\n";
    }
    return out + "</tbody>\n</table></div>\n";
  }
};

StudyGrid ReadStudyGrid(const Json& groups, const fs::path& summary_file) {
  StudyGrid grid;
  // the sweep keys: those of the first point that has any; every other point has them all
  for (const Json& g : groups) {
    if (g.is_object() && g.contains("point") && g["point"].is_object() && !g["point"].empty()) {
      for (const auto& [key, value] : g["point"].items()) grid.keys.push_back(key);
      break;
    }
  }
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const Json& g = groups[i];
    const std::string where = fmt::format("groups[{}]", i);
    const std::string c = Str(g, "controller", summary_file, where);
    const Json& point = Field(g, "point", &Json::is_object, "an object", summary_file, where);
    Field(g, "metrics", &Json::is_object, "an object", summary_file, where);
    // a point's values in the keys' order ("all": none)
    std::vector<std::string> values;
    if (!point.empty()) {
      if (point.size() != grid.keys.size()) {
        throw Failure{fmt::format("{}: {}.point: {} keys, the other points have {}",
                                  summary_file.string(), where, point.size(), grid.keys.size())};
      }
      for (const std::string& key : grid.keys) {
        if (!point.contains(key)) {
          throw Failure{fmt::format("{}: {}.point.{}: missing (the other points have it)",
                                    summary_file.string(), where, key)};
        }
        const Json& value = point[key];
        values.push_back(value.is_string() ? value.get<std::string>() : value.dump());
      }
    }
    if (std::find(grid.controllers.begin(), grid.controllers.end(), c) == grid.controllers.end())
      grid.controllers.push_back(c);
    if (std::find(grid.points.begin(), grid.points.end(), values) == grid.points.end())
      grid.points.push_back(values);
    grid.cell[{values, c}] = &g;
  }
  return grid;
}

// "Success rate": the share of runs ok per controller and point
std::string StudySuccessSection(const StudyGrid& grid) {
  std::string body = "<section id=\"success\">\n<h2>Success rate</h2>\n";
  body +=
      "<p>Runs that ended <code>ok</code> (not failed, diverged or lost), per controller and "
      "sweep point (<q>all</q>: every point), with the number of runs; the metrics below are "
      "of those runs.</p>\n";
  body += grid.Table([](const Json& g) {
    const double rate = g.value("success_rate", 0.0);
    return fmt::format("<span class=\"{}\">{:.0f} %</span> ({})", rate == 1.0 ? "ok" : "bad",
                       100.0 * rate, g.value("runs", 0));
  });
  return body + "</section>\n";
}

// "Failed runs": the runs that did not end ok, from results.csv
std::string StudyFailedSection(const fs::path& dir) {
  std::string body = "<section id=\"failed\">\n<h2>Failed runs</h2>\n";
  const fs::path results_file = dir / "results.csv";
  const std::string results = ReadText(results_file);
  std::vector<std::string> columns;
  std::size_t seed_at = 0;
  std::string rows;
  int n_failed = 0;
  csv::ForEachLine(results, [&](int line, std::string_view text) {
    if (line == 1) {
      columns = csv::SplitLineTexts(text);
      const auto found = std::find(columns.begin(), columns.end(), "seed");
      if (columns.size() < 4 || found == columns.end() || found + 2 >= columns.end()) {
        throw Failure{
            fmt::format("{}:1:1: not a study's results (no run_id ... seed, status, "
                        "reason columns)",
                        results_file.string())};
      }
      seed_at = static_cast<std::size_t>(found - columns.begin());
      return true;
    }
    if (text.empty()) return true;
    const std::vector<std::string> f = csv::SplitLineTexts(text);
    if (f.size() != columns.size()) {
      throw Failure{fmt::format("{}:{}:1: {} fields, the header has {}", results_file.string(),
                                line, f.size(), columns.size())};
    }
    if (f[seed_at + 1] == "ok") return true;
    ++n_failed;
    std::string point;
    for (std::size_t i = 4; i < seed_at; ++i) {
      point += fmt::format("{}<code>{}</code> = {}", point.empty() ? "" : ", ", Html(columns[i]),
                           Html(f[i]));
    }
    rows += fmt::format(
        "<tr><td>{}</td><td class=\"text\"><code>{}</code></td><td class=\"text\">{}</td>"
        "<td>{}</td><td>{}</td><td class=\"text\"><span class=\"bad\">{}</span></td>"
        "<td class=\"text\">{}</td></tr>\n",
        Html(f[0]), Html(f[2]), point.empty() ? "&ndash;" : point, Html(f[3]), Html(f[seed_at]),
        Html(f[seed_at + 1]), Html(f[seed_at + 2]));
    return true;
  });
  if (n_failed == 0) {
    body += "<p class=\"ok\">Every run ended ok.</p>\n";
  } else {
    body += fmt::format(
        "<p>{} run{} did not end ok (from <code>results.csv</code>; a run reruns alone with its "
        "point's overrides and its seed).</p>\n<div class=\"scroll\"><table>\n<thead><tr>"
        "<th>run</th><th class=\"text\">controller</th><th class=\"text\">point</th>"
        "<th>sample</th><th>seed</th><th class=\"text\">status</th><th class=\"text\">reason"
        "</th></tr></thead>\n<tbody>\n{}</tbody>\n</table></div>\n",
        n_failed, n_failed == 1 ? "" : "s", rows);
  }
  return body + "</section>\n";
}

// "Metrics per controller and sweep point": summary.md's metrics open, every other folded
std::string StudyMetricsSection(const StudyGrid& grid, const Json& groups) {
  std::string body = "<section id=\"summary\">\n<h2>Metrics per controller and sweep point</h2>\n";
  body +=
      "<p>Each cell: mean &plusmn; standard deviation over the runs that ended ok, then "
      "median / 95th percentile / maximum. The first tables are <code>summary.md</code>'s; "
      "every other metric of <code>summary.json</code> follows, folded.</p>\n";
  const std::vector<std::string>& shown = SummaryMetrics();
  std::vector<std::string> order = shown;
  if (!groups.empty()) {
    for (const auto& [key, value] : groups[0]["metrics"].items()) {
      if (std::find(order.begin(), order.end(), key) == order.end()) order.push_back(key);
    }
  }
  for (const std::string& metric : order) {
    const MetricInfo* info = FindMetric(metric);
    const std::string title = fmt::format("<code>{}</code>{}", Html(metric),
                                          info ? fmt::format(" [{}]", Html(info->unit)) : "");
    const std::string t = grid.Table([&](const Json& g) -> std::string {
      const Json& ms = g["metrics"];
      if (!ms.contains(metric) || !ms[metric].is_object() || !ms[metric].contains("mean")) {
        return "&ndash;";
      }
      const Json& st = ms[metric];
      const auto get = [&](const char* k) { return st.contains(k) ? Cell(st[k]) : "&ndash;"; };
      return fmt::format("{} &plusmn; {}<br><small>{} / {} / {}</small>", get("mean"), get("std"),
                         get("median"), get("p95"), get("max"));
    });
    const std::string doc =
        info ? fmt::format("<p class=\"doc\">{}</p>\n", DocHtml(info->doc)) : "";
    const bool open = std::find(shown.begin(), shown.end(), metric) != shown.end();
    body += open ? "<h3>" + title + "</h3>\n" + doc + t
                 : fmt::format("<details><summary>{}</summary>\n{}{}</details>\n", title, doc, t);
  }
  return body + "</section>\n";
}

// "Paired comparisons": summary.json's, for summary.md's metrics; "" when it has none
std::string StudyPairedSection(const Json& s) {
  if (!s.contains("comparisons") || !s["comparisons"].is_array() || s["comparisons"].empty()) {
    return "";
  }
  const std::vector<std::string>& shown = SummaryMetrics();
  const Json& st = s.contains("statistics") ? s["statistics"] : Json::object();
  std::string body = "<section id=\"paired\">\n<h2>Paired comparisons</h2>\n";
  body += fmt::format(
      "<p>A &minus; B over the draws both met (the same base, sweep point and sample), with "
      "{} % {} bootstrap intervals; lower is better. The verdict is <q>better</q> or "
      "<q>worse</q> only when the interval of the mean difference excludes zero, or, where a "
      "run is not ok or a value never reached, when P(A better)'s excludes one half.</p>\n"
      "<div class=\"scroll\"><table>\n<thead><tr><th class=\"text\">A vs B</th>"
      "<th class=\"text\">point</th><th class=\"text\">metric</th><th>pairs</th><th>mean A "
      "&minus; B [interval]</th>"
      "<th>P(A better) [interval]</th><th>d<sub>z</sub></th><th class=\"text\">verdict</th>"
      "</tr></thead>\n<tbody>\n",
      Cell(Json(100.0 * st.value("level", 0.95))),
      Html(st.value("method", std::string("bca")) == "bca" ? "BCa" : "percentile"));
  const auto interval = [](const Json& i) {
    if (!i.is_object() || !i.contains("estimate") || i["estimate"].is_null()) {
      return std::string("&ndash;");
    }
    return fmt::format("{} [{}, {}]", Cell(i["estimate"]), Cell(i["lo"]), Cell(i["hi"]));
  };
  for (const Json& c : s["comparisons"]) {
    if (!c.is_object() || !c.contains("metric") || !c["metric"].is_string()) continue;
    const std::string metric = c["metric"].get<std::string>();
    if (std::find(shown.begin(), shown.end(), metric) == shown.end()) continue;
    const std::string verdict = c.value("verdict", std::string());
    body += fmt::format(
        "<tr><td class=\"text\">{} vs {}</td><td class=\"text\">{}</td>"
        "<td class=\"text\"><code>{}</code></td>"
        "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"text\">{}</td></tr>\n",
        Html(c.value("a", std::string())), Html(c.value("b", std::string())),
        Html(c.value("point", std::string("all"))), Html(metric), Cell(c.value("pairs", Json(0))),
        interval(c.value("mean_diff", Json())), interval(c.value("p_better", Json())),
        Cell(c.value("effect_size", Json(0.0))), Html(verdict));
  }
  return body + "</tbody>\n</table></div>\n</section>\n";
}

// a study's page: its header, then a section each
std::string StudyReport(const fs::path& dir, int& images) {
  const fs::path summary_file = dir / "summary.json";
  const Json s = ReadJson(summary_file);
  const std::string name = Str(s, "study", summary_file);
  const Json& groups = Field(s, "groups", &Json::is_array, "an array", summary_file);
  const int runs =
      Field(s, "runs", &Json::is_number_integer, "an integer", summary_file).get<int>();
  const int failed =
      Field(s, "failed", &Json::is_number_integer, "an integer", summary_file).get<int>();
  const StudyGrid grid = ReadStudyGrid(groups, summary_file);

  const auto code_list = [](const std::vector<std::string>& names) {
    std::string list;
    for (const std::string& n : names) {
      list += fmt::format("{}<code>{}</code>", list.empty() ? "" : ", ", Html(n));
    }
    return list;
  };
  std::string header = fmt::format("<h1>Study {}</h1>\n", Html(name));
  header += fmt::format(
      "<p>{} runs, <span class=\"{}\">{} failed, diverged or lost</span>; controllers {}{}.</p>\n",
      runs, failed == 0 ? "ok" : "bad", failed, code_list(grid.controllers),
      grid.keys.empty() ? std::string() : "; swept " + code_list(grid.keys));

  std::string nav = NavItem("success", "Success") + NavItem("failed", "Failed runs") +
                    NavItem("plots", "Plots") + NavItem("summary", "Metrics");
  std::string body = StudySuccessSection(grid) + StudyFailedSection(dir);
  body += ImageSection(dir / "plots", "Plots", "plots", images,
                       "No plots in this folder (they need Debian's python3-matplotlib).");
  body += StudyMetricsSection(grid, groups);
  if (std::string paired = StudyPairedSection(s); !paired.empty()) {
    nav += NavItem("paired", "Paired comparisons");
    body += paired;
  }
  return Page(fmt::format("twistbench: study {}", name), header, nav, body);
}

// ---- a comparison ----

std::string CompareReportHtml(const fs::path& dir) {
  const fs::path file = dir / "compare.json";
  const Json j = ReadJson(file);
  const std::string suite = Str(j, "suite", file);
  const bool passes = Field(j, "passes", &Json::is_boolean, "true or false", file).get<bool>();
  const Json& controllers = Field(j, "controllers", &Json::is_array, "an array", file);
  const Json& scenarios = Field(j, "scenarios", &Json::is_array, "an array", file);

  std::string header = fmt::format("<h1>Comparison {}</h1>\n", Html(suite));
  header += fmt::format("<p>Verdict: <span class=\"{}\">{}</span> ({} scenario{}, controllers ",
                        passes ? "ok" : "bad", passes ? "pass" : "FAIL", scenarios.size(),
                        scenarios.size() == 1 ? "" : "s");
  std::string list;
  for (const Json& c : controllers) {
    list += fmt::format("{}<code>{}</code>", list.empty() ? "" : ", ", Cell(c));
  }
  header += list + ").</p>\n";

  std::string nav, body;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const Json& s = scenarios[i];
    const std::string where = fmt::format("scenarios[{}]", i);
    const std::string name = Str(s, "name", file, where);
    const std::string id = fmt::format("scenario-{}", i + 1);
    nav += fmt::format("<li><a href=\"#{}\">{}</a></li>", id, Html(name));
    body += fmt::format("<section id=\"{}\">\n<h2><code>{}</code></h2>\n", id, Html(name));
    // its runs
    body +=
        "<div class=\"scroll\"><table>\n<caption>runs</caption>\n<thead><tr><th>controller</th>"
        "<th class=\"text\">status</th><th>wall time [s]</th></tr></thead>\n<tbody>\n";
    for (const Json& r : Field(s, "runs", &Json::is_array, "an array", file, where)) {
      const std::string status = r.value("status", "");
      const std::string reason = r.value("reason", "");
      body += fmt::format(
          "<tr><td><code>{}</code></td><td class=\"text\"><span class=\"{}\">{}</span>{}</td>"
          "<td>{}</td></tr>\n",
          Html(r.value("controller", "")), StatusClass(status), Html(status),
          reason.empty() ? "" : " (" + Html(reason) + ")",
          r.contains("wall_time_s") ? Cell(r["wall_time_s"]) : "");
    }
    body += "</tbody>\n</table></div>\n";
    // its checks
    const Json& checks = Field(s, "checks", &Json::is_array, "an array", file, where);
    if (!checks.empty()) {
      body +=
          "<div class=\"scroll\"><table>\n<caption>checks</caption>\n<thead><tr>"
          "<th>check</th><th>left side</th><th>right side</th><th class=\"text\">verdict</th>"
          "</tr></thead>\n<tbody>\n";
      for (const Json& c : checks) {
        const bool pass = c.value("pass", false);
        body += fmt::format(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td class=\"text\"><span "
            "class=\"{}\">{}</span></td></tr>\n",
            Html(c.value("text", "")), c.contains("lhs") ? Cell(c["lhs"]) : "",
            c.contains("rhs") ? Cell(c["rhs"]) : "", pass ? "ok" : "bad", pass ? "pass" : "FAIL");
      }
      body += "</tbody>\n</table></div>\n";
    }
    // its metrics side by side
    const Json& metrics = Field(s, "metrics", &Json::is_object, "an object", file, where);
    body +=
        "<details open><summary>metrics side by side</summary>\n<div class=\"scroll\"><table>\n"
        "<thead><tr><th>metric</th>";
    for (const Json& c : controllers) body += fmt::format("<th><code>{}</code></th>", Cell(c));
    body += "<th class=\"text\">unit</th></tr></thead>\n<tbody>\n";
    for (const MetricInfo& m : MetricTable()) {
      body += fmt::format("<tr><td><code>{}</code></td>", m.name);
      for (const Json& c : controllers) {
        const std::string key = c.is_string() ? c.get<std::string>() : "";
        const bool has = metrics.contains(key) && metrics[key].contains(m.name);
        body += "<td>" + (has ? Cell(metrics[key][m.name]) : std::string("&ndash;")) + "</td>";
      }
      body += fmt::format("<td class=\"text\">{}</td></tr>\n", Html(m.unit));
    }
    body += "</tbody>\n</table></div>\n</details>\n</section>\n";
  }
  // the distribution checks over the suite's study, when it has one
  if (j.contains("draws") && j["draws"].is_object()) {
    const Json& d = j["draws"];
    nav += "<li><a href=\"#draws\">distribution checks</a></li>";
    body += fmt::format(
        "<section id=\"draws\">\n<h2>Distribution checks</h2>\n<p>Over the draws of study "
        "<code>{}</code> ({} runs, {} not ok), {} % bootstrap intervals.</p>\n<div "
        "class=\"scroll\"><table>\n<thead><tr><th class=\"text\">check</th><th>draws</th>"
        "<th>used</th><th>estimate [interval]</th><th>threshold</th><th class=\"text\">result"
        "</th></tr></thead>\n<tbody>\n",
        Cell(d.value("study", Json(""))), Cell(d.value("runs", Json(0))),
        Cell(d.value("not_ok", Json(0))), Cell(Json(100.0 * d.value("level", 0.95))));
    for (const Json& c : d.value("checks", Json::array())) {
      if (!c.is_object()) continue;
      const bool pass = c.value("pass", false);
      body += fmt::format(
          "<tr><td class=\"text\"><code>{}</code></td><td>{}</td><td>{}</td><td>{} [{}, {}]"
          "</td><td>{}</td><td class=\"text\"><span class=\"{}\">{}</span> {}</td></tr>\n",
          Cell(c.value("text", Json(""))), Cell(c.value("draws", Json(0))),
          Cell(c.value("used", Json(0))), Cell(c.value("estimate", Json())),
          Cell(c.value("lo", Json())), Cell(c.value("hi", Json())),
          Cell(c.value("threshold", Json(0.0))), pass ? "ok" : "bad", pass ? "pass" : "FAIL",
          Cell(c.value("why", Json(""))));
    }
    body += "</tbody>\n</table></div>\n</section>\n";
  }
  return Page(fmt::format("twistbench: compare {}", suite), header, nav, body);
}

// ---- a tune ----

std::string TuneReportHtml(const fs::path& dir, int& images) {
  const fs::path history_file = dir / "history.csv";
  const std::string history = ReadText(history_file);
  std::string best_yaml;
  const bool finished = ReadFile(dir / "best.yaml", best_yaml);
  // the name: best.yaml's, else the folder's
  std::string name = dir.filename().string();
  csv::ForEachLine(best_yaml, [&](int, std::string_view line) {
    if (line.substr(0, 6) != "name: ") return true;
    name = std::string(line.substr(6));
    return false;
  });

  // history.csv: evaluation, phase, the parameters, runs, not_ok, feasible, objective, ...
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::size_t feasible_at = 0, objective_at = 0;
  csv::ForEachLine(history, [&](int line, std::string_view text) {
    if (text.empty()) return true;
    std::vector<std::string> f = csv::SplitLineTexts(text);
    if (line == 1) {
      columns = std::move(f);
      const auto at = [&](const char* c) {
        const auto it = std::find(columns.begin(), columns.end(), c);
        if (it == columns.end()) {
          throw Failure{
              fmt::format("{}:1:1: not a tune's history (no {} column)", history_file.string(), c)};
        }
        return static_cast<std::size_t>(it - columns.begin());
      };
      feasible_at = at("feasible");
      objective_at = at("objective");
      at("evaluation");
      return true;
    }
    if (f.size() != columns.size()) {
      throw Failure{fmt::format("{}:{}:1: {} fields, the header has {}", history_file.string(),
                                line, f.size(), columns.size())};
    }
    rows.push_back(std::move(f));
    return true;
  });
  if (columns.empty()) throw Failure{fmt::format("{}: empty", history_file.string())};
  // the best: the feasible evaluation of least objective, the first on a tie
  std::optional<std::size_t> best;
  std::size_t feasible = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i][feasible_at] != "1") continue;
    ++feasible;
    const double v = std::strtod(rows[i][objective_at].c_str(), nullptr);
    if (!best || v < std::strtod(rows[*best][objective_at].c_str(), nullptr)) best = i;
  }

  std::string header = fmt::format("<h1>Tune {}</h1>\n", Html(name));
  header += fmt::format("<p>{} evaluations, {} feasible; {}.</p>\n", rows.size(), feasible,
                        finished ? "<span class=\"ok\">finished</span> (<code>best.yaml</code>)"
                                 : "<span class=\"bad\">not finished</span> (no "
                                   "<code>best.yaml</code>: continue with <code>--resume</code>)");
  std::string nav =
      NavItem("best", "Best") + NavItem("plots", "Convergence") + NavItem("history", "History");
  std::string body = "<section id=\"best\">\n<h2>Best</h2>\n";
  if (finished) {
    body +=
        "<p>The overrides (<code>--set</code>'s), the objective on the study tuned on, on "
        "the held-out study, and of both untuned:</p>\n<pre>" +
        Html(best_yaml) + "</pre>\n";
  } else if (best) {
    body += fmt::format("<p>So far: evaluation {}, objective {}.</p>\n", Html(rows[*best][0]),
                        Html(rows[*best][objective_at]));
  } else {
    body += "<p class=\"bad\">No feasible evaluation yet.</p>\n";
  }
  body += "</section>\n";
  body += ImageSection(dir / "plots", "Convergence", "plots", images,
                       "No plot in this folder (it needs Debian's python3-matplotlib).");
  body +=
      "<section id=\"history\">\n<h2>History</h2>\n<p>Every evaluation in the order NLopt "
      "asked (<code>history.csv</code>); the best is bold, infeasible ones are marked.</p>\n"
      "<div class=\"scroll\"><table>\n<thead><tr>";
  for (const std::string& c : columns) body += fmt::format("<th><code>{}</code></th>", Html(c));
  body += "</tr></thead>\n<tbody>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const bool is_best = best && *best == i;
    body += is_best                       ? "<tr class=\"ok\">"
            : rows[i][feasible_at] == "1" ? "<tr>"
                                          : "<tr class=\"bad\">";
    for (std::size_t k = 0; k < rows[i].size(); ++k) {
      const std::string& t = rows[i][k];
      char* end = nullptr;
      const double v = std::strtod(t.c_str(), &end);
      const bool number = !t.empty() && end == t.c_str() + t.size() && k > 1;
      body += "<td>" +
              (number && t.find_first_of(".eE") != std::string::npos ? Cell(Json(v)) : Html(t)) +
              "</td>";
    }
    body += "</tr>\n";
  }
  body += "</tbody>\n</table></div>\n</section>\n";
  return Page(fmt::format("twistbench: tune {}", name), header, nav, body);
}

}  // namespace

std::string ReportHtml(const fs::path& dir, FolderKind& kind, int& images, std::string& error) {
  images = 0;
  error.clear();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    error = fmt::format("{}: no such folder", dir.string());
    return "";
  }
  if (fs::is_regular_file(dir / "metrics.json", ec)) {
    kind = FolderKind::kRun;
  } else if (fs::is_regular_file(dir / "summary.json", ec)) {
    kind = FolderKind::kStudy;
  } else if (fs::is_regular_file(dir / "compare.json", ec)) {
    kind = FolderKind::kCompare;
  } else if (fs::is_regular_file(dir / "history.csv", ec) &&
             fs::is_regular_file(dir / "fingerprint.txt", ec)) {
    kind = FolderKind::kTune;
  } else {
    error = fmt::format(
        "{}: not a run, study, comparison or tune folder (no metrics.json, summary.json, "
        "compare.json or history.csv)",
        dir.string());
    return "";
  }
  try {
    switch (kind) {
      case FolderKind::kRun:
        return RunReport(dir, images);
      case FolderKind::kStudy:
        return StudyReport(dir, images);
      case FolderKind::kCompare:
        return CompareReportHtml(dir);
      case FolderKind::kTune:
        return TuneReportHtml(dir, images);
    }
  } catch (const Failure& f) {
    error = f.message;
  } catch (const std::exception& e) {  // a JSON type error, a folder that cannot be listed
    error = fmt::format("{}: {}", dir.string(), e.what());
  }
  images = 0;
  return "";
}

ReportResult WriteReport(const fs::path& dir, const fs::path& out) {
  ReportResult result;
  result.file = out.empty() ? dir / "report.html" : out;
  // a page goes to an .html file: never over a scenario, a log or anything else named by mistake
  if (const std::string ext = result.file.extension().string(); ext != ".html" && ext != ".htm") {
    result.error = fmt::format("{}: a page is written to an .html file", result.file.string());
    result.bad_input = true;
    return result;
  }
  const std::string html = ReportHtml(dir, result.kind, result.images, result.error);
  if (!result.error.empty()) {
    result.bad_input = true;
    return result;
  }
  if (std::string err = CreateFolderAbove(result.file); !err.empty()) {
    result.error = err;
    return result;
  }
  result.error = WriteFileAtomically(result.file, html);
  return result;
}

}  // namespace twistbench::report
