// The angle of repose of a pile left on a square platform (Coetzee & Nel 2014, sec. 3.1.2: the
// 300 mm box's four sides removed, the angle read on the pile's flanks by an inclinometer and by
// image processing of its profile).
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "dem/world.h"

namespace dem {

struct PileAngles {
  // One per half-flank with enough surface to fit (up to 8): the flank of side x0 split at the
  // side's midline into its two halves, then x1, y0, y1. Degrees, >= 0.
  std::vector<double> angles_deg;
  // The surface the fits used: {distance from the centre along the side's normal (m), height
  // (m)} per grid cell, for each half-flank in the order above (empty where none was fitted).
  std::vector<std::vector<Eigen::Vector2d>> profiles;
};

// Inputs: the world's active spheres (where its last step or prepare() put them); the platform,
// the square [0, side_m] x [0, side_m] at height 0 (m); n, the height map's cells along a side.
// The free surface is the upper envelope of the spheres above the platform, sampled at the
// centres of n x n cells (a cell no sphere covers is bare platform and not surface). A flank is
// the part of the platform nearer to one side than to the others. Each half-flank's angle is the
// steepest slope of the least-squares plane through its surface cells from 20 % to 90 % of the
// way from the centre to the edge (the crest and the rim left out), as an inclinometer laid on
// the flank reads it; 0 if that plane rises towards the edge. A flat plane fits a pyramid's flank
// exactly and a cone's to within a few per cent of its slope. Output: the angles and the sampled
// profiles.
PileAngles pile_angle(const World& world, double side_m, int n = 64);

}  // namespace dem
