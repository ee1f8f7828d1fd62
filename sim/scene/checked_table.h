#pragma once
/// A TOML table after validation against its SectionSpec: every key is known, typed,
/// finite and inside its range; absent keys hold their defaults. Section apply functions
/// read values from here and report cross-key errors through fail(), which names the
/// file, line, dotted key and allowed range.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include "sim/scene/scene_schema.h"

namespace bubbles {

/// One validated table; built by the loader (scene_toml.cpp), read by section apply functions.
class CheckedTable {
 public:
  CheckedTable() = default;
  /// `path` is the dotted location ("solver", "water[2]", "domain.walls"), `line` the
  /// 1-based line of its header (or of the inline table).
  CheckedTable(const SectionSpec* spec, std::string file, std::string path, int line);

  /// The section this table was checked against.
  const SectionSpec& spec() const { return *spec_; }
  /// File label used in messages.
  const std::string& file() const { return file_; }
  /// Dotted location of the table ("water[2]").
  const std::string& path() const { return path_; }
  /// Line of the table header (1-based).
  int line() const { return line_; }

  /// True when the table was written in the file; false for an absent optional table
  /// that the loader validated from its defaults (e.g. [camera] absent: auto-framing).
  bool written() const { return written_; }
  /// Marks the table as absent from the file (loader only).
  void set_written(bool w) { written_ = w; }

  /// Dotted key for messages: "water[2].radius".
  std::string dotted(std::string_view key) const;
  /// True when the key was written in the file (false when its default is used).
  bool present(std::string_view key) const;
  /// Line of the key's value, or of the table header when the key is absent.
  int line(std::string_view key) const;

  /// Value of a Bool key.
  bool boolean(std::string_view key) const;
  /// Value of an Int key.
  int64_t integer(std::string_view key) const;
  /// Value of a Float key, in the key's unit (SI).
  double number(std::string_view key) const;
  /// String or Choice value.
  const std::string& text(std::string_view key) const;
  /// Value of a Vec3 key, in the key's unit (SI), world space.
  std::array<double, 3> vec3(std::string_view key) const;
  /// Nested table of a Table key (validated defaults when the key is absent).
  const CheckedTable& table(std::string_view key) const;

  /// Throws InputError for `key` of this table (at its line) with message and allowed range.
  [[noreturn]] void fail(std::string_view key, const std::string& message, const std::string& allowed) const;
  /// As fail(key, ...) with the key's own allowed_text() from the schema.
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;

  /// Stores a validated value (loader only).
  void set(const std::string& key, KeyValue value, bool present, int line);
  /// Stores a validated nested table (loader only).
  void set_table(const std::string& key, CheckedTable table, bool present, int line);

 private:
  struct Entry {
    std::string key;
    KeyValue value;
    bool present = false;
    int line = 0;
    int table_index = -1;  ///< index into tables_ for Table keys
  };
  const Entry& entry(std::string_view key) const;

  const SectionSpec* spec_ = nullptr;
  std::string file_, path_;
  int line_ = 0;
  bool written_ = true;
  std::vector<Entry> entries_;
  std::vector<CheckedTable> tables_;
};

}  // namespace bubbles
