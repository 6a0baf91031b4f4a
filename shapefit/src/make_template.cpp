#include "shapefit/make_template.h"

#include "meshio/mass_properties.h"
#include "shapefit/shape_descriptors.h"

namespace shapefit {

clumplib::Template make_template(const meshio::Mesh& scan, const std::string& name,
                                 const std::string& source, const std::string& content_hash,
                                 const std::string& unit, const std::vector<int>& Ns,
                                 FitOptions o) {
  const meshio::MassProperties mp = meshio::mass_properties(scan);
  const ShapeDescriptors d = shape_descriptors(scan, mp);
  clumplib::Template t;
  t.name = name;
  t.source = source;
  t.content_hash = content_hash;
  t.unit = unit;
  t.shape_class = shape_class_name(d.shape_class);
  t.equivalent_diameter_m = mp.equivalent_diameter_m;
  t.mesh_volume_m3 = mp.volume_m3;
  t.elongation = d.elongation;
  t.flatness = d.flatness;
  t.sphericity = d.sphericity;
  t.convexity = d.convexity;
  for (int n : Ns) {
    o.spheres = n;
    const FitReport r = fit_clump(scan, o);
    t.clumps.push_back({n, r.clump, r.seconds});
  }
  return t;
}

}  // namespace shapefit
