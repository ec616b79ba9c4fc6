#pragma once
/// @file
/// The shipped scenes the tests share, each loaded once per test binary (instead of a
/// `sandPool()` redefined in every test file).

#include <string>

#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm::test {

/// environments/sand_pool.yaml (two gantries over a sand pool: crossing, head_on, ...).
inline const scene::Scene& sandPool() {
  static const scene::Scene s = scene::Scene::fromFile(sourcePath("environments/sand_pool.yaml"));
  return s;
}

/// environments/portal_cell.yaml (loader and unloader around a press: transfer).
inline const scene::Scene& portalCell() {
  static const scene::Scene s = scene::Scene::fromFile(sourcePath("environments/portal_cell.yaml"));
  return s;
}

}  // namespace multiarm::test
