// The invariance check every method's tests share: one TOSCA model of each of several classes,
// described as it is, rigidly moved and uniformly scaled, and re-tessellated (midpoint
// subdivision); each copy's distance to its original is set against the distance from the
// original to the nearest model of another class. The tests assert their own bounds on these.
#pragma once

#include "io/mesh_io.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "mesh_variants.h"
#include "shared_data.h"
#include "kinds/describe.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace topomatch::testing {

// The classes of tosca5k/meshes/<name>.off the method tests use.
inline const std::vector<std::string>& invariance_models() {
  static const std::vector<std::string> names = {"cat0", "dog0", "horse0", "david0", "centaur0"};
  return names;
}

// (label, mesh) of tosca5k's meshes/<name>.off for each name found, in the order of `names`; empty
// when the set is absent (the caller skips), shorter when a model is missing (the caller fails).
inline std::vector<std::pair<std::string, TriangleSoup>> tosca_models(const std::vector<std::string>& names) {
  std::vector<std::pair<std::string, TriangleSoup>> picks;
  const auto rows = labelled_set("tosca5k");
  for (const std::string& name : names) {
    const std::string tail = "/" + name + ".off";
    for (const auto& r : rows)
      if (r.path.size() > tail.size() && r.path.compare(r.path.size() - tail.size(), tail.size(), tail) == 0)
        picks.push_back({r.label, read_mesh_file(r.path, MeshFormat::kAuto)});
  }
  return picks;
}

struct InvarianceCase {
  std::string label;
  Signature original, moved, subdivided;
  double moved_distance = 0, subdivided_distance = 0;
  double nearest_other = HUGE_VAL;  // from the original to the nearest model of another class
};

// One case per model of invariance_models() (see tosca_models for empty and short results).
inline std::vector<InvarianceCase> invariance_cases(const DescribeOptions& describe,
                                                    const DistanceOptions& distance = {}) {
  const auto picks = tosca_models(invariance_models());
  std::vector<InvarianceCase> cases(picks.size());
  const auto sign = [&](const TriangleSoup& soup) { return describe_mesh(repair_mesh(soup).mesh, describe); };
  for (size_t i = 0; i < picks.size(); ++i) {
    cases[i].label = picks[i].first;
    cases[i].original = sign(picks[i].second);
  }
  for (size_t i = 0; i < picks.size(); ++i) {
    InvarianceCase& c = cases[i];
    for (size_t j = 0; j < picks.size(); ++j)
      if (j != i)
        c.nearest_other = std::min(c.nearest_other, signature_distance(c.original, cases[j].original, distance));
    c.moved = sign(moved_and_scaled(picks[i].second));
    c.subdivided = sign(subdivided(picks[i].second));
    c.moved_distance = signature_distance(c.original, c.moved, distance);
    c.subdivided_distance = signature_distance(c.original, c.subdivided, distance);
  }
  return cases;
}

}  // namespace topomatch::testing
