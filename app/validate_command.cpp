#include "app/validate_command.h"

#include <algorithm>
#include <iostream>
#include <sstream>
#include "app/validation_report.h"
#include "sim/core/error.h"
#include "sim/core/timer.h"
#include "sim/io/atomic_file.h"
#include "render/validation/render_cases.h"
#include "sim/validation/validation.h"

namespace bubbles {

namespace {

// The simulation's cases followed by the renderer's (render/ registers its own list:
// nothing in sim/ includes render/).
const std::vector<ValidationCase>& all_cases() {
  static const std::vector<ValidationCase> cases = [] {
    std::vector<ValidationCase> v = validation_cases();
    const std::vector<ValidationCase>& r = render::render_validation_cases();
    v.insert(v.end(), r.begin(), r.end());
    return v;
  }();
  return cases;
}

const ValidationCase* find_case(const std::string& name) {
  for (const ValidationCase& c : all_cases())
    if (c.name == name) return &c;
  return nullptr;
}

std::string join_flags(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "--" : ", --") + n;
  return s.empty() ? "none" : s;
}

std::string case_names() {
  std::string s;
  for (const ValidationCase& c : all_cases()) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

}  // namespace

std::vector<std::string> validate_option_names() {
  // Reserved for the cases of later issues (bubble rise, two-phase, ...) so their flags
  // exist before the cases do; a case accepts only those in its own list.
  std::vector<std::string> names = {"res", "method", "scheme", "case", "ratio", "steps", "scene", "diameter-mm", "water"};
  for (const ValidationCase& c : all_cases())
    for (const std::string& o : c.options)
      if (std::find(names.begin(), names.end(), o) == names.end()) names.push_back(o);
  return names;
}

nlohmann::json run_validation_case(const std::string& name, const std::map<std::string, std::string>& given) {
  const ValidationCase* c = find_case(name);
  if (!c) throw InputError("", 0, "CASE", "unknown validation case '" + name + "'", case_names());
  ValidateOptions opts;
  for (const auto& [key, value] : given) {
    if (std::find(c->options.begin(), c->options.end(), key) == c->options.end())
      throw InputError("", 0, "--" + key, "not an option of validation case '" + name + "'", join_flags(c->options));
    opts.values[key] = value;
  }
  return c->run(opts);
}

bool validation_case_exists(const std::string& name) { return find_case(name) != nullptr; }

int run_validate_all(const ValidateAllOptions& options) {
  ValidationResults results;
  results.plan = validation_plan();
  results.info = machine_report_info();
  results.info.command = options.command;
  results.info.quick = options.quick;
  results.info.version = options.version;
  if (!options.source_dir.empty()) results.info.commit = source_commit(options.source_dir);
  // A folder that cannot be written fails now, not after minutes of runs.
  if (!options.report_dir.empty()) make_directories(options.report_dir + "/validation");
  const Stopwatch watch;
  results.runs = run_validation_plan(results.plan, options.quick, &run_validation_case, &validation_case_exists, std::cerr);
  results.info.total_seconds = watch.seconds();
  if (!options.report_dir.empty()) write_validation_report(results, options.report_dir);
  if (options.json) std::cout << validation_results_json(results).dump(2) << "\n";
  else std::cout << validation_summary_table(results);
  std::cout << std::flush;
  const std::vector<std::string> failures = validation_failures(results);
  for (const std::string& f : failures) std::cerr << "bubbles: validation: " << f << "\n";
  if (!options.report_dir.empty())
    std::cerr << "wrote " << options.report_dir << "/validation.md and " << options.report_dir << "/validation/\n";
  return failures.empty() ? 0 : 1;
}

std::string validation_case_list(bool json) {
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (const ValidationCase& c : all_cases())
      list.push_back({{"name", c.name}, {"summary", c.summary}, {"options", c.options}});
    return list.dump(2) + "\n";
  }
  size_t width = 0;
  for (const ValidationCase& c : all_cases()) width = std::max(width, c.name.size());
  std::ostringstream s;
  for (const ValidationCase& c : all_cases())
    s << c.name << std::string(width + 2 - c.name.size(), ' ') << c.summary << "  [" << join_flags(c.options) << "]\n";
  return s.str();
}

std::string key_value_lines(const nlohmann::json& object) {
  std::ostringstream s;
  for (auto it = object.begin(); it != object.end(); ++it) {
    s << it.key() << ": ";
    if (it->is_string()) s << it->get<std::string>();
    else s << it->dump();
    s << "\n";
  }
  return s.str();
}

}  // namespace bubbles
