#include "dem/virtual_lab.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "dem/dem_error.h"

namespace dem {

namespace {

const std::string kMaterialDensity = "material.particle_density_kg_m3";

// The smallest uncertainty a measured scalar is given, whatever its repeats say: a lab reads a
// scale to about 1 %, an inclinometer to half a degree.
double uncertainty_floor(const std::string& quantity, double value) {
  if (quantity.find("angle_deg") != std::string::npos) return 0.5;
  if (quantity == "porosity" || quantity == "rolled_fraction") return 0.005;
  if (quantity == "friction_coefficient") return 0.01;
  if (quantity == "stiffening") return 0.02;
  if (quantity == "runout_time_s") return 0.01;  // a video at 100 frames a second
  return 0.01 * std::abs(value);
}

// The finite-size correction on a lab result: bulk density times the factor, and the solid
// fraction 1 - porosity too (the clumps' own volume does not change with the box).
void correct_bulk_density(LabResult& r, double factor) {
  if (factor == 1) return;
  for (auto& [k, v] : r.value) {
    if (k == "fill.bulk_density_kg_m3") {
      v *= factor;
      r.spread[k] *= factor;
    } else if (k == "fill.porosity") {
      v = 1 - (1 - v) * factor;
      r.spread[k] *= factor;
    }
  }
}

LabResult run_lab_as_run(const clumplib::Library& lib, const Microproperties& m,
                         const std::vector<std::string>& keys, const LabOptions& o) {
  LabResult out;
  if (o.recall && o.recall(m, keys, o, out)) return out;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> known = measurable_responses();
  std::vector<std::string> experiments;
  for (const std::string& k : keys) {
    if (std::find(known.begin(), known.end(), k) == known.end())
      throw DemError("unknown response '" + k + "'", "docs/calibration.md lists them");
    const std::string e = k.substr(0, k.find('.'));
    if (e != "material" &&
        std::find(experiments.begin(), experiments.end(), e) == experiments.end())
      experiments.push_back(e);
  }
  // The repose test starts from the bulk density test's full box and reports its results too
  // ("fill.<result>"): a lab that needs both fills the box once.
  const auto fill_it = std::find(experiments.begin(), experiments.end(), "fill");
  const bool fill_in_repose =
      fill_it != experiments.end() &&
      std::find(experiments.begin(), experiments.end(), "repose") != experiments.end();
  if (fill_in_repose) experiments.erase(fill_it);
  const Properties props = to_properties(m);
  std::vector<ExperimentResult> results(experiments.size());
  tbb::task_arena arena(std::max(1, o.jobs));
  arena.execute([&] {
    tbb::parallel_for(size_t(0), experiments.size(), [&](size_t i) {
      ExperimentOptions eo;
      eo.particles = o.particles;
      eo.seeds = o.seeds;
      eo.seed = o.seed;
      results[i] = run_experiment(experiments[i], lib, props, eo);
    });
  });
  out.seeds = o.seeds;
  for (const std::string& k : keys) {
    if (k == kMaterialDensity) {
      out.value[k] = m.particle_density_kg_m3;
      out.spread[k] = 0;
      continue;
    }
    std::string e = k.substr(0, k.find('.')), q = k.substr(k.find('.') + 1);
    if (e == "fill" && fill_in_repose) e = "repose", q = "fill." + q;
    const ExperimentResult& r =
        results[std::find(experiments.begin(), experiments.end(), e) - experiments.begin()];
    out.value[k] = r.scalar(q);
    out.spread[k] = o.seeds > 1 ? r.scalar(q + "_spread") : 0.0;
    if (!std::isfinite(out.value[k]))
      throw DemError(e + " gave no value for " + q,
                     "the run did not reach the state it measures (e.g. no flow)");
  }
  for (size_t i = 0; i < experiments.size(); ++i)
    for (Curve c : results[i].curves) {
      if (c.name.rfind("fill.", 0) == 0) {  // the box of the repose test, as the fill test's
        if (!fill_in_repose) continue;
        c.name = c.name.substr(5);
        out.curves.push_back({"fill", c});
      } else {
        out.curves.push_back({experiments[i], c});
      }
    }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.progress) o.progress("lab run in " + std::to_string(out.wall_s) + " s");
  if (o.remember) o.remember(m, keys, o, out);
  return out;
}

}  // namespace

LabResult run_lab(const clumplib::Library& lib, const Microproperties& m,
                  const std::vector<std::string>& keys, const LabOptions& o) {
  // Kept runs are kept as run: the correction is applied on the way out.
  LabResult out = run_lab_as_run(lib, m, keys, o);
  correct_bulk_density(out, o.bulk_density_factor);
  return out;
}

SizeCorrection size_correction(const clumplib::Library& lib, const Microproperties& m,
                               int measured_particles, const LabOptions& o) {
  SizeCorrection c;
  c.measured_particles = measured_particles;
  c.lab_particles = o.particles;
  if (measured_particles == o.particles) return c;
  const auto t0 = std::chrono::steady_clock::now();
  const Properties props = to_properties(m);
  auto bulk = [&](int particles, int seeds) {
    ExperimentOptions eo;
    eo.particles = particles;
    eo.seeds = seeds;
    eo.seed = o.seed;
    return run_experiment("fill", lib, props, eo).scalar("bulk_density_kg_m3");
  };
  // About as many clumps poured at each size, so the two means are about as steady.
  auto seeds_for = [&](int particles, int other) {
    if (particles == 0) return 1;
    const int other_n = other == 0 ? 1000 : other;
    return std::clamp(3 * other_n / std::max(1, particles), 3, 12);
  };
  c.lab_seeds = seeds_for(o.particles, measured_particles);
  const int measured_seeds = seeds_for(measured_particles, o.particles);
  double lab = 0, measured = 0;
  tbb::task_arena arena(std::max(1, std::min(2, o.jobs)));
  arena.execute([&] {
    tbb::parallel_invoke([&] { lab = bulk(o.particles, c.lab_seeds); },
                         [&] { measured = bulk(measured_particles, measured_seeds); });
  });
  if (!(lab > 0) || !(measured > 0))
    throw DemError("the fill test gave no bulk density for the size correction",
                   "check the library and properties, or use --no-size-correction");
  c.lab_size_kg_m3 = lab;
  c.measured_size_kg_m3 = measured;
  c.factor = measured / lab;
  c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

MeasuredData measure(const clumplib::Library& lib, const Microproperties& m,
                     const std::vector<std::string>& keys, const LabOptions& o, double noise_pct,
                     uint64_t noise_seed) {
  if (!(noise_pct >= 0 && noise_pct < 50)) throw DemError("noise must be from 0 to 50 %", "e.g. 2");
  const LabResult lab = run_lab(lib, m, keys, o);
  std::mt19937_64 rng(noise_seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  MeasuredData d;
  d.source = "rockclump measure";
  for (const std::string& k : keys) {
    Response r;
    r.experiment = k.substr(0, k.find('.'));
    r.quantity = k.substr(k.find('.') + 1);
    const double v = lab.value.at(k);
    r.value = v * (1 + noise_pct / 100 * normal(rng));
    const double se = lab.spread.at(k) / std::sqrt(double(o.seeds));
    const double floor = uncertainty_floor(r.quantity, v);
    r.uncertainty = std::sqrt(se * se + std::pow(noise_pct / 100 * v, 2) + floor * floor);
    d.responses.push_back(r);
  }
  d.curves = lab.curves;
  return d;
}

}  // namespace dem
