// Shape descriptors of a scanned particle.
#pragma once
#include "meshio/Mesh.h"
#include "meshio/mass_properties.h"
#include "shapefit/shape_class.h"

namespace shapefit {

struct ShapeDescriptors {
  double elongation = 1;  // I/L from the principal dims (extents along the inertia axes)
  double flatness = 1;    // S/I
  double sphericity =
      1;                 // Wadell: area of the equal-volume sphere / area = pi^(1/3) (6V)^(2/3) / A
  double convexity = 1;  // V / V(convex hull), CGAL convex_hull_3
  ShapeClass shape_class = ShapeClass::equant;
};

// Inputs: mesh (closed, m) and its mass properties; class thresholds. Output: the descriptors.
ShapeDescriptors shape_descriptors(const meshio::Mesh& mesh, const meshio::MassProperties& mp,
                                   const ClassThresholds& t = {});

}  // namespace shapefit
