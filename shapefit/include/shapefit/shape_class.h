// The reference study's four shape classes (Coetzee & Nel 2014, sec. 3.1.1) and a reproducible
// rule for them. The study sorted by eye; we use Zingg's (1935) axis-ratio diagram, where the
// study's words map one to one onto Zingg's regions:
//   equant ("close to cubical"):             I/L > 2/3 and S/I > 2/3   (Zingg: spheroid)
//   long ("two similar axes, one much larger"): I/L <= 2/3 and S/I > 2/3 (Zingg: rod / prolate)
//   flat ("one axis much shorter"):          I/L > 2/3 and S/I <= 2/3  (Zingg: disc / oblate)
//   intermediate ("none of the above"):      I/L <= 2/3 and S/I <= 2/3 (Zingg: blade)
#pragma once
#include <string>

namespace shapefit {

enum class ShapeClass { equant, long_, flat, intermediate };

// The thresholds are parameters, so a user can move them (Zingg's 2/3 is the default).
struct ClassThresholds {
  double elongation_split = 2.0 / 3.0;  // I/L at or below this: one axis much longer
  double flatness_split = 2.0 / 3.0;    // S/I at or below this: one axis much shorter
};

// Inputs: elongation I/L and flatness S/I, each in (0, 1]. Output: the class.
ShapeClass shape_class(double elongation, double flatness, const ClassThresholds& t = {});

// "equant", "long", "flat", "intermediate".
std::string shape_class_name(ShapeClass c);
// Inverse of shape_class_name; throws std::invalid_argument for other names.
ShapeClass parse_shape_class(const std::string& name);

}  // namespace shapefit
