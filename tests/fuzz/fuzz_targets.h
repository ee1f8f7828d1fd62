#pragma once
/// The fuzz targets' bodies (issue 7), shared by the libFuzzer executables
/// (BUBBLES_FUZZ=ON, clang) and the corpus replay test that runs in the default suite.
/// Each returns normally for any input: bad input must end in InputError (a clean exit
/// 2 in the command), anything else (another exception, a crash, a sanitizer report)
/// is a bug.
#include <cstddef>
#include <cstdint>

namespace bubbles::fuzz {

/// Parses `data` as a scene file (load_scene_text).
void scene_parser_one(const uint8_t* data, size_t size);

/// Writes `data` to a private temporary file and reads it as a cache frame
/// (read_surface_vdb), as `bubbles render DIR` would.
void cache_reader_one(const uint8_t* data, size_t size);

}  // namespace bubbles::fuzz
