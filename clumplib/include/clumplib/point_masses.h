// Per-sphere masses for engines that build a clump's mass properties from its spheres (Yade) or
// apply gravity per sphere (LAMMPS): they must sum to the body's mass and put its centre of mass
// where the mass model says, or gravity makes a spurious torque on every clump.
#pragma once
#include <Eigen/Dense>
#include <stdexcept>
#include <vector>

#include "clumplib/Clump.h"

namespace clumplib {

// Inputs: spheres (n, m), total mass (kg), target centre of mass (m, same frame); optionally
// principal_axes (columns, same frame) of the body's inertia.
// Output: n positive masses m_i with sum m_i = mass_kg and sum m_i c_i = mass_kg * com_m, the
// closest (in relative entropy) to masses proportional to sphere volume: m_i ~ V_i exp(l . a_i),
// a_i the constraint features of sphere i, l found by Newton's method on the convex dual.
// With principal_axes, the products of inertia of the point masses (plus each sphere's own
// isotropic 2/5 m r^2) also vanish in those axes, so a sum over the spheres has the body's
// principal axes.
// Throws std::invalid_argument when no positive masses meet the constraints (for the centre of
// mass alone: it is not strictly inside the convex hull of the sphere centres).
std::vector<double> point_masses(const std::vector<Sphere>& spheres, double mass_kg,
                                 const Eigen::Vector3d& com_m,
                                 const Eigen::Matrix3d* principal_axes = nullptr);

}  // namespace clumplib
