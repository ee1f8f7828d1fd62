#pragma once
// A malformed scene and what its error must say; shared by the parameterised
// malformed-scene tests (scene_errors_test.cpp, render_sections_test.cpp).
#include <gtest/gtest.h>
#include <cmath>
#include <cstdint>
#include <functional>
#include <sstream>
#include <string>
#include <vector>
#include "sim/core/error.h"
#include "sim/scene/scene_loader.h"
#include "sim/scene/scene_schema.h"

namespace bubbles::testing {

// A valid scene of 8 lines (domain 1 x 0.5 x 0.5 m, dx = 0.05 m); cases append to it
// (line 9 onwards) or replace it.
inline const std::string kBaseScene =
    "[domain]\n"                    // 1
    "min = [0, 0, 0]\n"             // 2
    "max = [1, 0.5, 0.5]\n"         // 3
    "cells = 20\n"                  // 4
    "[[water]]\n"                   // 5
    "shape = \"box\"\n"             // 6
    "min = [0, 0, 0]\n"             // 7
    "max = [0.5, 0.25, 0.5]\n";     // 8

// For every Int/Float key of `sections` with a finite bound: a value just outside the
// bound (appended to `base` in its section) is rejected naming the key with the key's
// allowed_text (unless `cut(section, key, side)` says a cross-key rule narrows that
// bound), and a value on a closed bound is accepted. Returns how many bounds were checked.
inline int check_documented_ranges(const std::vector<const char*>& sections, const std::string& base,
                                   const std::function<bool(const std::string&, const std::string&, int)>& cut =
                                       nullptr) {
  int checked = 0;
  for (const char* section : sections) {
    const SectionSpec& s = *find_section(section);
    for (const KeySpec& k : s.keys) {
      if (k.type != KeyType::Int && k.type != KeyType::Float) continue;
      for (int side = 0; side < 2; ++side) {
        const double bound = side == 0 ? k.range.lo : k.range.hi;
        const bool open = side == 0 ? k.range.lo_open : k.range.hi_open;
        if (!std::isfinite(bound)) continue;
        const double step = k.type == KeyType::Int ? 1.0 : std::max(1e-12, std::fabs(bound) * 1e-3);
        const double outside = open ? bound : (side == 0 ? bound - step : bound + step);
        auto literal = [&](double v) {
          if (k.type == KeyType::Int) return std::to_string(int64_t(v));
          std::ostringstream o;
          o.precision(17);
          o << std::scientific << v;
          return o.str();
        };
        const bool narrowed = cut && cut(section, k.name, side);
        const std::string bad = base + "[" + section + "]\n" + k.name + " = " + literal(outside) + "\n";
        try {
          load_scene_text(bad, "r.toml");
          ADD_FAILURE() << section << "." << k.name << " = " << literal(outside) << " accepted";
        } catch (const InputError& e) {
          EXPECT_EQ(e.key(), std::string(section) + "." + k.name);
          if (!narrowed) {
            EXPECT_EQ(e.allowed(), allowed_text(k)) << section << "." << k.name;
          }
        }
        if (!open && !narrowed) {
          const std::string good = base + "[" + section + "]\n" + k.name + " = " + literal(bound) + "\n";
          EXPECT_NO_THROW(load_scene_text(good, "r.toml")) << section << "." << k.name << " = " << bound;
        }
        ++checked;
      }
    }
  }
  return checked;
}

struct BadScene {
  const char* name;       // test name
  std::string text;       // the scene
  std::string key;        // expected InputError::key()
  int line;               // expected InputError::line()
  std::string allowed;    // expected substring of InputError::allowed()
  std::string message;    // expected substring of what() (besides file, key and allowed)
};

// Loads c.text as "bad.toml" and checks the InputError: file, key, line, allowed range,
// and that the message itself carries file:line, the key and the allowed range.
inline void expect_rejected(const BadScene& c) {
  try {
    load_scene_text(c.text, "bad.toml");
    FAIL() << "scene was accepted:\n" << c.text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "bad.toml") << what;
    EXPECT_EQ(e.key(), c.key) << what;
    EXPECT_EQ(e.line(), c.line) << what;
    EXPECT_NE(e.allowed().find(c.allowed), std::string::npos) << "allowed = " << e.allowed() << "\n" << what;
    EXPECT_NE(what.find("bad.toml:" + std::to_string(c.line)), std::string::npos) << what;
    EXPECT_NE(what.find("'" + c.key + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("(allowed: " + e.allowed() + ")"), std::string::npos) << what;
    EXPECT_NE(what.find(c.message), std::string::npos) << what;
  }
}

}  // namespace bubbles::testing
