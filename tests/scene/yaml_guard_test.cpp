// The YAML guard (issue #19, defects 8, 16, 21): hostile YAML is refused with one message naming
// the file, the key path and the line, before yaml-cpp builds a node tree.
#include <gtest/gtest.h>

#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/scene/yaml_guard.hpp"
#include "support/test_support.hpp"

namespace multiarm::scene {
namespace {

using multiarm::test::readFile;
using multiarm::test::sourcePath;

/// The message checkYaml throws ("no error" when it accepts the text).
std::string guardError(const std::string& text, const YamlLimits& limits = {}) {
  try {
    checkYaml(text, "g.yaml", limits);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlGuard, ShippedScenesPass) {
  for (const char* scene : {"sand_pool.yaml", "portal_cell.yaml", "thesis_robots.yaml", "three_gantries.yaml"}) {
    const std::string path = sourcePath(std::string("environments/") + scene);
    EXPECT_EQ(guardError(readYamlFile(path)), "no error") << scene;
  }
  // Anchors and aliases, flow and block style: valid YAML stays valid.
  EXPECT_EQ(guardError("a: &x [1, 2]\nb: *x\nc: {d: 1, e: [1, {f: 2}]}\n? g\n: h\n"), "no error");
}

// Found by the scene fuzzer (issue #19): a map as a key (`? set_down: {...}`) made yaml-cpp's
// conversion of the key to a name throw out of the scene loader (exit 3, "internal error").
// The guard refuses map and list keys, naming where.
TEST(YamlGuard, MapOrListKeysAreRefused) {
  const std::string map_key = guardError("problems:\n  - name: move\n    ? set_down: {only: [2, 2]}\n");
  EXPECT_NE(map_key.find("a map used as a key in 'problems[0]' at line 3"), std::string::npos) << map_key;
  const std::string list_key = guardError("a: 1\n? [1, 2]\n: g\n");
  EXPECT_NE(list_key.find("a list used as a key"), std::string::npos) << list_key;
}

// Defect 16: yaml-cpp keeps one of two equal keys silently; the guard names both lines.
TEST(YamlGuard, DuplicateKeysNameBothLines) {
  EXPECT_EQ(guardError("name: s\nsafety_distance: 0.1\nunits: SI\nsafety_distance: 0.2\n"),
            "g.yaml: duplicate key 'safety_distance' in the top level at lines 2 and 4 (YAML would keep one of them "
            "silently)");
  EXPECT_EQ(guardError("robots:\n  - name: a\n  - name: b\n    urdf: x\n    name: c\n"),
            "g.yaml: duplicate key 'name' in 'robots[1]' at lines 3 and 5 (YAML would keep one of them silently)");
  EXPECT_NE(guardError("p: {start: {a: 1, a: 2}}\n").find("duplicate key 'a' in 'p.start' at lines 1 and 1"),
            std::string::npos);
  // The same key in two different maps is fine.
  EXPECT_EQ(guardError("a: {x: 1}\nb: {x: 1}\nc: [{x: 1}, {x: 2}]\n"), "no error");
}

// Defect 3's YAML twin and 21: deep nesting is refused by the guard (one clear line), before
// yaml-cpp's recursive parser goes deep.
TEST(YamlGuard, NestingDepthIsCapped) {
  YamlLimits limits;
  EXPECT_EQ(guardError(std::string(64, '[') + std::string(64, ']')), "no error");
  EXPECT_NE(guardError(std::string(65, '[') + std::string(65, ']'))
                .find("g.yaml: nested deeper than 64 levels (the limit) under "),
            std::string::npos);
  const std::string m = guardError("robots:\n  - base: " + std::string(200000, '['));
  EXPECT_NE(m.find("nested deeper than 64 levels (the limit) under 'robots[0].base"), std::string::npos) << m;
  EXPECT_NE(m.find("at line 2"), std::string::npos) << m;
  limits.max_depth = 3;
  EXPECT_NE(guardError("a: {b: {c: 1}}\n", limits).find("no error"), std::string::npos);
  EXPECT_NE(guardError("a: {b: {c: [1]}}\n", limits).find("nested deeper than 3 levels"), std::string::npos);
}

// Defect 8: a huge value under an unknown key is named by the node cap, never expanded.
TEST(YamlGuard, NodeCountIsCappedNamingTheKey) {
  YamlLimits limits;
  limits.max_nodes = 1000;
  std::string junk = "name: s\nunits: SI\njunk:\n";
  for (int i = 0; i < 2000; ++i) junk += "  - 1\n";
  const std::string m = guardError(junk, limits);
  EXPECT_NE(m.find("g.yaml: more than 1000 YAML nodes (the limit), reached under 'junk["), std::string::npos) << m;
  // Aliases count expanded: ten levels of ten aliases ("billion laughs") are 10^10 nodes.
  std::string laughs = "l0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int level = 1; level < 10; ++level) {
    const std::string prev = "*l" + std::to_string(level - 1);
    laughs += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) laughs += (k ? ", " : "") + prev;
    laughs += "]\n";
  }
  EXPECT_NE(guardError(laughs).find("YAML nodes (the limit), reached under 'l6"), std::string::npos)
      << guardError(laughs);
}

TEST(YamlGuard, SizeNulAndSyntax) {
  YamlLimits limits;
  limits.max_bytes = 100;
  EXPECT_EQ(guardError(std::string(101, ' '), limits), "g.yaml: YAML file is larger than the limit of 100 bytes");
  EXPECT_EQ(guardError(std::string(100, ' '), limits), "no error");
  EXPECT_EQ(guardError(std::string("a: 1\nb: x\0y\n", 12)),
            "g.yaml: NUL byte at line 2, column 5 (a YAML file is text)");
  EXPECT_NE(guardError("robots: [\n").find("g.yaml: malformed YAML: "), std::string::npos);
  EXPECT_NE(guardError("a: 1\n---\nb: 2\n").find("more than one YAML document"), std::string::npos);
}

TEST(YamlGuard, ReadsAtMostTheCap) {
  YamlLimits limits;
  limits.max_bytes = std::size_t{1} << 20;
  auto readError = [&](const std::string& path) {
    try {
      readYamlFile(path, limits);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(readError("/dev/zero"), "/dev/zero: YAML file is larger than the limit of 1 MiB");
  const std::string dir = sourcePath("environments");
  EXPECT_EQ(readError(dir), dir + ": is a directory, not a YAML file");
  EXPECT_EQ(readError(""), "the YAML file path is empty");
  EXPECT_EQ(readYamlFile(sourcePath("environments/sand_pool.yaml")),
            readFile(sourcePath("environments/sand_pool.yaml")));
}

// The scene loader runs the guard: on a file and on text.
TEST(YamlGuard, SceneLoaderIsGuarded) {
  std::string scene = readFile(sourcePath("environments/sand_pool.yaml"));
  scene += "\nsafety_distance: 0.5\n";
  try {
    Scene::fromString(scene, "dup.yaml", sourcePath("environments"));
    ADD_FAILURE() << "duplicate safety_distance accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("dup.yaml: duplicate key 'safety_distance' in the top level at lines "),
              std::string::npos)
        << e.what();
  }
  try {
    Scene::fromFile("/dev/zero");
    ADD_FAILURE() << "/dev/zero accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: YAML file is larger than the limit of 32 MiB"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace multiarm::scene
