#pragma once
/// Named accuracy cases behind `bubbles validate CASE`. Each case runs one published
/// benchmark, prints nothing, and returns one JSON object with its metrics plus
/// "case", "res" and "seconds" (wall time). Field names never change once released;
/// docs/validation-cases.md lists them.
#include <map>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace bubbles {

/// Options given to a case as strings (from `--res 100` etc.), read with typed getters
/// that throw InputError naming the flag and its allowed range.
class ValidateOptions {
 public:
  std::map<std::string, std::string> values;  ///< flag name without dashes -> value

  bool has(const std::string& key) const { return values.count(key) != 0; }
  /// Integer option in [lo, hi]; `fallback` when absent.
  int get_int(const std::string& key, int fallback, int lo, int hi) const;
  /// Real option in [lo, hi]; `fallback` when absent.
  double get_double(const std::string& key, double fallback, double lo, double hi) const;
  /// One of `allowed`; `fallback` when absent.
  std::string get_choice(const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& allowed) const;
  /// Free string; `fallback` when absent.
  std::string get_string(const std::string& key, const std::string& fallback) const;
};

/// A validation case: its name, one-line summary, the options it accepts, its runner.
struct ValidationCase {
  std::string name;
  std::string summary;
  std::vector<std::string> options;  ///< accepted option names (without dashes)
  nlohmann::json (*run)(const ValidateOptions&);
};

/// Every registered case, in a fixed order.
const std::vector<ValidationCase>& validation_cases();
/// The case called `name`, or nullptr.
const ValidationCase* find_validation_case(const std::string& name);

}  // namespace bubbles
