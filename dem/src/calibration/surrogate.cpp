// The surrogate of calibrate.h: per response, a linear model in the free parameters'
// coordinates, fitted by weighted least squares (minimum-norm where the runs do not vary a
// parameter, so that parameter keeps a slope of 0).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "calibration_util.h"
#include "dem/calibrate.h"
#include "dem/dem_error.h"

namespace dem {

bool slope_prior(const std::string& key, const std::string& param, double& mean, double& sd) {
  // Per e-fold of the parameter, in the response's transformed units (log for bulk density,
  // stiffness and discharge rates; degrees, fractions and coefficients as they are).
  auto prior = [&](double m, double s) {
    mean = m, sd = s;
    return true;
  };
  const std::string test = key.substr(0, key.find('.'));
  // The roll-off rig is built so that only the clumps' shape and their rolling resistance
  // matter: the plate's friction is the rig's own (rubber, 1.0), not the wall friction, no two
  // clumps touch, so the particle friction never acts, and the stiff limit takes the density
  // and the stiffness out. Its slope in every other parameter is zero by construction; what the
  // runs show of one is their chaos (a clump tips a step earlier or later), which is noise.
  if (test == "roll-off" && param != "rolling_friction")
    return prior(0, key == "roll-off.angle_deg"                                          ? 0.05
                    : key == "roll-off.runout_time_s" || key == "roll-off.drop_travel_m" ? 0.01
                                                                                         : 0.002);
  const bool density = param == "particle_density_kg_m3";
  if (!density && param != "kn_N_m" && param != "youngs_modulus_Pa") return false;
  if (key == "compression.bulk_stiffness_full_size_N_m")
    return prior(param == "kn_N_m" ? 0.8 : param == "youngs_modulus_Pa" ? 2.0 / 3 : 0, 0.3);
  if (key == "compression.stiffening") return prior(0, 0.2);  // the curve's shape
  // A clump's contacts in series: linear springs give a stiffness proportional to kn, Hertzian
  // ones E^(2/3) F^(1/3) at loads in weights (so density^(1/3) for them, 0 for linear: no
  // prior on the density, whose slope depends on the law); the shape depends on neither.
  if (key == "platen.stiffening") return prior(0, 0.02);
  if (key == "platen.stiffness_N_m") {
    if (density) return false;
    return prior(param == "kn_N_m" ? 1 : 2.0 / 3, 0.05);
  }
  if (key == "fill.bulk_density_kg_m3" || test == "hopper") return prior(density ? 1 : 0, 0.03);
  if (key == "fill.porosity") return prior(0, 0.01);
  if (key == "wall-friction.friction_coefficient") return prior(0, 0.02);
  if (key == "repose.angle_deg") return prior(0, 1.0);
  return false;
}

namespace {

double bend_correlation(const Eigen::MatrixXd& at, int r, const std::vector<double>& u,
                        const std::vector<double>& length) {
  double d2 = 0;
  for (size_t b = 0; b < length.size(); ++b)
    d2 += std::pow((at(r, static_cast<int>(b)) - u[b]) / length[b], 2);
  return std::exp(-0.5 * d2);
}

}  // namespace

// The Gaussian-process correction along linear-scale parameters (see calibrate.h): res are the
// straight line's residuals at the runs (run minus line), noise_t one seed's noise. The
// amplitude s^2 maximises the likelihood of res ~ N(0, s^2 C + V) (C the correlation between
// runs, V their noise: noise_t^2 / seeds) over a grid from 1e-3 to 1e2 noise_t^2, or 0 when
// that likelihood is no better than noise alone's.
void Surrogate::fit_bend(Model& model, const std::vector<FreeParameter>& params,
                         const std::vector<const LabRun*>& have, const Eigen::VectorXd& res,
                         double noise_t) {
  if (!(noise_t > 0)) return;
  const int n = static_cast<int>(have.size());
  for (int i : model.unknown) {
    if (params[i].log_scale) continue;
    std::vector<double> v;
    for (const LabRun* r : have) v.push_back(coordinate(params[i], r->micro));
    std::sort(v.begin(), v.end());
    const auto distinct = std::unique(v.begin(), v.end(),
                                      [](double a, double b) { return std::abs(a - b) < 1e-12; }) -
                          v.begin();
    if (distinct >= 3) model.bend.push_back(i), model.bend_length.push_back(params[i].step);
  }
  if (model.bend.empty()) return;
  const int nb = static_cast<int>(model.bend.size());
  model.bend_at.resize(n, nb);
  for (int r = 0; r < n; ++r)
    for (int b = 0; b < nb; ++b)
      model.bend_at(r, b) = coordinate(params[model.bend[b]], have[r]->micro);
  Eigen::MatrixXd C(n, n);
  for (int r = 0; r < n; ++r) {
    std::vector<double> u(nb);
    for (int b = 0; b < nb; ++b) u[b] = model.bend_at(r, b);
    for (int q = 0; q < n; ++q) C(q, r) = bend_correlation(model.bend_at, q, u, model.bend_length);
  }
  Eigen::VectorXd noise_var(n);
  for (int r = 0; r < n; ++r) noise_var(r) = noise_t * noise_t / std::max(1, have[r]->lab.seeds);
  auto neg_log_likelihood = [&](double s2, Eigen::VectorXd* weight) -> double {
    Eigen::MatrixXd K = s2 * C;
    K.diagonal() += noise_var;
    const Eigen::LLT<Eigen::MatrixXd> llt(K);
    if (llt.info() != Eigen::Success) return INFINITY;
    const Eigen::VectorXd a = llt.solve(res);
    if (weight) *weight = a;
    double logdet = 0;
    for (int r = 0; r < n; ++r) logdet += std::log(llt.matrixL()(r, r));
    return 0.5 * res.dot(a) + logdet;
  };
  double best_s2 = 0, best = neg_log_likelihood(0, nullptr);
  for (int k = -24; k <= 16; ++k) {
    const double s2 = noise_t * noise_t * std::pow(10.0, k / 8.0);
    const double f = neg_log_likelihood(s2, nullptr);
    if (f < best) best = f, best_s2 = s2;
  }
  if (best_s2 == 0) {
    model.bend.clear(), model.bend_length.clear();
    return;
  }
  model.bend_variance = best_s2;
  neg_log_likelihood(best_s2, &model.bend_weight);
}

double Surrogate::bend(const Model& md, const Microproperties& m) const {
  if (md.bend.empty()) return 0;
  std::vector<double> u(md.bend.size());
  for (size_t b = 0; b < md.bend.size(); ++b) u[b] = coordinate(params_[md.bend[b]], m);
  double c = 0;
  for (int r = 0; r < md.bend_at.rows(); ++r)
    c += bend_correlation(md.bend_at, r, u, md.bend_length) * md.bend_weight(r);
  return md.bend_variance * c;
}

Surrogate Surrogate::fit(const std::vector<LabRun>& runs, const std::vector<FreeParameter>& params,
                         const std::vector<std::string>& keys, const Surrogate* known,
                         const SeedNoise* noise, bool bend) {
  Surrogate s;
  s.params_ = params;
  for (const std::string& key : keys) {
    Model model;
    std::vector<double> fixed(params.size(), 0.0);
    for (size_t i = 0; i < params.size(); ++i) {
      bool has = false;
      if (known)
        for (const FreeParameter& p : known->params_) has = has || p.name == params[i].name;
      if (has)
        fixed[i] = known->slope(key, params[i].name);
      else
        model.unknown.push_back(static_cast<int>(i));
    }
    // The runs that measured this response (a sweep runs only the test it calibrates).
    std::vector<const LabRun*> have;
    for (const LabRun& r : runs)
      if (r.lab.value.count(key)) have.push_back(&r);
    if (have.empty()) throw DemError("no run measured " + key, "an internal error");
    const int n = static_cast<int>(have.size()), m = 1 + static_cast<int>(model.unknown.size());
    Eigen::MatrixXd A(n, m);
    Eigen::VectorXd y(n), w(n);
    for (int r = 0; r < n; ++r) {
      const LabRun& run = *have[r];
      double yr = transform(key, run.lab.value.at(key));
      for (size_t i = 0; i < params.size(); ++i) yr -= fixed[i] * coordinate(params[i], run.micro);
      A(r, 0) = 1;
      for (int j = 0; j + 1 < m; ++j) A(r, 1 + j) = coordinate(params[model.unknown[j]], run.micro);
      y(r) = yr;
      w(r) = std::max(1, run.lab.seeds);
    }
    // Centred columns: an unvaried parameter is a zero column and gets slope 0 (or its prior's
    // mean).
    model.centre.assign(m - 1, 0.0);
    for (int j = 0; j + 1 < m; ++j) {
      model.centre[j] = A.col(1 + j).mean();
      A.col(1 + j).array() -= model.centre[j];
    }
    // One seed's noise in the transformed response (relative for a log response).
    double noise_t = 0;
    if (noise && noise->count(key)) {
      double mean_value = 0;
      for (const LabRun* r : have) mean_value += std::abs(r->lab.value.at(key)) / n;
      noise_t = log_response(key) ? noise->at(key) / std::max(mean_value, 1e-300) : noise->at(key);
    }
    // The priors as extra rows, in units of one seed's variance: weight noise^2 / sd^2.
    struct PriorRow {
      int column;
      double mean, root_weight;
    };
    std::vector<PriorRow> priors;
    for (int j = 0; j + 1 < m && noise_t > 0; ++j) {
      double b0, sd;
      if (slope_prior(key, params[model.unknown[j]].name, b0, sd))
        priors.push_back({1 + j, b0, noise_t / sd});
    }
    const int np = static_cast<int>(priors.size());
    Eigen::MatrixXd Aw = Eigen::MatrixXd::Zero(n + np, m);
    Eigen::VectorXd yw = Eigen::VectorXd::Zero(n + np);
    Aw.topRows(n) = w.array().sqrt().matrix().asDiagonal() * A;
    yw.head(n) = w.array().sqrt().matrix().asDiagonal() * y;
    for (int p = 0; p < np; ++p) {
      Aw(n + p, priors[p].column) = priors[p].root_weight;
      yw(n + p) = priors[p].root_weight * priors[p].mean;
    }
    const Eigen::VectorXd x = Aw.completeOrthogonalDecomposition().solve(yw);
    model.inverse = (Aw.transpose() * Aw).completeOrthogonalDecomposition().pseudoInverse();
    model.coef.assign(1 + params.size(), 0.0);
    model.coef[0] = x(0);
    for (int j = 0; j + 1 < m; ++j) {
      model.coef[1 + model.unknown[j]] = x(1 + j);
      model.coef[0] -= x(1 + j) * model.centre[j];
    }
    for (size_t i = 0; i < params.size(); ++i)
      if (std::find(model.unknown.begin(), model.unknown.end(), static_cast<int>(i)) ==
          model.unknown.end())
        model.coef[1 + i] = fixed[i];
    if (bend) fit_bend(model, params, have, y - A * x, noise_t);
    s.models_[key] = model;
  }
  return s;
}

double Surrogate::predict(const std::string& key, const Microproperties& m) const {
  const auto it = models_.find(key);
  if (it == models_.end()) throw DemError("the surrogate has no response " + key, "");
  double y = it->second.coef[0];
  for (size_t i = 0; i < params_.size(); ++i)
    y += it->second.coef[1 + i] * coordinate(params_[i], m);
  return untransform(key, y + bend(it->second, m));
}

double Surrogate::leverage(const std::string& key, const Microproperties& m) const {
  const auto it = models_.find(key);
  if (it == models_.end()) throw DemError("the surrogate has no response " + key, "");
  const Model& md = it->second;
  Eigen::VectorXd a(1 + md.unknown.size());
  a(0) = 1;
  for (size_t j = 0; j < md.unknown.size(); ++j)
    a(1 + j) = coordinate(params_[md.unknown[j]], m) - md.centre[j];
  return std::max(0.0, a.dot(md.inverse * a));
}

double Surrogate::slope(const std::string& key, const std::string& param) const {
  const auto it = models_.find(key);
  if (it == models_.end()) return 0;
  for (size_t i = 0; i < params_.size(); ++i)
    if (params_[i].name == param) return it->second.coef[1 + i];
  return 0;
}

}  // namespace dem
