#include "dem/calibrate.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlopt.hpp>

#include "calibration_util.h"
#include "dem/dem_error.h"

namespace dem {

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

const Response& need(const MeasuredData& d, const std::string& key) {
  const Response* r = d.find(key);
  if (!r) throw DemError("the measured data has no " + key, "add it, or calibrate without it");
  return *r;
}

// All the measured responses the lab can simulate.
std::vector<std::string> simulated_keys(const MeasuredData& d) {
  std::vector<std::string> k;
  for (const Response& r : d.responses) k.push_back(r.key());
  return k;
}

// Residual of a simulated value in units of its uncertainty (in the surrogate's scale).
double z_score(const Response& r, double simulated, double sigma) {
  if (log_response(r.key()))
    return (transform(r.key(), simulated) - transform(r.key(), r.value)) /
           (sigma / std::abs(r.value));
  return (simulated - r.value) / sigma;
}

void fill_tables(CalibrationResult& c, const MeasuredData& d,
                 const std::vector<std::string>& params, const std::vector<std::string>& fitted) {
  for (const std::string& p : params)
    c.microproperties.push_back({p, c.initial.get(p), c.final.get(p), 0, true});
  for (const Response& r : d.responses) {
    CalibrationRow row{r.key(), NAN, NAN, r.value, false};
    if (c.initial_lab.value.count(r.key())) row.initial = c.initial_lab.value.at(r.key());
    if (c.final_lab.value.count(r.key())) row.final = c.final_lab.value.at(r.key());
    row.fitted = std::find(fitted.begin(), fitted.end(), r.key()) != fitted.end();
    c.responses.push_back(row);
  }
}

}  // namespace

FreeParameter free_parameter(const std::string& name) {
  if (name == "particle_density_kg_m3") return {name, 300, 20000, true, 1.3};
  if (name == "kn_N_m") return {name, 1e3, 1e10, true, 1.6};
  if (name == "youngs_modulus_Pa") return {name, 1e6, 1e12, true, 3.0};
  if (name == "friction") return {name, 0.05, 2.0, true, 1.4};
  if (name == "damping_ratio") return {name, 0.01, 1.0, true, 2.0};
  if (name == "rolling_friction") return {name, 0.0, 1.0, false, 0.3};
  if (name == "wall_friction") return {name, 0.05, 2.0, true, 1.4};
  throw DemError("unknown microproperty '" + name + "'", "");
}

double residual_sigma(const Response& r, const SeedNoise& noise, double share) {
  const auto it = noise.find(r.key());
  const double n = it == noise.end() ? 0.0 : it->second;
  return std::sqrt(r.uncertainty * r.uncertainty + std::max(0.0, share) * n * n);
}

std::vector<std::pair<std::string, std::string>> calibration_order(
    const std::vector<std::string>& free, const MeasuredData& d) {
  std::vector<std::pair<std::string, std::string>> order;
  auto add = [&](const std::string& n, const char* key) {
    if (d.find(key)) order.push_back({n, key});
  };
  for (const auto& n : free) {
    if (n == "particle_density_kg_m3") add(n, "fill.bulk_density_kg_m3");
    if (n == "friction") add(n, "repose.angle_deg");
    if (n == "wall_friction") add(n, "wall-friction.friction_coefficient");
    if (n == "kn_N_m" || n == "youngs_modulus_Pa")
      add(n, "compression.bulk_stiffness_full_size_N_m");
    if (n == "rolling_friction")
      if (const std::string* k = first_measured(rolling_fit_keys(), d)) add(n, k->c_str());
  }
  if (order.empty())
    throw DemError("the measured data hold none of the responses the calibration fits",
                   "fill.bulk_density_kg_m3, repose.angle_deg, "
                   "wall-friction.friction_coefficient or "
                   "compression.bulk_stiffness_full_size_N_m");
  return order;
}

Microproperties initial_microproperties(const MeasuredData& d) {
  Microproperties m;
  if (const Response* r = d.find("material.particle_density_kg_m3"))
    m.particle_density_kg_m3 = r->value;
  if (const Response* r = d.find("repose.angle_deg")) m.friction = std::tan(r->value * M_PI / 180);
  if (const Response* r = d.find("wall-friction.friction_coefficient")) m.wall_friction = r->value;
  m.kn_N_m = 1.72e6;
  m.damping_ratio = 0.05;
  return m;
}

CalibrationResult calibrate_stepwise(const clumplib::Library& lib, const MeasuredData& d,
                                     const Microproperties& initial,
                                     const std::vector<std::pair<std::string, std::string>>& order,
                                     const CalibrationOptions& o) {
  CalibrationResult c;
  c.method = "stepwise";
  c.initial = initial;
  std::vector<std::string> params, fitted;
  for (const auto& [p, k] : order) {
    need(d, k);
    params.push_back(p);
    fitted.push_back(k);
  }
  const std::vector<std::string> keys = simulated_keys(d);
  c.initial_lab = run_lab(lib, initial, keys, o.lab);
  c.runs.push_back({initial, c.initial_lab});
  Microproperties m = initial;
  for (int round = 1; round <= o.max_rounds && !c.converged; ++round) {
    double largest_change = 0;
    for (const auto& [name, key] : order) {
      const FreeParameter p = free_parameter(name);
      const Response& target = need(d, key);
      const double v = m.get(name);
      // The sweep's three runs are independent and each is one experiment: they run side by
      // side (each on one thread), and are taken in sweep order.
      std::vector<LabRun> sweep(3, LabRun{m, {}});
      for (int s = -1; s <= 1; ++s) {
        const double x = p.log_scale ? v * std::pow(p.step, s) : v + s * p.step;
        sweep[s + 1].micro.set(name, std::clamp(x, p.lo, p.hi));
      }
      LabOptions one = o.lab;
      one.jobs = 1;
      // A named copy: a structured binding cannot be captured by a lambda before C++20.
      const std::string sweep_key = key;
      tbb::task_arena arena(std::max(1, o.lab.jobs));
      arena.execute([&] {
        tbb::parallel_for(size_t(0), sweep.size(), [&](size_t i) {
          sweep[i].lab = run_lab(lib, sweep[i].micro, {sweep_key}, one);
        });
      });
      std::vector<double> u, y;
      for (const LabRun& r : sweep) {
        c.runs.push_back(r);
        u.push_back(coordinate(p, r.micro));
        y.push_back(transform(key, r.lab.value.at(key)));
      }
      // The straight line through the sweep, solved for the measured response.
      double su = 0, sy = 0, suu = 0, suy = 0;
      for (size_t i = 0; i < u.size(); ++i)
        su += u[i], sy += y[i], suu += u[i] * u[i], suy += u[i] * y[i];
      const double nn = static_cast<double>(u.size());
      const double slope = (nn * suy - su * sy) / (nn * suu - su * su);
      const double icpt = (sy - slope * su) / nn;
      double next = v;
      if (std::isfinite(slope) && std::abs(slope) > 1e-12) {
        const double uc = (transform(key, target.value) - icpt) / slope;
        // No wild extrapolation: at most two steps beyond the sweep.
        const double lo = p.log_scale ? v / (p.step * p.step) : v - 2 * p.step;
        const double hi = p.log_scale ? v * p.step * p.step : v + 2 * p.step;
        next = std::clamp(from_coordinate(p, uc), std::max(lo, p.lo), std::min(hi, p.hi));
      }
      const double change = std::abs(next - v) / std::max(std::abs(v), 1e-12);
      largest_change = std::max(largest_change, change);
      c.log.push_back("round " + std::to_string(round) + ": " + name + " " + fmt("%.4g", v) +
                      " -> " + fmt("%.4g", next) + " for " + key + " = " +
                      fmt("%.4g", target.value) + " (sweep slope " + fmt("%.3g", slope) + ")");
      m.set(name, next);
    }
    c.converged = largest_change < 0.02;
  }
  c.final = m;
  c.final_lab = run_lab(lib, m, keys, o.lab);
  c.runs.push_back({m, c.final_lab});
  fill_tables(c, d, params, fitted);
  return c;
}

namespace {

// Adds to `sum`, one response after another, the squared z-scores of the fitted responses as
// the surrogate predicts them at m (the joint fit's objective without its prior, and the measure
// its final point is chosen by).
void add_surrogate_chi2(double& sum, const Surrogate& s, const std::vector<const Response*>& fit,
                        const Microproperties& m, const CalibrationOptions& o) {
  for (const Response* r : fit) {
    const double z =
        z_score(*r, s.predict(r->key(), m), residual_sigma(*r, o.noise, 1.0 / o.lab.seeds));
    sum += z * z;
  }
}

}  // namespace

CalibrationResult calibrate_joint(const clumplib::Library& lib, const MeasuredData& d,
                                  const Microproperties& initial,
                                  const std::vector<FreeParameter>& free,
                                  const std::vector<std::string>& fit_keys,
                                  const CalibrationOptions& o, const std::vector<LabRun>& previous,
                                  const Surrogate* known) {
  CalibrationResult c;
  c.method = "joint";
  c.initial = initial;
  std::vector<const Response*> fit;
  for (const std::string& k : fit_keys) fit.push_back(&need(d, k));
  const std::vector<std::string> keys = simulated_keys(d);
  std::vector<std::string> free_names;
  for (const FreeParameter& p : free) free_names.push_back(p.name);
  std::vector<LabRun> family;
  for (const LabRun& r : previous)
    if (same_model(r.micro, initial, free_names)) family.push_back(r);
  auto run = [&](const Microproperties& m) {
    LabRun r{m, run_lab(lib, m, keys, o.lab)};
    c.runs.push_back(r);
    family.push_back(r);
    return r;
  };
  // The design: the centre, and one step along each parameter the runs do not yet vary and
  // `known` has no slope for.
  const LabRun* centre = nullptr;
  for (const LabRun& r : family) {
    bool same = true;
    for (const FreeParameter& p : free) same = same && r.micro.get(p.name) == initial.get(p.name);
    if (same) centre = &r;
  }
  c.initial_lab = centre ? centre->lab : run(initial).lab;
  for (const FreeParameter& p : free) {
    bool slope_known = false;
    for (const std::string& k : fit_keys)
      slope_known = slope_known || (known && known->slope(k, p.name) != 0);
    double lo = INFINITY, hi = -INFINITY;
    for (const LabRun& r : family) {
      lo = std::min(lo, r.micro.get(p.name));
      hi = std::max(hi, r.micro.get(p.name));
    }
    if (slope_known || hi > lo) continue;
    Microproperties m = initial;
    const double v = initial.get(p.name);
    m.set(p.name, std::clamp(p.log_scale ? v * p.step : v + p.step, p.lo, p.hi));
    run(m);
  }
  // The calibration ends at the verified point (the start included) that the last surrogate,
  // fitted to every run, puts nearest the fitted responses (chi2 over them), so that it is never
  // behind its start: a model that nests the start (an extension at its parameter's neutral
  // value) cannot end worse than it on a surrogate's whim. (Chosen by its own one-seed run
  // instead, the pick would follow that run's luck.)
  Microproperties last_ran = initial;  // where the next round's optimiser starts
  std::vector<std::pair<Microproperties, LabResult>> verified_points = {{initial, c.initial_lab}};
  for (int round = 1; round <= o.max_rounds; ++round) {
    const Surrogate s = Surrogate::fit(family, free, keys, known, &o.noise, o.surrogate_bend);
    // Weighted least squares on the surrogate, with a weak prior towards the start (a factor
    // of e^1.5 in log parameters, 0.5 in linear ones) so that a parameter no response pins
    // stays where it was instead of drifting.
    std::vector<double> x(free.size()), lo(free.size()), hi(free.size());
    for (size_t i = 0; i < free.size(); ++i) {
      x[i] = coordinate(free[i], last_ran);
      lo[i] = free[i].log_scale ? std::log(free[i].lo) : free[i].lo;
      hi[i] = free[i].log_scale ? std::log(free[i].hi) : free[i].hi;
      x[i] = std::clamp(x[i], lo[i], hi[i]);
    }
    struct Ctx {
      const Surrogate* s;
      const std::vector<FreeParameter>* free;
      const std::vector<const Response*>* fit;
      const Microproperties* start;
      const CalibrationOptions* o;
    } ctx{&s, &free, &fit, &initial, &o};
    auto objective = [](const std::vector<double>& u, std::vector<double>&, void* data) {
      const Ctx& k = *static_cast<Ctx*>(data);
      Microproperties m = *k.start;
      double f = 0;
      for (size_t i = 0; i < k.free->size(); ++i) {
        const FreeParameter& p = (*k.free)[i];
        m.set(p.name, from_coordinate(p, u[i]));
        const double prior = p.log_scale ? 1.5 : 0.5;
        const double du = (u[i] - coordinate(p, *k.start)) / prior;
        f += du * du;
      }
      add_surrogate_chi2(f, *k.s, *k.fit, m, *k.o);
      return f;
    };
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(free.size()));
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(objective, &ctx);
    opt.set_xtol_rel(1e-8);
    opt.set_maxeval(4000);
    double fmin = 0;
    try {
      opt.optimize(x, fmin);
    } catch (const std::exception&) {
      // BOBYQA may stop at its round-off limit: x holds the best point found.
    }
    Microproperties m = initial;
    for (size_t i = 0; i < free.size(); ++i) m.set(free[i].name, from_coordinate(free[i], x[i]));
    // The surrogate is linear and knows nothing of where the lab stops being physical: an
    // optimum far out (a soft spring under a heavy clump, say) may blow a run up. Then the run
    // is tried again halfway back to the last point that ran, up to three times, and the log
    // says so; the runs made there teach the next round's surrogate. When all four fail, the
    // rounds end.
    std::string backed_off;
    LabRun verified;
    bool ran = false;
    for (int attempt = 0; attempt < 4 && !ran; ++attempt) {
      try {
        verified = run(m);
        ran = true;
      } catch (const DemError& e) {
        backed_off += std::string(" (") + e.what() + ": halfway back)";
        for (const FreeParameter& p : free)
          m.set(p.name, from_coordinate(p, 0.5 * (coordinate(p, m) + coordinate(p, last_ran))));
      }
    }
    if (!ran) {
      c.log.push_back("round " + std::to_string(round) + ":" + backed_off +
                      " no run near the surrogate's optimum went through: stopped");
      if (o.lab.progress) o.lab.progress(c.log.back());
      break;
    }
    std::string line = "round " + std::to_string(round) + ":" + backed_off;
    for (size_t i = 0; i < free.size(); ++i)
      line += " " + free[i].name + " " + fmt("%.4g", m.get(free[i].name));
    double worst = 0;
    for (const Response* r : fit)
      worst = std::max(worst, std::abs(z_score(*r, verified.lab.value.at(r->key()),
                                               residual_sigma(*r, o.noise, 1.0 / o.lab.seeds))));
    c.log.push_back(line + fmt(" (surrogate chi2 %.3g; verified: worst |z| %.2f)", fmin, worst));
    if (o.lab.progress) o.lab.progress(c.log.back());
    verified_points.push_back({m, verified.lab});
    last_ran = m;
    if (worst < 2) {
      c.converged = true;
      break;
    }
  }
  {
    const Surrogate last = Surrogate::fit(family, free, keys, known, &o.noise, o.surrogate_bend);
    double best_chi2 = INFINITY;
    size_t kept = 0;
    for (size_t i = 0; i < verified_points.size(); ++i) {
      double chi2 = 0;
      add_surrogate_chi2(chi2, last, fit, verified_points[i].first, o);
      if (chi2 < best_chi2) best_chi2 = chi2, kept = i;
    }
    c.final = verified_points[kept].first;
    c.final_lab = verified_points[kept].second;
    c.log.push_back("kept " +
                    (kept == 0 ? std::string("the start") : "round " + std::to_string(kept)) +
                    fmt(" (chi2 %.3g over the fitted responses on the last surrogate)", best_chi2));
    if (o.lab.progress) o.lab.progress(c.log.back());
  }
  std::vector<std::string> params;
  for (const FreeParameter& p : free) params.push_back(p.name);
  fill_tables(c, d, params, fit_keys);
  return c;
}

}  // namespace dem
