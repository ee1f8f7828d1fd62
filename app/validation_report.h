#pragma once
/// `bubbles validate --all [--quick] [--report DIR]`: the plan of validation runs (data),
/// the runner that executes it, and the writers of the generated report
/// (DIR/validation.md, DIR/validation/<entry>.png, DIR/validation/results.json).
/// The writers take results only, so tests feed them fake ones.
#include <functional>
#include <limits>
#include <map>
#include <ostream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace bubbles {

/// Options of one run of a case: flag name without dashes -> value text (`--res 100`).
using CaseOptions = std::map<std::string, std::string>;

/// One metric a plan entry shows: a field of the case's JSON output.
struct ReportMetric {
  std::string field;     ///< JSON field; dots descend into objects ("fields.velocity.max_rel_diff")
  std::string label;     ///< column header with its unit ("area loss %")
  bool error = true;     ///< an error measure: convergence orders are computed for it
  bool plotted = false;  ///< drawn in the plot (the headline, the first metric, always is)
  double scale = 1.0;    ///< shown (tables, plot) as value * scale (100: a fraction shown in %)
};

/// A bound on one metric (raw JSON units, not scaled): lo <= v <= hi, v = |value| when
/// `absolute`; booleans read as 1 (true) / 0. A gate must hold in every mode and fails the
/// command; a target is reported as met / not met only.
struct ReportBound {
  std::string metric;  ///< JSON field, as ReportMetric::field
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool absolute = false;
  CaseOptions where;   ///< applies to the runs whose options contain all of these; empty: every run
  bool gate = false;
  std::string text;    ///< human form of the bound ("≤ 1 %")
};

/// What a plan entry's plot draws.
enum class ReportPlot {
  ErrorAgainstSeconds,    ///< plotted metrics against the run's seconds (log-log where all > 0)
  ErrorAgainstParameter,  ///< plotted metrics against the parameter value
  ArraysAgainstRes,       ///< per run, array field plot_y against array field plot_x
  None,
};

/// One case of the plan with its runs in quick and full mode and how to show them.
struct PlanEntry {
  std::string id;                 ///< unique, file-name safe: the plot is validation/<id>.png
  std::string case_name;          ///< registered case (`bubbles validate --list`)
  std::string title;              ///< section heading
  std::string measures;           ///< one line: what it measures
  std::string reference;          ///< one line: the published reference
  std::string reference_section;  ///< section of validation-data.md ("§1"), "" when none
  std::string parameter;          ///< option varied along a sequence ("res"); "" for none
  bool parameter_is_resolution = true;  ///< convergence orders are measured along `parameter`
  std::vector<ReportMetric> metrics;    ///< shown columns; the first is the headline
  std::vector<ReportBound> bounds;      ///< targets and gates
  ReportPlot plot = ReportPlot::ErrorAgainstSeconds;
  std::string plot_x, plot_y;           ///< array fields for ReportPlot::ArraysAgainstRes
  std::string plot_x_label, plot_y_label;
  std::string subtable;                 ///< array field of objects shown as a table ("cases"), or ""
  std::vector<std::string> subtable_columns;
  /// An InputError whose message contains this text skips the run instead of failing it
  /// ("Vulkan": no Vulkan device); "" never skips.
  std::string skip_on_input_error;
  std::string skip_reason;              ///< the note of such a skip ("no Vulkan device")
  std::vector<CaseOptions> quick, full; ///< the runs of each mode, in order
};

/// The fixed plan of `validate --all`: every case with its runs in both modes.
std::vector<PlanEntry> validation_plan();

/// How one run ended.
enum class RunStatus { Ok, Failed, Skipped };

/// One executed (or skipped) run of a plan entry.
struct RunRecord {
  std::string entry_id;
  CaseOptions options;
  RunStatus status = RunStatus::Ok;
  std::string note;           ///< why it failed or was skipped
  nlohmann::json output;      ///< the case's JSON (null when it threw or was skipped)
  double wall_seconds = 0;    ///< measured around the call (s)
};

/// Where and how a report was made (the markdown's header).
struct ReportInfo {
  std::string command;        ///< command line that generated it
  bool quick = false;
  std::string date_utc;       ///< "YYYY-MM-DD HH:MM:SS UTC"
  std::string version;        ///< bubbles version
  std::string commit;         ///< source commit, "" when unknown
  std::string cpu_model;      ///< /proc/cpuinfo "model name", "" when unknown
  int cores = 0;              ///< hardware threads
  std::string load_average;   ///< /proc/loadavg at start (1, 5, 15 min), "" when unknown
  double total_seconds = 0;   ///< wall time of the whole plan (s)
};

/// A plan with its runs (in plan order, each entry's runs of the chosen mode) and header.
struct ValidationResults {
  std::vector<PlanEntry> plan;
  std::vector<RunRecord> runs;
  ReportInfo info;
};

/// Runs one case: name, options -> its JSON. Throws as run_validation_case does.
using CaseRunner = std::function<nlohmann::json(const std::string&, const CaseOptions&)>;
/// Whether a case of that name is registered.
using CaseExists = std::function<bool(const std::string&)>;

/// Runs the quick or full runs of `plan` in order with `run`, one progress line per run on
/// `progress` ("[3/27] zalesak --res 100 --method pls … 1.7 s"). A case not registered,
/// or an InputError matching the entry's skip_on_input_error, gives a Skipped record; any
/// other exception or a non-finite headline metric a Failed one. Never throws for a run.
std::vector<RunRecord> run_validation_plan(const std::vector<PlanEntry>& plan, bool quick, const CaseRunner& run,
                                           const CaseExists& exists, std::ostream& progress);

/// The runs of `plan` in a mode as flags: "--res 100 --method pls".
std::string case_flags(const CaseOptions& options);

/// Value of `field` (dotted path) in a case's output as a number: booleans 1/0; NaN when
/// missing, null or not a number.
double metric_value(const nlohmann::json& output, const std::string& field);

/// Convergence order between two resolutions, p = log(e_coarse/e_fine) / log(res_fine/res_coarse),
/// of the errors' magnitudes; NaN when an error is zero or not finite, or res_fine == res_coarse.
double convergence_order(double e_coarse, double e_fine, double res_coarse, double res_fine);

/// A measured order between two successive runs of one setting of an entry.
struct MeasuredOrder {
  std::string metric;         ///< metric field
  std::string setting;        ///< the options other than the parameter ("method pls"), "" when none
  double res_coarse = 0, res_fine = 0;
  double order = 0;           ///< NaN when undefined
  size_t fine_run = 0;        ///< index into the runs given (the finer run)
};

/// Orders of every error metric of `entry` along its parameter, between successive Ok runs
/// (sorted by parameter) of each setting; none when the parameter is not a resolution.
std::vector<MeasuredOrder> measured_orders(const PlanEntry& entry, const std::vector<const RunRecord*>& runs);

/// Result of one bound over an entry's runs.
struct BoundResult {
  const ReportBound* bound = nullptr;
  std::vector<size_t> runs;   ///< indices (into the runs given) of the Ok runs it applies to
  bool met = true;            ///< it held on every such run (false when a value was not finite)
  double shown = 0;           ///< value shown: that of the first run failing it, else of the last run
  double seconds = 0;         ///< sum of those runs' seconds
};

/// Evaluates every bound of `entry` on `runs` (that entry's records).
std::vector<BoundResult> check_bounds(const PlanEntry& entry, const std::vector<const RunRecord*>& runs);

/// One line per failure: each Failed run and each gate not held. Empty: the command passes.
std::vector<std::string> validation_failures(const ValidationResults& results);

/// The summary table (markdown): case, setting, headline error, target, met, seconds.
std::string validation_summary_table(const ValidationResults& results);

/// The whole report DIR/validation.md. `plot_notes`: entry id -> "" when its plot
/// validation/<id>.png was made, else why not (entries absent: no plot made).
std::string validation_markdown(const ValidationResults& results, const std::map<std::string, std::string>& plot_notes);

/// All results as one JSON object: header, mode, plan entries (with bounds and their
/// results, orders), every run's options, status and output, failures, pass.
nlohmann::json validation_results_json(const ValidationResults& results);

/// The plot's data file for gnuplot: one block per series (separated by two blank lines),
/// "x y" per line. Sets *series_titles to each block's title. Empty when nothing to plot.
std::string gnuplot_data(const PlanEntry& entry, const std::vector<const RunRecord*>& runs,
                         std::vector<std::string>* series_titles);

/// A gnuplot script drawing `data_path` (gnuplot_data) into the PNG `png_path`, about
/// 480x320 pixels (pngcairo, else png), log axes where every value is positive.
std::string gnuplot_script(const PlanEntry& entry, const std::vector<const RunRecord*>& runs,
                           const std::string& data_path, const std::string& png_path);

/// Whether an executable `gnuplot` is on PATH.
bool gnuplot_on_path();

/// Runs gnuplot on the entry's plot in a fresh temporary folder and returns the PNG's
/// bytes; throws std::runtime_error (with gnuplot's messages) when it fails.
std::string render_plot_png(const PlanEntry& entry, const std::vector<const RunRecord*>& runs);

/// Writes DIR/validation.md, DIR/validation/<id>.png (when gnuplot is on PATH) and
/// DIR/validation/results.json, each atomically (sim/io/atomic_file.h). Throws WriteError.
void write_validation_report(const ValidationResults& results, const std::string& dir);

/// The records of one entry, in order.
std::vector<const RunRecord*> entry_runs(const ValidationResults& results, const std::string& entry_id);

/// Commit of the source tree at `source_dir` from its .git folder (HEAD, the ref it names,
/// packed-refs), without running git; "" when not found.
std::string source_commit(const std::string& source_dir);

/// Header facts of this machine and moment: date (UTC), CPU model, cores, load average.
ReportInfo machine_report_info();

}  // namespace bubbles
