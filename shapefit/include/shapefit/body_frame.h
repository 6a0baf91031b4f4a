// The body frame of a particle: origin at the mesh's centre of mass, axes along its principal
// axes of inertia (ascending moments: x is the long axis).
#pragma once
#include "meshio/Mesh.h"
#include "meshio/mass_properties.h"

namespace shapefit {

struct BodyFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // body -> scan: x_scan = R x_body + t
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
};

// Inputs: the mesh's mass properties. Output: the frame (R = principal axes, t = centroid).
BodyFrame body_frame(const meshio::MassProperties& mp);

// Inputs: mesh in scan coordinates (m); frame. Output: the mesh in body coordinates.
meshio::Mesh to_body_frame(const meshio::Mesh& mesh, const BodyFrame& frame);

}  // namespace shapefit
