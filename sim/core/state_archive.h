#pragma once
/// Named binary sections for a checkpoint of the full solver state (issue 7: resume a
/// killed run bit-identically). A StateWriter collects sections (name -> raw bytes of
/// trivially copyable values, host byte order); bytes() frames them as
///   "BUBBLESCKPT" 0x00, u32 format version, u64 section count,
///   per section: u32 name length, name, u64 byte length, bytes,
///   u64 FNV-1a 64 of everything before it.
/// A StateReader parses and verifies that frame (magic, version, lengths, checksum) and
/// hands sections back by name with their sizes checked. A checkpoint is a private,
/// same-build, same-machine file: it is not a portable interchange format.
#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>
#include "sim/core/array3.h"

namespace bubbles {

/// Builds a checkpoint in memory.
class StateWriter {
 public:
  /// Adds section `name` (must be new) holding `bytes`.
  void put_bytes(const std::string& name, std::string_view bytes);
  /// A trivially copyable value.
  template <class T>
  void put(const std::string& name, const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_bytes(name, std::string_view(reinterpret_cast<const char*>(&v), sizeof(T)));
  }
  /// The elements of a vector of trivially copyable values.
  template <class T>
  void put_vector(const std::string& name, const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_bytes(name, std::string_view(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T)));
  }
  /// An Array3: its size (section name + ".size") and its elements.
  template <class T>
  void put_array(const std::string& name, const Array3<T>& a) {
    put(name + ".size", a.size());
    put_bytes(name, std::string_view(reinterpret_cast<const char*>(a.data()), a.count() * sizeof(T)));
  }
  /// The framed file contents (see the file comment).
  std::string bytes() const;

 private:
  std::vector<std::pair<std::string, std::string>> sections_;
};

/// Reads a checkpoint. Every getter throws InputError naming the file and the section
/// when it is missing or has the wrong size.
class StateReader {
 public:
  /// Parses `bytes` read from `file` (named in errors). Throws InputError when the magic,
  /// version, framing or checksum is wrong (a truncated or corrupt file).
  StateReader(std::string file, std::string bytes);
  /// Reads and parses `path`.
  static StateReader from_file(const std::string& path);

  bool has(const std::string& name) const { return index_.count(name) > 0; }
  std::string_view bytes(const std::string& name) const;
  template <class T>
  T get(const std::string& name) const {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::string_view b = sized(name, sizeof(T));
    T v;
    std::memcpy(&v, b.data(), sizeof(T));
    return v;
  }
  template <class T>
  std::vector<T> get_vector(const std::string& name) const {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::string_view b = bytes(name);
    if (b.size() % sizeof(T) != 0) size_error(name, b.size(), sizeof(T));
    std::vector<T> v(b.size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), b.data(), b.size());
    return v;
  }
  /// Reads an Array3 written by put_array into `a`; its size must equal `expect`.
  template <class T>
  void get_array(const std::string& name, Vec3i expect, Array3<T>& a) const {
    const Vec3i n = get<Vec3i>(name + ".size");
    if (n.x != expect.x || n.y != expect.y || n.z != expect.z) mismatch(name, "grid size differs from the scene's");
    const std::string_view b = sized(name, size_t(n.x) * size_t(n.y) * size_t(n.z) * sizeof(T));
    a.resize(n);
    if (!b.empty()) std::memcpy(a.data(), b.data(), b.size());
  }
  const std::string& file() const { return file_; }
  /// Throws InputError naming the file and section with `why`.
  [[noreturn]] void mismatch(const std::string& name, const std::string& why) const;

 private:
  std::string_view sized(const std::string& name, size_t size) const;
  [[noreturn]] void size_error(const std::string& name, size_t got, size_t want) const;

  std::string file_, bytes_;
  std::map<std::string, std::pair<size_t, size_t>> index_;  // name -> (offset, length)
};

/// FNV-1a 64 of `bytes`.
uint64_t fnv1a64(std::string_view bytes);

}  // namespace bubbles
