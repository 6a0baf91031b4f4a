// The contract between geometry and physics: a clump of spheres with its mass models.
// Plain values, SI units, units in the names. Includes no project code.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

namespace clumplib {

struct Sphere {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  double radius_m = 0;
};

// How a clump's mass, centre of mass and inertia are obtained (Coetzee & Nel 2014, sec. 3.2.1:
// their bulk density grew with N because overlaps were counted twice).
enum class MassModelKind {
  uncorrected,  // every sphere at the particle density, overlaps counted twice (PFC3D default)
  union_,       // density scaled so the clump weighs rho * V_union; inertia of the union
  mesh          // mass rho * V_mesh, centre of mass and inertia of the scanned rock
};
constexpr std::array<MassModelKind, 3> kMassModelKinds{MassModelKind::uncorrected,
                                                       MassModelKind::union_, MassModelKind::mesh};
std::string mass_model_name(MassModelKind k);  // "uncorrected", "union", "mesh"
// Throws std::invalid_argument for another name.
MassModelKind parse_mass_model(const std::string& name);

struct MassModel {
  double mass_kg = 0;
  Eigen::Vector3d centre_of_mass_m = Eigen::Vector3d::Zero();  // in the frame of the spheres
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();      // about centre_of_mass_m
};

// How well the spheres represent the rock. Percentages are of the mesh volume.
struct ClumpMetrics {
  double mesh_volume_m3 = 0;
  double union_volume_m3 = 0;
  double sphere_volume_sum_m3 = 0;    // overlaps counted twice
  double overlap_ratio = 0;           // sphere_volume_sum / union_volume (1 = no overlap)
  double volume_error_pct = 0;        // (V_union - V_mesh) / V_mesh * 100
  double missing_volume_pct = 0;      // rock not covered by spheres
  double excess_volume_pct = 0;       // spheres outside the rock
  double rms_surface_distance_m = 0;  // mesh vertices to the union's surface
  double max_surface_distance_m = 0;
  double voxel_size_m = 0;  // spacing of the column grid the volumes were measured on
};

// A clump in its body frame: origin at the rock's centre of mass, axes along its principal axes
// of inertia (both from the mesh). body_to_scan maps body coordinates to the scan's own:
// x_scan = rotation * x_body + translation_m.
struct Clump {
  std::vector<Sphere> spheres;  // body frame
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  ClumpMetrics metrics;
  std::array<MassModel, 3> mass_models;  // indexed by MassModelKind, body frame
  const MassModel& mass(MassModelKind k) const { return mass_models[static_cast<int>(k)]; }
};

}  // namespace clumplib
