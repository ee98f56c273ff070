// Test support for isoz_dc: the synthetic shapes and their known topology.
#pragma once

#include <string>
#include <vector>

#include "support/shapes.h"

namespace isoz::test {

struct DcCase {
  std::string name;
  int levels;
  InsideFn inside;
  int components = -1;  // known number of surfaces (-1: not known in advance)
  int genus = -1;       // known total genus
};

inline std::vector<DcCase> shapeCases() {
  return {
      {"sphere", 6, sphere(31.3, 32.1, 30.7, 20.2), 1, 0},
      {"torus", 6, torus(32, 32, 32, 18, 6.5), 1, 1},
      {"nested shells", 6, nestedShells(32.2, 6, 14, 24), 3, 0},
      {"gyroid", 6, gyroid(32, 29, 16)},
      {"box touching the domain boundary", 5, box(0, 0, 0, 20, 32, 9), 1, 0},
      {"single voxel", 4, box(5, 9, 3, 5, 9, 3), 1, 0},
  };
}

// Random sign fields: the hardest cases for the sheet table and the splits.
inline std::vector<DcCase> randomCases(int seeds, int levels) {
  std::vector<DcCase> out;
  const double densities[] = {0.1, 0.3, 0.5, 0.7, 0.9};
  const int n = 1 << levels;
  for (int s = 0; s < seeds; ++s)
    for (double p : densities)
      out.push_back({"random p=" + std::to_string(p) + " seed=" + std::to_string(s), levels,
                     randomSigns(std::uint32_t(1000 + s), p, n)});
  return out;
}

}  // namespace isoz::test
