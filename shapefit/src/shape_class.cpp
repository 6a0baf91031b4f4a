#include "shapefit/shape_class.h"

#include <stdexcept>

namespace shapefit {

ShapeClass shape_class(double elongation, double flatness, const ClassThresholds& t) {
  const bool long_axis = elongation <= t.elongation_split;
  const bool short_axis = flatness <= t.flatness_split;
  if (!long_axis && !short_axis) return ShapeClass::equant;
  if (long_axis && !short_axis) return ShapeClass::long_;
  if (!long_axis && short_axis) return ShapeClass::flat;
  return ShapeClass::intermediate;
}

std::string shape_class_name(ShapeClass c) {
  switch (c) {
    case ShapeClass::equant:
      return "equant";
    case ShapeClass::long_:
      return "long";
    case ShapeClass::flat:
      return "flat";
    case ShapeClass::intermediate:
      return "intermediate";
  }
  return "intermediate";
}

ShapeClass parse_shape_class(const std::string& name) {
  if (name == "equant") return ShapeClass::equant;
  if (name == "long") return ShapeClass::long_;
  if (name == "flat") return ShapeClass::flat;
  if (name == "intermediate") return ShapeClass::intermediate;
  throw std::invalid_argument("unknown shape class '" + name + "'");
}

}  // namespace shapefit
