#include "sim/core/state_archive.h"

#include <fstream>
#include <sstream>
#include "sim/core/error.h"

namespace bubbles {
namespace {

constexpr char kMagic[12] = {'B', 'U', 'B', 'B', 'L', 'E', 'S', 'C', 'K', 'P', 'T', '\0'};
constexpr uint32_t kFormatVersion = 1;

template <class T>
void append(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

uint64_t fnv1a64(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= uint64_t(uint8_t(c));
    h *= 0x100000001b3ULL;
  }
  return h;
}

void StateWriter::put_bytes(const std::string& name, std::string_view bytes) {
  for (const auto& s : sections_)
    BUBBLES_CHECK(s.first != name);  // a programming error: each section once
  sections_.emplace_back(name, std::string(bytes));
}

std::string StateWriter::bytes() const {
  std::string out(kMagic, sizeof(kMagic));
  append(out, kFormatVersion);
  append(out, uint64_t(sections_.size()));
  for (const auto& [name, data] : sections_) {
    append(out, uint32_t(name.size()));
    out += name;
    append(out, uint64_t(data.size()));
    out += data;
  }
  append(out, fnv1a64(out));
  return out;
}

StateReader::StateReader(std::string file, std::string bytes) : file_(std::move(file)), bytes_(std::move(bytes)) {
  const auto corrupt = [&](const std::string& why) {
    throw InputError(file_, 0, "", "not a usable checkpoint: " + why,
                     "a checkpoint written by this version of bubbles (rerun without --resume)");
  };
  size_t at = 0;
  const auto take = [&](void* dst, size_t n) {
    if (bytes_.size() - at < n) corrupt("truncated");
    std::memcpy(dst, bytes_.data() + at, n);
    at += n;
  };
  if (bytes_.size() < sizeof(kMagic) + 4 + 8 + 8 || std::memcmp(bytes_.data(), kMagic, sizeof(kMagic)) != 0)
    corrupt("no checkpoint header");
  at = sizeof(kMagic);
  uint32_t version = 0;
  take(&version, 4);
  if (version != kFormatVersion) corrupt("format version " + std::to_string(version));
  const size_t body = bytes_.size() - 8;
  uint64_t stored = 0;
  std::memcpy(&stored, bytes_.data() + body, 8);
  if (fnv1a64(std::string_view(bytes_.data(), body)) != stored) corrupt("checksum mismatch (truncated or damaged)");
  uint64_t count = 0;
  take(&count, 8);
  for (uint64_t s = 0; s < count; ++s) {
    uint32_t name_len = 0;
    take(&name_len, 4);
    if (body - at < name_len) corrupt("truncated");
    std::string name(bytes_.data() + at, name_len);
    at += name_len;
    uint64_t len = 0;
    take(&len, 8);
    if (body - at < len) corrupt("truncated");
    index_[name] = {at, size_t(len)};
    at += size_t(len);
  }
  if (at != body) corrupt("trailing bytes");
}

StateReader StateReader::from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the checkpoint", "");
  std::ostringstream ss;
  ss << in.rdbuf();
  return StateReader(path, ss.str());
}

std::string_view StateReader::bytes(const std::string& name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) mismatch(name, "section missing");
  return std::string_view(bytes_.data() + it->second.first, it->second.second);
}

std::string_view StateReader::sized(const std::string& name, size_t size) const {
  const std::string_view b = bytes(name);
  if (b.size() != size) size_error(name, b.size(), size);
  return b;
}

void StateReader::size_error(const std::string& name, size_t got, size_t want) const {
  mismatch(name, std::to_string(got) + " bytes where " + std::to_string(want) + " (or a multiple) were expected");
}

void StateReader::mismatch(const std::string& name, const std::string& why) const {
  throw InputError(file_, 0, name, "checkpoint section: " + why,
                   "a checkpoint of the same scene written by this version of bubbles");
}

}  // namespace bubbles
