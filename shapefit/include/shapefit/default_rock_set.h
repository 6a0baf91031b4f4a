// The embedded default data set: rock meshes made to the reference study's Table 1
// (Coetzee & Nel 2014): 50 particles, 16 % equant, 20 % long, 24 % flat, 40 % intermediate,
// equivalent radius per class between Rmin and Rmax with mean Rave.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "meshio/Mesh.h"
#include "shapefit/shape_class.h"

namespace shapefit {

struct GeneratedRock {
  std::string name;         // "rock_07_long"
  ShapeClass target_class;  // the class it was drawn for (and, checked, lands in)
  meshio::Mesh mesh;        // metres
};

// Inputs: seed; count (50 in the study). Output: the rocks. Per class the count follows the
// study's percentages; the equivalent radii are R = Rmin + (Rmax - Rmin) u^p over stratified u
// with u = 0 and u = 1 included (so Rmin and Rmax are met) and p solved so the mean is Rave;
// axis ratios are drawn inside the class's Zingg region with a margin of 0.05, and a rock whose
// measured class differs from its target is drawn again (next seed).
std::vector<GeneratedRock> default_rock_set(uint64_t seed = 2014, int count = 50);

}  // namespace shapefit
