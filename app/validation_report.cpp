#include "app/validation_report.h"

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include "app/shell.h"
#include "sim/core/error.h"
#include "sim/core/timer.h"
#include "sim/io/atomic_file.h"

namespace bubbles {

// ---- The plan --------------------------------------------------------------------------

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ReportBound at_most(std::string metric, double hi, std::string text, bool gate, CaseOptions where = {},
                    bool absolute = true) {
  ReportBound b;
  b.metric = std::move(metric);
  b.hi = hi;
  b.text = std::move(text);
  b.gate = gate;
  b.where = std::move(where);
  b.absolute = absolute;
  return b;
}

ReportBound at_least(std::string metric, double lo, std::string text, bool gate, CaseOptions where = {}) {
  ReportBound b;
  b.metric = std::move(metric);
  b.lo = lo;
  b.text = std::move(text);
  b.gate = gate;
  b.where = std::move(where);
  return b;
}

// Runs of one option over `values`, every other option as in `fixed`.
std::vector<CaseOptions> sweep(const std::string& key, const std::vector<std::string>& values, const CaseOptions& fixed = {}) {
  std::vector<CaseOptions> runs;
  for (const std::string& v : values) {
    CaseOptions o = fixed;
    o[key] = v;
    runs.push_back(o);
  }
  return runs;
}

std::vector<CaseOptions> concat(std::vector<CaseOptions> a, const std::vector<CaseOptions>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

std::vector<PlanEntry> validation_plan() {
  std::vector<PlanEntry> plan;

  {
    PlanEntry e;
    e.id = "zalesak";
    e.case_name = "zalesak";
    e.title = "Zalesak's slotted disk";
    e.measures = "one revolution of a slotted disk in rigid rotation: shape error (L1 of H(φ) − H(exact), area units) and area loss";
    e.reference = "Enright et al. 2002 (JCP 183:83–116): the exact disk; particle level set against level set alone";
    e.reference_section = "§1";
    e.parameter = "res";
    e.metrics = {{"shape_error", "shape error", true, false, 1.0},
                 {"area_loss_percent", "area loss %", true, false, 1.0}};
    e.bounds = {at_most("area_loss_percent", 1.0, "area loss ≤ 1 % at res 100", false, {{"res", "100"}})};
    e.full = concat(sweep("res", {"50", "100", "200"}, {{"method", "ls"}}), sweep("res", {"50", "100", "200"}, {{"method", "pls"}}));
    e.quick = sweep("res", {"50", "100"}, {{"method", "pls"}});
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "deformation";
    e.case_name = "deformation";
    e.title = "LeVeque's 3D deformation";
    e.measures = "a sphere stretched by a time-reversed vortex field and brought back at t = T = 3: volume loss";
    e.reference = "LeVeque 1996, Enright et al. 2002: the sphere returns to its start at t = T (grid 100³ in the original)";
    e.reference_section = "§2";
    e.parameter = "res";
    e.metrics = {{"volume_loss_percent", "volume loss % at T", true, false, 1.0},
                 {"volume_half_percent", "volume loss % at T/2", false, false, 1.0},
                 {"shape_error", "shape error (m³)", true, false, 1.0}};
    e.bounds = {at_most("volume_loss_percent", 3.0, "volume loss ≤ 3 % at res 100", false, {{"res", "100"}})};
    e.full = sweep("res", {"32", "64", "100"}, {{"method", "pls"}});
    e.quick = sweep("res", {"32"}, {{"method", "pls"}});
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "dambreak";
    e.case_name = "dambreak";
    e.title = "Dam break";
    e.measures = "surge front of a collapsing water column against the experiment, T ≤ 3 (with the searched time shift)";
    e.reference = "Martin & Moyce 1952 (Phil. Trans. R. Soc. A 244:312–324), front Z(T)";
    e.reference_section = "§4";
    e.parameter = "res";
    e.metrics = {{"max_rel_error", "max error % (shifted)", true, false, 100.0},
                 {"max_rel_error_unshifted", "max error % (unshifted)", true, false, 100.0},
                 {"time_shift", "shift (T)", false, false, 1.0},
                 {"volume_drift_percent", "volume drift %", false, false, 1.0}};
    e.bounds = {at_most("max_rel_error", 0.05, "max error ≤ 5 %", false)};
    e.full = sweep("res", {"24", "48", "96"});
    e.quick = sweep("res", {"24", "48"});
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "hydrostatic";
    e.case_name = "hydrostatic";
    e.title = "Hydrostatic tank";
    e.measures = "water at rest in a tank for 1 s: spurious velocity and pressure error against ρ g (H − y)";
    e.reference = "analytic: u = 0, p = ρ g (H − y)";
    e.reference_section = "§9";
    e.parameter = "res";
    e.metrics = {{"max_velocity", "max |u| (m/s)", true, false, 1.0},
                 {"pressure_rel_error", "pressure error / ρgH", true, false, 1.0},
                 {"volume_drift_percent", "volume drift %", false, false, 1.0}};
    e.bounds = {at_most("max_velocity", 1e-4, "max |u| ≤ 1e-4 m/s", true)};
    e.full = sweep("res", {"16", "32"});
    e.quick = e.full;
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "still-column";
    e.case_name = "still-column";
    e.title = "Two-phase column at rest";
    e.measures = "flat water/air interface at rest, density ratio 1000: spurious velocity after 1 s";
    e.reference = "analytic: the two-phase column must stay at rest (spurious velocity → 0 as the solver converges)";
    e.reference_section = "§9";
    e.parameter = "res";
    e.metrics = {{"max_velocity", "max |u| at 1 s (m/s)", true, false, 1.0},
                 {"max_velocity_any_step", "max |u| any step (m/s)", true, false, 1.0}};
    e.bounds = {at_most("max_velocity", 1e-4, "max |u| ≤ 1e-4 m/s", true)};
    e.full = sweep("res", {"16", "32"}, {{"ratio", "1000"}});
    e.quick = e.full;
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "hysing-1";
    e.case_name = "hysing";
    e.title = "Rising bubble, Hysing et al. 2009, case 1";
    e.measures = "2D bubble rising to t = 3 (ratio 10, Re 35, Eo 10): max rise velocity, min circularity, centroid at t = 3";
    e.reference = "TP2D (Hysing et al. 2009, IJNMF 60:1259–1288): v_max 0.2417, c_min 0.9013, y_c(3) 1.0813";
    e.reference_section = "§3";
    e.parameter = "res";
    e.metrics = {{"v_max_rel_error", "v_max error %", true, true, 100.0},
                 {"c_min_rel_error", "c_min error %", true, true, 100.0},
                 {"yc_t3_rel_error", "y_c(3) error %", true, true, 100.0},
                 {"area_drift_max", "area drift %", false, false, 100.0}};
    e.bounds = {at_most("v_max_rel_error", 0.02, "v_max within 2 % at res 80", false, {{"res", "80"}}),
                at_most("c_min_rel_error", 0.01, "c_min within 1 % at res 80", false, {{"res", "80"}}),
                at_most("yc_t3_rel_error", 0.01, "y_c(3) within 1 % at res 80", false, {{"res", "80"}})};
    e.full = sweep("res", {"20", "40", "80"}, {{"case", "1"}});
    e.quick = sweep("res", {"20"}, {{"case", "1"}});
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "hysing-2";
    e.case_name = "hysing";
    e.title = "Rising bubble, Hysing et al. 2009, case 2";
    e.measures = "the same bubble at density ratio 1000, viscosity ratio 100: must run to t = 3; area drift of the bubble";
    e.reference = "Hysing et al. 2009 test case 2 (the reference data file gives no case-2 numbers)";
    e.reference_section = "§3";
    e.parameter = "res";
    e.metrics = {{"area_drift_max", "area drift %", true, false, 100.0},
                 {"v_max", "v_max", false, false, 1.0},
                 {"c_min", "c_min", false, false, 1.0},
                 {"yc_t3", "y_c(3)", false, false, 1.0}};
    e.full = sweep("res", {"20", "40"}, {{"case", "2"}});
    e.quick = sweep("res", {"20"}, {{"case", "2"}});
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "advection-order";
    e.case_name = "advection-order";
    e.title = "Advection order";
    e.measures = "quarter turn of a smooth Gaussian bump in rigid rotation at 32, 64, 128 cells: measured order of the L1 error";
    e.reference = "Selle et al. 2008: semi-Lagrangian ≈ 1, BFECC/MacCormack ≈ 2";
    e.reference_section = "§9";
    e.parameter = "scheme";
    e.parameter_is_resolution = false;
    e.metrics = {{"order", "order (64→128)", false, false, 1.0},
                 {"order_coarse", "order (32→64)", false, false, 1.0},
                 {"l1_error", "L1 error at 32 / 64 / 128", false, false, 1.0}};
    e.bounds = {at_least("order", 1.8, "MacCormack order ≥ 1.8", true, {{"scheme", "maccormack"}})};
    ReportBound sl = at_least("order", 0.8, "semi-Lagrangian order ≈ 1 (0.8–1.2)", false, {{"scheme", "sl"}});
    sl.hi = 1.2;
    e.bounds.push_back(sl);
    e.plot = ReportPlot::ArraysAgainstRes;
    e.plot_x = "res";
    e.plot_y = "l1_error";
    e.plot_x_label = "cells";
    e.plot_y_label = "L1 error";
    e.full = sweep("scheme", {"sl", "maccormack"});
    e.quick = e.full;
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "terminal-velocity";
    e.case_name = "terminal-velocity";
    e.title = "Terminal rise velocity of a bubble";
    e.measures = "one SPH bubble rising in still water, two-way coupled: lab rise speed against the published one";
    e.reference = "Clift, Grace & Weber 1978 (table at 2, 3, 5 mm; Grace et al. 1976 correlation elsewhere, contaminated water)";
    e.reference_section = "§5";
    e.parameter = "diameter-mm";
    e.parameter_is_resolution = false;
    e.metrics = {{"rel_error", "rel. error %", true, false, 100.0},
                 {"velocity_m_s", "velocity (m/s)", false, false, 1.0},
                 {"reference_m_s", "reference (m/s)", false, false, 1.0}};
    e.bounds = {at_most("rel_error", 0.10, "contaminated: within 10 %", false, {{"water", "contaminated"}})};
    e.plot = ReportPlot::ErrorAgainstParameter;
    e.full = concat(sweep("diameter-mm", {"1", "2", "3", "5", "7", "10"}, {{"water", "contaminated"}}),
                    sweep("diameter-mm", {"2", "3", "5"}, {{"water", "clean"}}));
    e.quick = sweep("diameter-mm", {"2", "5"}, {{"water", "contaminated"}});
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "zigzag";
    e.case_name = "zigzag";
    e.title = "Bubble pair with vorticity confinement";
    e.measures = "a bubble pair rising with SPH vorticity confinement (Hong et al. 2008 eq. 7) on and off: lateral RMS ratio, dominant frequencies";
    e.reference = "Wu & Gharib 2002 (Phys. Fluids 14 L49): bubbles above ~1.5 mm zigzag or spiral; Hong et al. 2008 eq. (7)";
    e.reference_section = "§5, §7";
    e.parameter = "diameter-mm";
    e.parameter_is_resolution = false;
    e.metrics = {{"rms_ratio", "rms ratio on/off", false, false, 1.0},
                 {"dominant_frequency_hz_on", "f on (Hz)", false, false, 1.0},
                 {"dominant_frequency_hz_off", "f off (Hz)", false, false, 1.0},
                 {"meander_ratio", "meander ratio", false, false, 1.0}};
    e.bounds = {at_least("rms_ratio", 2.0, "on clearly above off (rms ratio ≥ 2)", false)};
    e.full = {{{"diameter-mm", "3"}}};
    // Quick: a shallower tank (32 cells, not 48). At 24 cells the window is too short to resolve
    // the frequency (on 3.3 Hz, off 3.3 Hz); at 32: on 8.8 Hz, off 2.2 Hz (drift), rms ratio 14.7.
    e.quick = {{{"diameter-mm", "3"}, {"depth-cells", "32"}}};
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "coupling-momentum";
    e.case_name = "coupling-momentum";
    e.title = "Momentum of the bubble/grid exchange";
    e.measures = "bubble momentum + impulse handed to the grid over 100 grid steps, gravity and buoyancy off: relative change";
    e.reference = "exact conservation (Hong et al. 2008 §3.3: the reactions are the bubbles' forces with the sign flipped)";
    e.parameter = "res";
    e.metrics = {{"rel_change", "rel. change", true, false, 1.0},
                 {"grid_momentum_change_rel", "grid momentum change (rel.)", false, false, 1.0}};
    e.bounds = {at_most("rel_change", 1e-6, "rel. change ≤ 1e-6", true)};
    e.full = sweep("res", {"16"});
    e.quick = e.full;  // at 8 cells the wall bubbles' stencils touch the walls: rel_change 0.15, not meaningful
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "render-csg";
    e.case_name = "render-csg";
    e.title = "Renderer: CSG of water minus bubbles";
    e.measures = "depth and mask of every primary ray through the Embree CSG scene against an exact ray/CSG computation";
    e.reference = "analytic: exact sphere intervals in double (render/analytic/), never the grid";
    e.parameter = "res";
    e.metrics = {{"depth_rel_error_p999", "depth error p99.9", true, false, 1.0},
                 {"mask_mismatch_fraction", "mask mismatch", true, false, 1.0},
                 {"depth_rel_error_max", "depth error max", false, false, 1.0},
                 {"pass", "pass", false, false, 1.0}};
    e.bounds = {at_least("pass", 1.0, "pass (p99.9 ≤ 1e-4, mismatch ≤ 0.1 %, only at silhouettes)", true),
                at_most("depth_rel_error_p999", 1e-4, "depth p99.9 ≤ 1e-4", false),
                at_most("mask_mismatch_fraction", 1e-3, "mask mismatch ≤ 0.1 %", false)};
    e.full = sweep("res", {"64", "128"});
    e.quick = sweep("res", {"64"}, {{"width", "320"}, {"height", "180"}});
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "parity";
    e.case_name = "parity";
    e.title = "CPU against Vulkan";
    e.measures = "the small rising-bubbles scene stepped 10 grid steps on the cpu and vulkan backends: max relative difference";
    e.reference = "the CPU backend (the Vulkan kernels repeat its operations in its order)";
    e.parameter = "steps";
    e.parameter_is_resolution = false;
    e.metrics = {{"max_rel_diff", "max rel. diff", true, false, 1.0},
                 {"fields.velocity.max_rel_diff", "velocity", false, false, 1.0},
                 {"fields.level_set.max_rel_diff", "level set (dx)", false, false, 1.0},
                 {"fields.bubble_positions.max_rel_diff", "bubbles (dx)", false, false, 1.0},
                 {"cpu_step_seconds", "cpu s/step", false, false, 1.0},
                 {"vulkan_step_seconds", "vulkan s/step", false, false, 1.0}};
    e.bounds = {at_most("max_rel_diff", 1e-4, "max rel. diff ≤ 1e-4", true)};
    e.plot = ReportPlot::None;
    e.skip_on_input_error = "Vulkan";
    e.skip_reason = "no Vulkan device";
    e.full = {{{"steps", "10"}}};
    e.quick = e.full;
    plan.push_back(e);
  }
  {
    PlanEntry e;
    e.id = "stress";
    e.case_name = "stress";
    e.title = "Hard cases";
    e.measures = "the hard-case matrix (ratio 1000, maximum CFL, 100 000 bubbles in a cell, corners, obstacles, empty and full domains, strong cohesion, extreme radii): every case finishes without NaN, volume drift ≤ 1 %";
    e.reference = "issue 8's hard-case matrix (no published data)";
    e.parameter = "";
    e.parameter_is_resolution = false;
    e.metrics = {{"pass", "pass", false, false, 1.0}};
    e.bounds = {at_least("pass", 1.0, "every hard case passes", true)};
    e.plot = ReportPlot::None;
    e.subtable = "cases";
    e.subtable_columns = {"name", "finished", "nan_seen", "max_kinetic_energy", "volume_drift_percent", "pass"};
    e.full = {CaseOptions{}};
    e.quick = e.full;
    plan.push_back(e);
  }
  return plan;
}

// ---- Evaluation ------------------------------------------------------------------------

namespace {

const nlohmann::json* find_field(const nlohmann::json& output, const std::string& field) {
  const nlohmann::json* j = &output;
  std::stringstream path(field);
  for (std::string part; std::getline(path, part, '.');) {
    if (!j->is_object()) return nullptr;
    auto it = j->find(part);
    if (it == j->end()) return nullptr;
    j = &*it;
  }
  return j;
}

double run_seconds(const RunRecord& r) {
  const double s = metric_value(r.output, "seconds");
  return std::isfinite(s) ? s : r.wall_seconds;
}

// The options of `o` other than `parameter`, and only those that vary over `all`.
std::string setting_of(const CaseOptions& o, const std::string& parameter, const std::vector<const RunRecord*>& all) {
  std::string s;
  for (const auto& [k, v] : o) {
    if (k == parameter) continue;
    bool varies = false;
    for (const RunRecord* r : all) {
      auto it = r->options.find(k);
      if (it == r->options.end() || it->second != v) varies = true;
    }
    if (!varies) continue;
    s += (s.empty() ? "" : " ") + k + " " + v;
  }
  return s;
}

double parameter_value(const CaseOptions& o, const std::string& parameter) {
  auto it = o.find(parameter);
  if (it == o.end()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  return end && *end == '\0' ? v : NAN;
}

bool applies(const ReportBound& b, const CaseOptions& o) {
  for (const auto& [k, v] : b.where) {
    auto it = o.find(k);
    if (it == o.end() || it->second != v) return false;
  }
  return true;
}

bool holds(const ReportBound& b, double v) {
  if (!std::isfinite(v)) return false;
  if (b.absolute) v = std::fabs(v);
  return v >= b.lo && v <= b.hi;
}

// How far inside the bound v is (negative: outside); -inf when not finite.
double margin(const ReportBound& b, double v) {
  if (!std::isfinite(v)) return -kInf;
  if (b.absolute) v = std::fabs(v);
  return std::min(b.hi - v, v - b.lo);
}

}  // namespace

std::string case_flags(const CaseOptions& options) {
  std::string s;
  for (const auto& [k, v] : options) s += (s.empty() ? "--" : " --") + k + " " + v;
  return s;
}

namespace {
// Flags for a table cell: "(defaults)" when a run sets none.
std::string flags_cell(const CaseOptions& options) { return options.empty() ? "(defaults)" : case_flags(options); }
}  // namespace

double metric_value(const nlohmann::json& output, const std::string& field) {
  const nlohmann::json* j = find_field(output, field);
  if (!j) return NAN;
  if (j->is_boolean()) return j->get<bool>() ? 1.0 : 0.0;
  if (j->is_number()) return j->get<double>();
  return NAN;
}

double convergence_order(double e_coarse, double e_fine, double res_coarse, double res_fine) {
  e_coarse = std::fabs(e_coarse);
  e_fine = std::fabs(e_fine);
  if (!(e_coarse > 0) || !(e_fine > 0) || !std::isfinite(e_coarse) || !std::isfinite(e_fine)) return NAN;
  if (!(res_coarse > 0) || !(res_fine > 0) || res_coarse == res_fine) return NAN;
  return std::log(e_coarse / e_fine) / std::log(res_fine / res_coarse);
}

std::vector<MeasuredOrder> measured_orders(const PlanEntry& entry, const std::vector<const RunRecord*>& runs) {
  std::vector<MeasuredOrder> orders;
  if (!entry.parameter_is_resolution || entry.parameter.empty()) return orders;
  // Settings in order of first appearance; runs of each sorted by the parameter.
  std::vector<std::string> settings;
  std::map<std::string, std::vector<size_t>> members;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (runs[i]->status != RunStatus::Ok || !std::isfinite(parameter_value(runs[i]->options, entry.parameter))) continue;
    const std::string s = setting_of(runs[i]->options, entry.parameter, runs);
    if (!members.count(s)) settings.push_back(s);
    members[s].push_back(i);
  }
  for (const std::string& s : settings) {
    std::vector<size_t>& m = members[s];
    std::stable_sort(m.begin(), m.end(), [&](size_t a, size_t b) {
      return parameter_value(runs[a]->options, entry.parameter) < parameter_value(runs[b]->options, entry.parameter);
    });
    for (const ReportMetric& metric : entry.metrics) {
      if (!metric.error) continue;
      for (size_t k = 1; k < m.size(); ++k) {
        MeasuredOrder o;
        o.metric = metric.field;
        o.setting = s;
        o.res_coarse = parameter_value(runs[m[k - 1]]->options, entry.parameter);
        o.res_fine = parameter_value(runs[m[k]]->options, entry.parameter);
        o.order = convergence_order(metric_value(runs[m[k - 1]]->output, metric.field),
                                    metric_value(runs[m[k]]->output, metric.field), o.res_coarse, o.res_fine);
        o.fine_run = m[k];
        orders.push_back(o);
      }
    }
  }
  return orders;
}

std::vector<BoundResult> check_bounds(const PlanEntry& entry, const std::vector<const RunRecord*>& runs) {
  std::vector<BoundResult> results;
  for (const ReportBound& b : entry.bounds) {
    BoundResult r;
    r.bound = &b;
    double worst = kInf;
    for (size_t i = 0; i < runs.size(); ++i) {
      if (runs[i]->status != RunStatus::Ok || !applies(b, runs[i]->options)) continue;
      r.runs.push_back(i);
      r.seconds += run_seconds(*runs[i]);
      const double v = metric_value(runs[i]->output, b.metric);
      if (!holds(b, v)) r.met = false;
      // Shown: the run closest to failing (the worst one when it failed).
      if (r.runs.size() == 1 || margin(b, v) < worst) {
        worst = margin(b, v);
        r.shown = v;
      }
    }
    results.push_back(r);
  }
  return results;
}

std::vector<const RunRecord*> entry_runs(const ValidationResults& results, const std::string& entry_id) {
  std::vector<const RunRecord*> runs;
  for (const RunRecord& r : results.runs)
    if (r.entry_id == entry_id) runs.push_back(&r);
  return runs;
}

std::vector<std::string> validation_failures(const ValidationResults& results) {
  std::vector<std::string> failures;
  for (const PlanEntry& e : results.plan) {
    const std::vector<const RunRecord*> runs = entry_runs(results, e.id);
    for (const RunRecord* r : runs)
      if (r->status == RunStatus::Failed)
        failures.push_back(e.id + " " + case_flags(r->options) + ": run failed: " + r->note);
    for (const BoundResult& b : check_bounds(e, runs))
      if (b.bound->gate && !b.met) {
        std::ostringstream s;
        s << e.id << ": gate failed: " << b.bound->text << " (" << b.bound->metric << " = " << b.shown << ")";
        failures.push_back(s.str());
      }
  }
  return failures;
}

// ---- The runner ------------------------------------------------------------------------

namespace {

std::string format_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, s < 10 ? "%.2f s" : "%.1f s", s);
  return buf;
}

}  // namespace

std::vector<RunRecord> run_validation_plan(const std::vector<PlanEntry>& plan, bool quick, const CaseRunner& run,
                                           const CaseExists& exists, std::ostream& progress) {
  size_t total = 0;
  for (const PlanEntry& e : plan) total += (quick ? e.quick : e.full).size();
  std::vector<RunRecord> records;
  size_t n = 0;
  for (const PlanEntry& e : plan) {
    for (const CaseOptions& options : quick ? e.quick : e.full) {
      ++n;
      RunRecord r;
      r.entry_id = e.id;
      r.options = options;
      const std::string flags = case_flags(options);
      progress << "[" << n << "/" << total << "] " << e.case_name << (flags.empty() ? "" : " ") << flags << " … "
               << std::flush;
      const Stopwatch watch;
      if (!exists(e.case_name)) {
        r.status = RunStatus::Skipped;
        r.note = "case '" + e.case_name + "' is not registered in this build";
      } else {
        try {
          r.output = run(e.case_name, options);
          const double headline = metric_value(r.output, e.metrics.front().field);
          if (!std::isfinite(headline)) {
            r.status = RunStatus::Failed;
            r.note = "headline metric " + e.metrics.front().field + " is not finite";
          }
        } catch (const InputError& ex) {
          const std::string what = ex.what();
          if (!e.skip_on_input_error.empty() && what.find(e.skip_on_input_error) != std::string::npos) {
            r.status = RunStatus::Skipped;
            r.note = (e.skip_reason.empty() ? std::string("skipped") : e.skip_reason) + " (" + what + ")";
          } else {
            r.status = RunStatus::Failed;
            r.note = what;
          }
        } catch (const std::exception& ex) {
          r.status = RunStatus::Failed;
          r.note = ex.what();
        }
      }
      r.wall_seconds = watch.seconds();
      if (r.status == RunStatus::Ok) progress << format_seconds(run_seconds(r)) << "\n";
      else if (r.status == RunStatus::Skipped) progress << "skipped: " << r.note << "\n";
      else progress << "FAILED after " << format_seconds(r.wall_seconds) << ": " << r.note << "\n";
      progress << std::flush;
      records.push_back(std::move(r));
    }
  }
  return records;
}

// ---- Text writers ----------------------------------------------------------------------

namespace {

std::string fmt(double v) {
  if (std::isnan(v)) return "—";
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  if (v == 0) return "0";
  char buf[32];
  const double a = std::fabs(v);
  std::snprintf(buf, sizeof buf, (a >= 1e-3 && a < 1e6) ? "%.4g" : "%.2e", v);
  return buf;
}

std::string fmt_s(double s) {
  if (!std::isfinite(s)) return "—";
  char buf[32];
  std::snprintf(buf, sizeof buf, s < 100 ? "%.3g" : "%.0f", s);
  return buf;
}

std::string fmt_order(double p) {
  if (!std::isfinite(p)) return "—";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", p);
  return buf;
}

// A JSON value as a table cell: numbers scaled, booleans yes/no, arrays joined " / ".
std::string cell(const nlohmann::json* j, double scale = 1.0) {
  if (!j || j->is_null()) return "—";
  if (j->is_boolean()) return j->get<bool>() ? "yes" : "no";
  if (j->is_number()) return fmt(j->get<double>() * scale);
  if (j->is_string()) return j->get<std::string>();
  if (j->is_array()) {
    std::string s;
    for (const nlohmann::json& x : *j) s += (s.empty() ? "" : " / ") + cell(&x, scale);
    return s;
  }
  return j->dump();
}

// A markdown cell must not contain '|' or newlines.
std::string md(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

std::string status_text(const RunRecord& r) {
  switch (r.status) {
    case RunStatus::Ok: return "ok";
    case RunStatus::Skipped: return "skipped: " + r.note;
    case RunStatus::Failed: return "**FAILED**: " + r.note;
  }
  return "";
}

std::string where_text(const ReportBound& b) {
  return b.where.empty() ? "every run" : case_flags(b.where);
}

std::string met_text(const BoundResult& b) {
  if (b.runs.empty()) return "not run in this mode";
  if (b.met) return "yes";
  return b.bound->gate ? "**no — GATE FAILED**" : "**no**";
}

const ReportMetric* metric_named(const PlanEntry& e, const std::string& field) {
  for (const ReportMetric& m : e.metrics)
    if (m.field == field) return &m;
  return nullptr;
}

std::string value_with_label(const PlanEntry& e, const std::string& field, double v) {
  const ReportMetric* m = metric_named(e, field);
  return (m ? m->label : field) + " = " + fmt(v * (m ? m->scale : 1.0));
}

const char* kSummaryHeader = "| case | setting | headline error | target | met | seconds |\n|---|---|---|---|---|---|\n";

}  // namespace

std::string validation_summary_table(const ValidationResults& results) {
  std::ostringstream s;
  s << kSummaryHeader;
  for (const PlanEntry& e : results.plan) {
    const std::vector<const RunRecord*> runs = entry_runs(results, e.id);
    size_t ok = 0, failed = 0;
    double seconds = 0;
    const RunRecord* last_ok = nullptr;
    for (const RunRecord* r : runs) {
      if (r->status == RunStatus::Ok) {
        ++ok;
        last_ok = r;
        seconds += run_seconds(*r);
      } else if (r->status == RunStatus::Failed) {
        ++failed;
      }
    }
    const std::string name = md(e.id);
    if (runs.empty()) {
      s << "| " << name << " | — | — | — | not in this mode | — |\n";
      continue;
    }
    if (ok == 0 && failed == 0) {
      s << "| " << name << " | " << md(flags_cell(runs.front()->options)) << " | — | — | skipped: "
        << md(runs.front()->note) << " | — |\n";
      continue;
    }
    for (const RunRecord* r : runs)
      if (r->status == RunStatus::Failed)
        s << "| " << name << " | " << md(flags_cell(r->options)) << " | — | finishes | **no — RUN FAILED**: "
          << md(r->note) << " | " << fmt_s(r->wall_seconds) << " |\n";
    const std::vector<BoundResult> bounds = check_bounds(e, runs);
    for (const BoundResult& b : bounds) {
      s << "| " << name << " | " << md(where_text(*b.bound)) << " | "
        << (b.runs.empty() ? "—" : md(value_with_label(e, b.bound->metric, b.shown))) << " | "
        << (b.bound->gate ? "gate: " : "") << md(b.bound->text) << " | " << met_text(b) << " | "
        << (b.runs.empty() ? "—" : fmt_s(b.seconds)) << " |\n";
    }
    const bool none_applied =
        std::all_of(bounds.begin(), bounds.end(), [](const BoundResult& b) { return b.runs.empty(); });
    if (none_applied && last_ok) {
      const ReportMetric& h = e.metrics.front();
      s << "| " << name << " | " << md(flags_cell(last_ok->options)) << " | "
        << md(h.label + " = " + cell(find_field(last_ok->output, h.field), h.scale)) << " | report | — | "
        << fmt_s(seconds) << " |\n";
    }
  }
  return s.str();
}

namespace {

void write_entry_section(std::ostringstream& s, const PlanEntry& e, const std::vector<const RunRecord*>& runs,
                         const std::map<std::string, std::string>& plot_notes) {
  s << "\n### " << e.title << " (`" << e.case_name << "`)\n\n";
  s << "Measures: " << e.measures << ".\n\n";
  s << "Reference: " << e.reference;
  if (!e.reference_section.empty()) s << " (validation-data.md " << e.reference_section << ")";
  s << ".\n\n";
  if (runs.empty()) {
    s << "Not run in this mode.\n";
    return;
  }
  const std::vector<MeasuredOrder> orders = measured_orders(e, runs);
  const std::vector<BoundResult> bounds = check_bounds(e, runs);
  // Orders per (metric, fine run), for the table's "p" columns.
  std::map<std::pair<std::string, size_t>, double> order_at;
  for (const MeasuredOrder& o : orders) order_at[{o.metric, o.fine_run}] = o.order;

  // Table: parameter, flags, metrics (with order columns), seconds, checks, status.
  s << "| " << (e.parameter.empty() ? "run" : e.parameter) << " | flags |";
  for (const ReportMetric& m : e.metrics) {
    s << " " << md(m.label) << " |";
    if (m.error && e.parameter_is_resolution) s << " p |";
  }
  s << " seconds | checks | status |\n|";
  size_t columns = 2 + e.metrics.size() + 3;
  for (const ReportMetric& m : e.metrics)
    if (m.error && e.parameter_is_resolution) ++columns;
  for (size_t c = 0; c < columns; ++c) s << "---|";
  s << "\n";
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& r = *runs[i];
    auto p = r.options.find(e.parameter);
    s << "| " << (p == r.options.end() ? std::to_string(i + 1) : md(p->second)) << " | `" << md(flags_cell(r.options))
      << "` |";
    for (const ReportMetric& m : e.metrics) {
      s << " " << md(cell(r.status == RunStatus::Ok ? find_field(r.output, m.field) : nullptr, m.scale)) << " |";
      if (m.error && e.parameter_is_resolution) {
        auto it = order_at.find({m.field, i});
        s << " " << (it == order_at.end() ? "—" : fmt_order(it->second)) << " |";
      }
    }
    s << " " << (r.status == RunStatus::Ok ? fmt_s(run_seconds(r)) : "—") << " |";
    std::string checks;
    for (const BoundResult& b : bounds) {
      if (std::find(b.runs.begin(), b.runs.end(), i) == b.runs.end()) continue;
      const bool ok = holds(*b.bound, metric_value(r.output, b.bound->metric));
      checks += (checks.empty() ? "" : "; ") + std::string(b.bound->gate ? "gate " : "target ") + b.bound->text +
                (ok ? ": ✓" : (b.bound->gate ? ": **✗ GATE FAILED**" : ": ✗"));
    }
    s << " " << (checks.empty() ? "—" : md(checks)) << " | " << md(status_text(r)) << " |\n";
  }

  // Sub-tables (the stress matrix).
  if (!e.subtable.empty()) {
    for (const RunRecord* r : runs) {
      const nlohmann::json* rows = r->status == RunStatus::Ok ? find_field(r->output, e.subtable) : nullptr;
      if (!rows || !rows->is_array()) continue;
      s << "\n|";
      for (const std::string& c : e.subtable_columns) s << " " << md(c) << " |";
      s << "\n|";
      for (size_t c = 0; c < e.subtable_columns.size(); ++c) s << "---|";
      s << "\n";
      for (const nlohmann::json& row : *rows) {
        s << "|";
        for (const std::string& c : e.subtable_columns) s << " " << md(cell(row.is_object() ? find_field(row, c) : nullptr)) << " |";
        s << "\n";
      }
    }
  }

  // Orders.
  if (!orders.empty()) {
    s << "\nMeasured orders, p = log(e_coarse/e_fine) / log(res_fine/res_coarse):\n\n";
    std::map<std::pair<std::string, std::string>, std::string> lines;
    std::vector<std::pair<std::string, std::string>> keys;
    for (const MeasuredOrder& o : orders) {
      const std::pair<std::string, std::string> key{o.metric, o.setting};
      if (!lines.count(key)) keys.push_back(key);
      lines[key] += (lines[key].empty() ? "" : ", ") + fmt(o.res_coarse) + " → " + fmt(o.res_fine) + ": " + fmt_order(o.order);
    }
    for (const auto& key : keys) {
      const ReportMetric* m = metric_named(e, key.first);
      s << "- " << (m ? m->label : key.first) << (key.second.empty() ? "" : " (" + key.second + ")") << ": "
        << lines[key] << "\n";
    }
  }

  // Bounds.
  if (!bounds.empty()) {
    s << "\n";
    for (const BoundResult& b : bounds) {
      s << "- " << (b.bound->gate ? "Gate" : "Target") << " " << b.bound->text << " (" << where_text(*b.bound)
        << "): " << met_text(b);
      if (!b.runs.empty()) s << ", " << value_with_label(e, b.bound->metric, b.shown);
      s << ".\n";
    }
  }

  // Plot.
  auto note = plot_notes.find(e.id);
  if (note != plot_notes.end()) {
    if (note->second.empty())
      s << "\n![" << e.id << ": error against cost](validation/" << e.id << ".png)\n";
    else
      s << "\nNo plot: " << note->second << ".\n";
  }
}

}  // namespace

std::string validation_markdown(const ValidationResults& results, const std::map<std::string, std::string>& plot_notes) {
  const ReportInfo& h = results.info;
  std::ostringstream s;
  size_t ok = 0, failed = 0, skipped = 0;
  for (const RunRecord& r : results.runs)
    (r.status == RunStatus::Ok ? ok : r.status == RunStatus::Failed ? failed : skipped) += 1;
  const std::vector<std::string> failures = validation_failures(results);
  s << "# Validation report\n\n";
  s << "Generated by `" << h.command << "` (" << (h.quick ? "quick" : "full") << " mode) on " << h.date_utc
    << "; do not edit by hand.\n\n";
  s << "- Source: " << (h.commit.empty() ? "commit unknown" : "commit " + h.commit) << ", bubbles " << h.version << "\n";
  s << "- Machine: " << (h.cpu_model.empty() ? "CPU model unknown" : h.cpu_model) << ", " << h.cores << " cores";
  if (!h.load_average.empty()) s << " (load average at start " << h.load_average << ")";
  s << "\n";
  s << "- Total wall time: " << fmt_s(h.total_seconds) << " s for " << results.runs.size() << " runs (" << ok << " ok, "
    << failed << " failed, " << skipped << " skipped)\n";
  s << "- Published references: `../shared/reference/validation-data.md` (sections named per case)\n";
  s << "- Result: " << (failures.empty() ? "**PASS**: every run finished and every gate held"
                                          : "**FAIL**: " + std::to_string(failures.size()) + " failure(s), listed below")
    << "\n\n";
  s << "Gates must hold in every mode; targets that only hold at full resolution are shown as met or not met. "
       "Seconds are each case's own wall time. Orders p compare successive resolutions of one setting.\n";
  if (!failures.empty()) {
    s << "\n## Failures\n\n";
    for (const std::string& f : failures) s << "- " << f << "\n";
  }
  s << "\n## Summary\n\n" << validation_summary_table(results);
  s << "\n## Cases\n";
  for (const PlanEntry& e : results.plan) write_entry_section(s, e, entry_runs(results, e.id), plot_notes);
  return s.str();
}

nlohmann::json validation_results_json(const ValidationResults& results) {
  const ReportInfo& h = results.info;
  nlohmann::json j;
  j["command"] = h.command;
  j["mode"] = h.quick ? "quick" : "full";
  j["date_utc"] = h.date_utc;
  j["version"] = h.version;
  j["commit"] = h.commit.empty() ? nlohmann::json(nullptr) : nlohmann::json(h.commit);
  j["machine"] = {{"cpu_model", h.cpu_model}, {"cores", h.cores}, {"load_average", h.load_average}};
  j["total_seconds"] = h.total_seconds;
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json entries = nlohmann::json::array();
  for (const PlanEntry& e : results.plan) {
    const std::vector<const RunRecord*> runs = entry_runs(results, e.id);
    nlohmann::json je;
    je["id"] = e.id;
    je["case"] = e.case_name;
    je["title"] = e.title;
    je["measures"] = e.measures;
    je["reference"] = e.reference;
    je["reference_section"] = e.reference_section;
    je["parameter"] = e.parameter;
    nlohmann::json metrics = nlohmann::json::array();
    for (const ReportMetric& m : e.metrics)
      metrics.push_back({{"field", m.field}, {"label", m.label}, {"error", m.error}, {"scale", m.scale}});
    je["metrics"] = metrics;
    nlohmann::json bounds = nlohmann::json::array();
    for (const BoundResult& b : check_bounds(e, runs))
      bounds.push_back({{"metric", b.bound->metric},
                        {"lo", num(b.bound->lo)},
                        {"hi", num(b.bound->hi)},
                        {"absolute", b.bound->absolute},
                        {"where", b.bound->where},
                        {"gate", b.bound->gate},
                        {"text", b.bound->text},
                        {"runs", b.runs.size()},
                        {"met", b.runs.empty() ? nlohmann::json(nullptr) : nlohmann::json(b.met)},
                        {"shown", b.runs.empty() ? nlohmann::json(nullptr) : num(b.shown)}});
    je["bounds"] = bounds;
    nlohmann::json orders = nlohmann::json::array();
    for (const MeasuredOrder& o : measured_orders(e, runs))
      orders.push_back({{"metric", o.metric},
                        {"setting", o.setting},
                        {"res_coarse", o.res_coarse},
                        {"res_fine", o.res_fine},
                        {"order", num(o.order)}});
    je["orders"] = orders;
    nlohmann::json jr = nlohmann::json::array();
    for (const RunRecord* r : runs) {
      const char* status = r->status == RunStatus::Ok ? "ok" : r->status == RunStatus::Failed ? "failed" : "skipped";
      jr.push_back({{"options", r->options},
                    {"status", status},
                    {"note", r->note},
                    {"wall_seconds", r->wall_seconds},
                    {"output", r->output}});
    }
    je["runs"] = jr;
    entries.push_back(je);
  }
  j["entries"] = entries;
  const std::vector<std::string> failures = validation_failures(results);
  j["failures"] = failures;
  j["pass"] = failures.empty();
  return j;
}

// ---- gnuplot ---------------------------------------------------------------------------

namespace {

struct PlotPoint {
  double x, y;
  std::string label;  ///< the parameter value, written beside the point
};
struct PlotSeries {
  std::string title;
  std::vector<PlotPoint> points;
};

std::vector<PlotSeries> plot_series(const PlanEntry& e, const std::vector<const RunRecord*>& runs) {
  std::vector<PlotSeries> series;
  auto add = [&](const std::string& title, double x, double y, const std::string& label) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    std::string l;
    for (char c : label) l += (std::isspace(static_cast<unsigned char>(c)) || c == '"') ? '_' : c;
    if (l.empty()) l = "-";
    for (PlotSeries& s : series)
      if (s.title == title) {
        s.points.push_back({x, y, l});
        return;
      }
    series.push_back({title, {{x, y, l}}});
  };
  if (e.plot == ReportPlot::None) return series;
  for (const RunRecord* r : runs) {
    if (r->status != RunStatus::Ok) continue;
    const std::string setting = setting_of(r->options, e.parameter, runs);
    if (e.plot == ReportPlot::ArraysAgainstRes) {
      const nlohmann::json* xs = find_field(r->output, e.plot_x);
      const nlohmann::json* ys = find_field(r->output, e.plot_y);
      if (!xs || !ys || !xs->is_array() || !ys->is_array()) continue;
      const std::string title = case_flags(r->options);
      for (size_t k = 0; k < std::min(xs->size(), ys->size()); ++k)
        if ((*xs)[k].is_number() && (*ys)[k].is_number())
          add(title, (*xs)[k].get<double>(), (*ys)[k].get<double>(), (*xs)[k].dump());
      continue;
    }
    const double x = e.plot == ReportPlot::ErrorAgainstParameter ? parameter_value(r->options, e.parameter) : run_seconds(*r);
    bool first = true;
    for (const ReportMetric& m : e.metrics) {
      if (!first && !m.plotted) continue;
      const bool several = std::count_if(e.metrics.begin(), e.metrics.end(), [](const ReportMetric& q) { return q.plotted; }) > 1;
      std::string title = several || setting.empty() ? m.label : "";
      if (!setting.empty()) title += (title.empty() ? "" : ", ") + setting;
      auto p = r->options.find(e.parameter);
      add(title, x, std::fabs(metric_value(r->output, m.field) * m.scale), p == r->options.end() ? "" : p->second);
      first = false;
    }
  }
  // Sort each series along x so the lines are drawn in order.
  for (PlotSeries& s : series)
    std::stable_sort(s.points.begin(), s.points.end(), [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
  return series;
}

std::string gp_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// gnuplot's enhanced text would read '_' and '^' as sub/superscripts: titles are set noenhanced.
std::string axis_label_y(const PlanEntry& e) {
  if (e.plot == ReportPlot::ArraysAgainstRes) return e.plot_y_label;
  const ReportMetric& h = e.metrics.front();
  const bool several = std::count_if(e.metrics.begin(), e.metrics.end(), [](const ReportMetric& q) { return q.plotted; }) > 1;
  return several ? "error %" : "|" + h.label + "|";
}

std::string axis_label_x(const PlanEntry& e) {
  if (e.plot == ReportPlot::ArraysAgainstRes) return e.plot_x_label;
  if (e.plot == ReportPlot::ErrorAgainstParameter) return e.parameter;
  return "wall time (s)";
}

}  // namespace

std::string gnuplot_data(const PlanEntry& entry, const std::vector<const RunRecord*>& runs,
                         std::vector<std::string>* series_titles) {
  const std::vector<PlotSeries> series = plot_series(entry, runs);
  std::ostringstream s;
  s.precision(10);
  if (series_titles) series_titles->clear();
  for (size_t k = 0; k < series.size(); ++k) {
    if (k > 0) s << "\n\n";
    s << "# " << series[k].title << "\n";
    for (const PlotPoint& p : series[k].points) s << p.x << " " << p.y << " " << p.label << "\n";
    if (series_titles) series_titles->push_back(series[k].title);
  }
  return s.str();
}

std::string gnuplot_script(const PlanEntry& entry, const std::vector<const RunRecord*>& runs,
                           const std::string& data_path, const std::string& png_path) {
  const std::vector<PlotSeries> series = plot_series(entry, runs);
  bool x_pos = true, y_pos = true;
  for (const PlotSeries& s : series)
    for (const PlotPoint& p : s.points) x_pos = x_pos && p.x > 0, y_pos = y_pos && p.y > 0;
  std::ostringstream s;
  s << "# " << entry.id << ": written by `bubbles validate --all --report`\n";
  s << "if (strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0) {\n"
       "  set terminal pngcairo size 480,320 font \"sans,9\" noenhanced\n"
       "} else {\n"
       "  set terminal png size 480,320 small noenhanced\n"
       "}\n";
  s << "set output " << gp_quote(png_path) << "\n";
  s << "set title " << gp_quote(entry.title) << "\n";
  s << "set xlabel " << gp_quote(axis_label_x(entry)) << "\n";
  s << "set ylabel " << gp_quote(axis_label_y(entry)) << "\n";
  if (x_pos && entry.plot != ReportPlot::ErrorAgainstParameter) s << "set logscale x\n";
  if (y_pos) s << "set logscale y\n";
  s << "set format y \"%g\"\n";
  s << "set key top right\n";
  s << "set grid\n";
  s << "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
  s << "plot ";
  for (size_t k = 0; k < series.size(); ++k)
    s << (k ? ", \\\n     " : "") << gp_quote(data_path) << " index " << k << " using 1:2 with linespoints lc " << k + 1
      << " pt 7 ps 0.8 title " << gp_quote(series[k].title.empty() ? entry.metrics.front().label : series[k].title);
  // Against seconds, each point is labelled with its parameter value (the x axis is not it).
  if (entry.plot == ReportPlot::ErrorAgainstSeconds)
    for (size_t k = 0; k < series.size(); ++k)
      s << ", \\\n     " << gp_quote(data_path) << " index " << k
        << " using 1:2:3 with labels offset 0.6,0.6 left tc lt " << k + 1 << " notitle";
  s << "\n";
  return s.str();
}

bool gnuplot_on_path() { return executable_on_path("gnuplot"); }

namespace {

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_plain(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

// A fresh folder under the system's temporary folder, removed when this goes out of scope.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "bubbles-plot-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder for gnuplot");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace

std::string render_plot_png(const PlanEntry& entry, const std::vector<const RunRecord*>& runs) {
  TempDir dir;
  const std::filesystem::path data = dir.path() / "plot.dat", script = dir.path() / "plot.gp",
                              png = dir.path() / "plot.png", log = dir.path() / "gnuplot.log";
  write_plain(data, gnuplot_data(entry, runs, nullptr));
  write_plain(script, gnuplot_script(entry, runs, data.string(), png.string()));
  const std::string cmd = "gnuplot " + shell_quote(script.string()) + " >" + shell_quote(log.string()) + " 2>&1";
  const int status = std::system(cmd.c_str());
  if (status != 0 || !std::filesystem::exists(png) || std::filesystem::file_size(png) == 0) {
    std::string why = read_file(log);
    if (why.size() > 400) why = why.substr(why.size() - 400);
    throw std::runtime_error("gnuplot failed (status " + std::to_string(status) + "): " + why);
  }
  return read_file(png);
}

void write_validation_report(const ValidationResults& results, const std::string& dir) {
  const std::string sub = dir + "/validation";
  make_directories(sub);
  remove_stale_temp_files(dir);
  remove_stale_temp_files(sub);
  std::map<std::string, std::string> notes;
  const bool gnuplot = gnuplot_on_path();
  for (const PlanEntry& e : results.plan) {
    const std::vector<const RunRecord*> runs = entry_runs(results, e.id);
    if (runs.empty()) continue;
    if (e.plot == ReportPlot::None) {
      notes[e.id] = e.subtable.empty() ? "one setting, nothing to plot against cost" : "a matrix of cases (table above)";
      continue;
    }
    std::vector<std::string> titles;
    const std::string data = gnuplot_data(e, runs, &titles);
    int ok_runs = 0;
    for (const RunRecord* r : runs) ok_runs += r->status == RunStatus::Ok;
    if (ok_runs < 1 || titles.empty()) {
      notes[e.id] = "no finished run to plot";
      continue;
    }
    if (e.plot != ReportPlot::ArraysAgainstRes && ok_runs < 2) {
      notes[e.id] = "a single run in this mode";
      continue;
    }
    if (!gnuplot) {
      notes[e.id] = "gnuplot is not on PATH (Debian: gnuplot-nox), plots skipped";
      continue;
    }
    try {
      write_file_atomic(sub + "/" + e.id + ".png", render_plot_png(e, runs));
      notes[e.id] = "";
    } catch (const WriteError&) {
      throw;
    } catch (const std::exception& ex) {
      notes[e.id] = std::string("gnuplot failed: ") + ex.what();
    }
  }
  write_file_atomic(sub + "/results.json", validation_results_json(results).dump(2) + "\n");
  write_file_atomic(dir + "/validation.md", validation_markdown(results, notes));
}

// ---- Header facts ----------------------------------------------------------------------

namespace {

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

bool is_hash(const std::string& s) {
  return s.size() >= 40 && std::all_of(s.begin(), s.end(), [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); });
}

}  // namespace

std::string source_commit(const std::string& source_dir) {
  namespace fs = std::filesystem;
  fs::path git = fs::path(source_dir) / ".git";
  std::error_code ec;
  if (fs::is_regular_file(git, ec)) {  // a worktree or submodule: "gitdir: PATH"
    const std::string line = trim(read_file(git));
    if (line.rfind("gitdir:", 0) != 0) return "";
    fs::path target = trim(line.substr(7));
    git = target.is_absolute() ? target : fs::path(source_dir) / target;
  }
  if (!fs::is_directory(git, ec)) return "";
  const std::string head = trim(read_file(git / "HEAD"));
  if (is_hash(head)) return head;
  if (head.rfind("ref:", 0) != 0) return "";
  const std::string ref = trim(head.substr(4));
  // A worktree keeps its refs in the common folder named by "commondir".
  std::vector<fs::path> roots = {git};
  if (fs::exists(git / "commondir", ec)) {
    fs::path common = trim(read_file(git / "commondir"));
    roots.push_back(common.is_absolute() ? common : git / common);
  }
  for (const fs::path& root : roots) {
    const std::string loose = trim(read_file(root / ref));
    if (is_hash(loose)) return loose;
    std::stringstream packed(read_file(root / "packed-refs"));
    for (std::string line; std::getline(packed, line);) {
      const size_t sp = line.find(' ');
      if (sp != std::string::npos && line.substr(sp + 1) == ref && is_hash(line.substr(0, sp))) return line.substr(0, sp);
    }
  }
  return "";
}

ReportInfo machine_report_info() {
  ReportInfo info;
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  info.date_utc = buf;
  std::stringstream cpuinfo(read_file("/proc/cpuinfo"));
  for (std::string line; std::getline(cpuinfo, line);)
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) info.cpu_model = trim(line.substr(colon + 1));
      break;
    }
  info.cores = int(std::thread::hardware_concurrency());
  std::stringstream load(read_file("/proc/loadavg"));
  std::string a, b, c;
  if (load >> a >> b >> c) info.load_average = a + " " + b + " " + c;
  return info;
}

}  // namespace bubbles
