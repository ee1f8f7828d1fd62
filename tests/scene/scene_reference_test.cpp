// docs/scenes.md is printed from the schema; the committed copy must match it, and the
// schema must describe exactly what the loader does.
#include <gtest/gtest.h>
#include "tests/scene/bad_scene.h"

#include <fstream>
#include <sstream>
#include <string>
#include "sim/core/error.h"
#include "sim/scene/scene_loader.h"
#include "sim/scene/scene_schema.h"

namespace bubbles {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SceneReference, DocsMatchTheSchema) {
  const std::string path = std::string(BUBBLES_SOURCE_DIR) + "/docs/scenes.md";
  const std::string committed = read_text(path);
  const std::string generated = scene_reference_markdown();
  if (committed != generated) {
    // Locate the first differing line to make the failure readable.
    std::istringstream a(committed), b(generated);
    std::string la, lb;
    int line = 0;
    while (true) {
      ++line;
      const bool ga = bool(std::getline(a, la)), gb = bool(std::getline(b, lb));
      if (!ga && !gb) break;
      if (la != lb || ga != gb) break;
    }
    FAIL() << path << " is out of date (first difference at line " << line << ":\n  docs:      " << la
           << "\n  generated: " << lb
           << ")\nRegenerate it with:\n  cmake --build BUILD --target bubbles_scene_doc && "
              "BUILD/sim/scene/bubbles_scene_doc > docs/scenes.md";
  }
}

TEST(SceneReference, ListsEveryKeyOfEverySection) {
  const std::string md = scene_reference_markdown();
  for (const SectionSpec& s : scene_schema()) {
    const std::string head = s.array ? "## [[" + s.name + "]]" : "## [" + s.name + "]";
    const size_t at = md.find(head);
    ASSERT_NE(at, std::string::npos) << head;
    for (const KeySpec& k : s.keys) {
      const std::string row = "| `" + k.name + "` | " + type_text(k);
      EXPECT_NE(md.find(row, at), std::string::npos) << s.name << "." << k.name;
      EXPECT_NE(md.find(allowed_text(k), at), std::string::npos) << s.name << "." << k.name;
    }
  }
}

TEST(SceneSchema, EveryDocumentedRangeIsEnforcedAtItsBounds) {
  // For each bounded Int/Float key of the single-table sections: a value just outside a
  // bound is rejected naming that key, a value on a closed bound is accepted.
  const int checked = testing::check_documented_ranges({"scene", "physics", "solver", "output"}, testing::kBaseScene);
  EXPECT_GE(checked, 15);  // the solver/output/physics/scene bounds exist
}

}  // namespace
}  // namespace bubbles
