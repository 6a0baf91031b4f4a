#include "shapefit/shape_class.h"

#include <gtest/gtest.h>

using shapefit::ShapeClass;

TEST(ShapeClass, ZinggRegionsMapOntoTheStudysFourClasses) {
  EXPECT_EQ(shapefit::shape_class(0.9, 0.9), ShapeClass::equant);
  EXPECT_EQ(shapefit::shape_class(0.5, 0.9), ShapeClass::long_);
  EXPECT_EQ(shapefit::shape_class(0.9, 0.5), ShapeClass::flat);
  EXPECT_EQ(shapefit::shape_class(0.5, 0.5), ShapeClass::intermediate);
}

TEST(ShapeClass, ThresholdsAreParameters) {
  shapefit::ClassThresholds t;
  t.elongation_split = 0.5;
  EXPECT_EQ(shapefit::shape_class(0.6, 0.9, t), ShapeClass::equant);
  EXPECT_EQ(shapefit::shape_class(0.6, 0.9), ShapeClass::long_);
}

TEST(ShapeClass, NamesRoundTrip) {
  for (ShapeClass c :
       {ShapeClass::equant, ShapeClass::long_, ShapeClass::flat, ShapeClass::intermediate})
    EXPECT_EQ(shapefit::parse_shape_class(shapefit::shape_class_name(c)), c);
  EXPECT_THROW(shapefit::parse_shape_class("round"), std::invalid_argument);
}
