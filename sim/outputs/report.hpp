#pragma once
/// `twistbench report DIR` (library twistbench::sim_report): one static HTML page for a run,
/// study, comparison or tune folder, written from the folder's own files. The PNG files (plots,
/// snapshots) are embedded as data URIs, so the page is one self-contained file: no network, no
/// server, no script. Plain semantic HTML and a small stylesheet that reflows to a phone's width
/// (docs/report.md).

#include <filesystem>
#include <string>

namespace twistbench::report {

/// What a folder holds, told by its files.
enum class FolderKind {
  kRun,      ///< metrics.json, scenario.yaml (and log.csv, plots/, snapshots/): `run`
  kStudy,    ///< summary.json, results.csv (and plots/): `batch`, `merge`
  kCompare,  ///< compare.json: `compare`
  kTune,     ///< history.csv and fingerprint.txt (and best.yaml, plots/): `tune`
};

/// "run", "study", "compare", "tune".
const char* FolderKindName(FolderKind kind);

struct ReportResult {
  std::string error;       ///< empty on success, else what went wrong, naming the file
  bool bad_input = false;  ///< the folder is not one a report is made of, or its files are
                           ///< malformed (exit 2); else a write error (exit 1)
  FolderKind kind = FolderKind::kRun;
  std::filesystem::path file;  ///< the page written
  int images = 0;              ///< PNG files embedded in it
};

/// The page of `dir`, the kind told by its files (metrics.json: a run; summary.json: a study;
/// compare.json: a comparison; history.csv with fingerprint.txt: a tune, finished or not). `images`
/// counts the PNG files embedded. On failure returns an empty string with `error` naming the file
/// (and, for malformed JSON, its line and column).
std::string ReportHtml(const std::filesystem::path& dir, FolderKind& kind, int& images,
                       std::string& error);

/// Writes ReportHtml(dir) atomically to `out` (empty: DIR/report.html), which must end in .html or
/// .htm (else bad input, nothing written).
ReportResult WriteReport(const std::filesystem::path& dir, const std::filesystem::path& out = {});

/// `bytes` in base64 (RFC 4648, with padding), as a data URI carries them.
std::string Base64(std::string_view bytes);

}  // namespace twistbench::report
