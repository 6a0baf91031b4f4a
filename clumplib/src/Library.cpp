#include "clumplib/Library.h"

#include <algorithm>
#include <cmath>

namespace clumplib {

const TemplateClump* Template::with_spheres(int n) const {
  for (const auto& c : clumps)
    if (c.spheres == n) return &c;
  return nullptr;
}

std::map<std::string, ClassStatistics> class_statistics(const std::vector<Template>& templates) {
  std::map<std::string, ClassStatistics> out;
  for (const Template& t : templates) {
    ClassStatistics& s = out[t.shape_class];
    const double r = t.equivalent_diameter_m / 2;
    if (s.count == 0) s.rmin_m = s.rmax_m = r;
    s.rmin_m = std::min(s.rmin_m, r);
    s.rmax_m = std::max(s.rmax_m, r);
    s.rave_m += r;
    ++s.count;
  }
  for (auto& [name, s] : out) {
    s.rave_m /= s.count;
    s.fraction = static_cast<double>(s.count) / templates.size();
  }
  return out;
}

}  // namespace clumplib
