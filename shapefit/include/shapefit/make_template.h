// One library template from one scan: descriptors, class, and a clump for each requested N.
#pragma once
#include <string>
#include <vector>

#include "clumplib/Library.h"
#include "meshio/Mesh.h"
#include "shapefit/fit_clump.h"

namespace shapefit {

// Inputs: the scan (closed, m) and its identity (name, source path, content hash, unit); the N
//   to fit, each with `options` (options.spheres is ignored). Output: the template, clumps in the
//   order of Ns.
clumplib::Template make_template(const meshio::Mesh& scan, const std::string& name,
                                 const std::string& source, const std::string& content_hash,
                                 const std::string& unit, const std::vector<int>& Ns,
                                 FitOptions options);

}  // namespace shapefit
