#include "shapefit/body_frame.h"

namespace shapefit {

BodyFrame body_frame(const meshio::MassProperties& mp) {
  BodyFrame f;
  f.rotation = mp.principal_axes;
  f.translation_m = mp.centroid_m;
  return f;
}

meshio::Mesh to_body_frame(const meshio::Mesh& mesh, const BodyFrame& frame) {
  meshio::Mesh b = mesh;
  for (int i = 0; i < b.V.rows(); ++i)
    b.V.row(i) = (frame.rotation.transpose() * (mesh.V.row(i).transpose() - frame.translation_m))
                     .transpose();
  return b;
}

}  // namespace shapefit
