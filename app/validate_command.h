#pragma once
/// `bubbles validate CASE [options] [--json]`, `bubbles validate --list` and
/// `bubbles validate --all [--quick] [--report DIR] [--json]` (app/validation_report.h).
#include <map>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace bubbles {

/// Every option name (without dashes) that some registered case accepts, plus the
/// names reserved for the cases of later issues; `validate` offers each as `--NAME V`.
std::vector<std::string> validate_option_names();

/// Runs case `name` with `given` options (name without dashes -> value text). Throws
/// InputError for an unknown case or for an option the case does not accept (naming
/// the flag and the accepted ones). Returns the case's JSON object.
nlohmann::json run_validation_case(const std::string& name, const std::map<std::string, std::string>& given);

/// The registered cases as text ("name  summary  [--opt ...]" per line), or as a JSON
/// array of {name, summary, options} when `json`.
std::string validation_case_list(bool json);

/// Whether a case called `name` is registered (sim/'s or the renderer's).
bool validation_case_exists(const std::string& name);

/// What `validate --all` was asked for.
struct ValidateAllOptions {
  bool quick = false;        ///< the quick plan (minutes) instead of the full one
  std::string report_dir;    ///< write DIR/validation.md, DIR/validation/ when not empty
  bool json = false;         ///< stdout: one JSON object of all results instead of the summary table
  std::string command;       ///< the command line, for the report's header
  std::string version;       ///< bubbles version
  std::string source_dir;    ///< source tree whose .git names the commit ("" when unknown)
};

/// Runs the plan of `validate --all` (progress on stderr), writes the report when asked,
/// prints the summary table (or the JSON) on stdout and each failure on stderr. Returns
/// the exit code: 0 when every run finished and every gate held, else 1. Throws
/// WriteError when the report folder cannot be written (checked before any run).
int run_validate_all(const ValidateAllOptions& options);

/// A JSON object as human-readable "key: value" lines (nested values as compact JSON).
std::string key_value_lines(const nlohmann::json& object);

}  // namespace bubbles
