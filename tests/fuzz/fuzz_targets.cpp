#include "tests/fuzz/fuzz_targets.h"

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <string>
#include "sim/core/error.h"
#include "sim/io/vdb_cache.h"
#include "sim/scene/scene_loader.h"

namespace bubbles::fuzz {

void scene_parser_one(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)load_scene_text(text, "fuzz.toml");
  } catch (const InputError&) {
    // the expected outcome for bad input
  }
}

void cache_reader_one(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/bubbles-fuzz-cache-" + std::to_string(::getpid()) + ".vdb";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    (void)read_surface_vdb(path);
  } catch (const InputError&) {
  }
  std::remove(path.c_str());
}

}  // namespace bubbles::fuzz
