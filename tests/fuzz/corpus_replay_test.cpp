// Replays the fuzz corpora (tests/fuzz/corpus/) through the fuzz targets' bodies in the
// default suite, with the normal compiler: every input ends cleanly (InputError or
// success), so a crash the fuzzer once found stays fixed.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <gtest/gtest.h>
#include "tests/fuzz/fuzz_targets.h"

namespace bubbles {
namespace {

int replay(const std::string& folder, void (*one)(const uint8_t*, size_t)) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(BUBBLES_SOURCE_DIR) + "/tests/fuzz/corpus/" + folder)) {
    std::ifstream in(e.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_FATAL_FAILURE(one(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    ++n;
  }
  return n;
}

TEST(FuzzCorpus, SceneParserEndsCleanlyOnEveryCorpusInput) { EXPECT_GT(replay("scene", fuzz::scene_parser_one), 5); }

TEST(FuzzCorpus, CacheReaderEndsCleanlyOnEveryCorpusInput) { EXPECT_GT(replay("cache", fuzz::cache_reader_one), 3); }

}  // namespace
}  // namespace bubbles
