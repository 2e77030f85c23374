#include "trials/calibration_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "core/files.h"
#include "core/thread_pool.h"
#include "materials/speed_interval.h"
#include "optim/nelder_mead.h"
#include "sim/batch.h"
#include "sim/calibration.h"

namespace finforge {
namespace {

constexpr const char* kDrag = "surge_drag_coefficient";
constexpr const char* kThrust = "fin_added_mass_coefficient";
constexpr const char* kDamping = "damping_scale";
constexpr const char* kModulus = "modulus_factor";
constexpr const char* kPercolation = "percolation_factor";

// "drag+damping" -> the keys; each name once, drag first.
std::vector<std::string> model_keys(const std::string& model) {
  std::vector<std::string> keys;
  std::string rest = model + "+";
  for (std::size_t at; (at = rest.find('+')) != std::string::npos; rest = rest.substr(at + 1)) {
    const std::string name = rest.substr(0, at);
    keys.push_back(name == "drag"          ? kDrag
                   : name == "thrust"      ? kThrust
                   : name == "damping"     ? kDamping
                   : name == "percolation" ? kPercolation
                                           : kModulus);
  }
  return keys;
}

struct Fit {
  const TrialPlan& plan;
  const FinMeans& data;
  std::vector<std::size_t> with_data;
  double drag_before = 0, thrust_before = 1;
  FinDesign reference;  // the values before, of every coefficient
  ThreadPool& pool;
  const std::function<void()>* interrupt = nullptr;

  // Every fin's steady speed with the keys at exp(x) (the drag and thrust at their values before
  // unless fitted, as the one-coefficient calibration always did).
  std::vector<double> speeds(const std::vector<std::string>& keys, const std::vector<double>& x) const {
    std::vector<FinDesign> designs;
    for (const PlannedFin& f : plan.fins) {
      FinDesign d = f.design;
      d.body.surge_drag_coefficient = drag_before;
      d.water.fin_added_mass_coefficient = thrust_before;
      for (std::size_t j = 0; j < keys.size(); ++j) set_coefficient(d, keys[j], std::exp(x[j]));
      designs.push_back(d);
    }
    const std::vector<SimulationResult> r = simulate_all(designs, pool, interrupt);
    std::vector<double> v(r.size(), 0.0);
    for (std::size_t i = 0; i < r.size(); ++i) v[i] = r[i].valid ? r[i].steady_speed_m_s * 100.0 : 0.0;
    return v;
  }
  double weighted_rss(const std::vector<double>& v) const {
    double ss = 0.0;
    for (const auto i : with_data) ss += data.n[i] * (v[i] - data.mean_cm_s[i]) * (v[i] - data.mean_cm_s[i]);
    return ss;
  }
  double rms(const std::vector<double>& v) const {
    int n = 0;
    for (const auto i : with_data) n += data.n[i];
    return std::sqrt(weighted_rss(v) / n);
  }
  ModelCandidate fit(const std::vector<std::string>& keys) const {
    std::vector<double> x0;
    for (const auto& k : keys) x0.push_back(std::log(coefficient(reference, k)));
    NelderMeadOptions o;
    o.initial_step = 0.5;
    o.max_iterations = 60 * static_cast<int>(keys.size());
    ModelCandidate c;
    c.keys = keys;
    // Outside a coefficient's valid range the design is refused: the fit sees the worst value there.
    const auto objective = [&](const std::vector<double>& x) {
      for (std::size_t j = 0; j < keys.size(); ++j)
        if (!coefficient_in_range(keys[j], std::exp(x[j]))) return std::numeric_limits<double>::infinity();
      return rms(speeds(keys, x));
    };
    c.x = nelder_mead(objective, x0, o).x;
    c.weighted_rss = weighted_rss(speeds(keys, c.x));
    c.aicc = aicc(c.weighted_rss, static_cast<int>(with_data.size()), static_cast<int>(keys.size()));
    return c;
  }
  // m x p, row-major, over the fins with data: d f_i / d theta_j by central differences.
  std::vector<double> jacobian(const ModelCandidate& c) const {
    const std::size_t p = c.keys.size(), m = with_data.size();
    std::vector<double> j(m * p);
    for (std::size_t k = 0; k < p; ++k) {
      std::vector<double> lo = c.x, hi = c.x;
      // One-sided at a range's end: a fitted value near it must not step into a refused design.
      double span = 0.0;
      if (coefficient_in_range(c.keys[k], std::exp(c.x[k] - kCoefficientLogStep)))
        lo[k] -= kCoefficientLogStep, span += kCoefficientLogStep;
      if (coefficient_in_range(c.keys[k], std::exp(c.x[k] + kCoefficientLogStep)))
        hi[k] += kCoefficientLogStep, span += kCoefficientLogStep;
      const std::vector<double> a = speeds(c.keys, lo), b = speeds(c.keys, hi);
      for (std::size_t r = 0; r < m; ++r) j[r * p + k] = (b[with_data[r]] - a[with_data[r]]) / span;
    }
    return j;
  }
};

// A fin coefficient these fins cannot see (rigid fins do not feel their damping): a change of it by
// e^0.2 (22 %) moving no measured fin's speed by 0.5 % or more. Such a coefficient is left out of every
// model, which keeps it at its value before, and a warning says so.
std::vector<std::vector<std::string>> identifiable(const Fit& f,
                                                   const std::vector<std::vector<std::string>>& models,
                                                   std::vector<std::string>& warnings) {
  std::vector<std::string> blind;
  for (const char* key : {kDamping, kModulus, kPercolation}) {
    if (std::none_of(models.begin(), models.end(),
                     [&](auto& m) { return std::count(m.begin(), m.end(), key); }))
      continue;
    const double x = std::log(coefficient(f.reference, key));
    const std::vector<double> lo = f.speeds({key}, {x - 0.1}), hi = f.speeds({key}, {x + 0.1});
    double most = 0.0;
    for (const auto i : f.with_data)
      if (lo[i] > 0) most = std::max(most, std::abs(hi[i] - lo[i]) / lo[i]);
    if (most >= 0.005) continue;
    blind.push_back(key);
    std::ostringstream w;
    w << key
      << ": these fins cannot identify it (a 22 % change moves no measured fin's speed by 0.5 %; at most "
      << 100 * most << " %): kept at " << std::exp(x) << ", not fitted; "
      << (key == std::string(kPercolation) ? "voxel fins either side of the blend's percolation would show it"
                                           : "softer fins would show it");
    warnings.push_back(w.str());
  }
  std::vector<std::vector<std::string>> out;
  for (std::vector<std::string> keys : models) {
    std::erase_if(keys, [&](const std::string& k) { return std::count(blind.begin(), blind.end(), k) > 0; });
    if (std::find(out.begin(), out.end(), keys) == out.end()) out.push_back(keys);
  }
  return out;
}

// The pooled within-fin (trial-to-trial) variance and its dof.
std::pair<double, int> within_fin_variance(const Fit& f) {
  double within = 0.0;
  int dof = 0;
  for (const auto i : f.with_data)
    if (f.data.n[i] > 1) {
      within += (f.data.n[i] - 1) * f.data.sd_cm_s[i] * f.data.sd_cm_s[i];
      dof += f.data.n[i] - 1;
    }
  return {dof > 0 ? within / dof : 0.0, dof};
}

// sd of a fin's true speed about the fit beyond what trial noise explains, as a fraction of its speed: the
// fin means' squared relative residuals less their trial-noise share (the pooled within-fin variance over
// n_i), each at least 0, averaged over m - p. It holds whatever the coefficients cannot reach, the
// measured prints' own modulus and thickness spread included, so a prediction that adds its print's
// spread again errs on the wide side (the simulated lab measures by how much).
double model_gap(const Fit& f, const std::vector<double>& fitted, int p) {
  const auto [within, dof] = within_fin_variance(f);
  const int m = static_cast<int>(f.with_data.size());
  if (dof == 0 || m <= p) return 0.0;
  double excess = 0.0;
  for (const auto i : f.with_data) {
    const double r = f.data.mean_cm_s[i] - fitted[i];
    // Each fin on its own: one fin's large trial spread must not hide another's real misfit.
    if (fitted[i] > 0) excess += std::max(0.0, r * r - within / f.data.n[i]) / (fitted[i] * fitted[i]);
  }
  return std::sqrt(excess / (m - p));
}

void record_uncertainty(const Fit& f, const ModelCandidate& best, Calibration& c) {
  const int m = static_cast<int>(f.with_data.size()), p = static_cast<int>(best.keys.size());
  // s^2 from the fin means' scatter about the fit, never below the trial noise (the pooled within-fin
  // variance), which alone stands when there are no more fins than coefficients.
  const auto [within, within_dof] = within_fin_variance(f);
  c.residual_dof = m - p > 0 ? m - p : within_dof;
  const double s2 = std::max(m - p > 0 ? best.weighted_rss / (m - p) : 0.0, within);
  std::vector<int> n;
  for (const auto i : f.with_data) n.push_back(f.data.n[i]);
  c.log_covariance = least_squares_covariance(f.jacobian(best), m, p, n, s2);
  const double t = two_sided_95_quantile(c.residual_dof);
  for (int k = 0; k < p; ++k) {
    FittedCoefficient fc;
    fc.key = best.keys[k];
    fc.before = coefficient(f.reference, fc.key);
    fc.after = std::exp(best.x[k]);
    fc.log_sd = c.log_covariance.empty() ? std::numeric_limits<double>::infinity()
                                         : std::sqrt(c.log_covariance[k * p + k]);
    fc.ci95_low = std::exp(best.x[k] - t * fc.log_sd);
    fc.ci95_high = std::exp(best.x[k] + t * fc.log_sd);
    c.coefficients.push_back(fc);
  }
  if (c.log_covariance.empty()) {
    c.warnings.push_back("the measured fins cannot separate the fitted coefficients at all (singular fit)");
    c.log_covariance.assign(p * p, 0.0);
    for (int k = 0; k < p; ++k) c.log_covariance[k * p + k] = 1.0;  // a factor e: no information
  }
  // The most correlated pair: the one these fins separate worst.
  for (int i = 0; i < p; ++i)
    for (int j = i + 1; j < p; ++j) {
      const double r =
          c.log_covariance[i * p + j] / std::sqrt(c.log_covariance[i * p + i] * c.log_covariance[j * p + j]);
      if (std::abs(r) < std::abs(c.correlation)) continue;
      c.correlation = r;
      c.correlated = {best.keys[i], best.keys[j]};
    }
  if (std::abs(c.correlation) > 0.95) {
    std::ostringstream w;
    w << "these fins hardly separate " << c.correlated[0] << " from " << c.correlated[1] << " (correlation "
      << c.correlation << "): their intervals are wide; `trials next` picks fins that separate them";
    c.warnings.push_back(w.str());
  }
  c.model_gap_fraction = model_gap(f, c.calibrated_cm_s, p);
}

}  // namespace

CalibrationDef uncertainty_of(const Calibration& c) {
  CalibrationDef u;
  const std::size_t p = c.coefficients.size();
  for (const auto& k : c.coefficients) u.coefficients.push_back(k.key);
  u.log_covariance = c.log_covariance;
  u.model_gap_fraction = std::min(1.0, c.model_gap_fraction);
  u.residual_dof = c.residual_dof;
  std::ostringstream m;
  m << "least-squares covariance of the log coefficients at the Nelder-Mead fit to "
    << c.calibrated_cm_s.size() << " planned fins' measured mean steady speeds (" << p << " coefficient"
    << (p > 1 ? "s" : "") << ", selection " << c.selection << "); t quantile on " << c.residual_dof << " dof";
  u.method = m.str();
  return u;
}

FinDesign calibrated(FinDesign d, const Calibration& c) {
  d.body.surge_drag_coefficient = c.drag_after;
  d.water.fin_added_mass_coefficient = c.thrust_after;
  for (const auto& k : c.coefficients) set_coefficient(d, k.key, k.after);
  d.calibration = uncertainty_of(c);
  return d;
}

void check_calibration_model(const std::string& model, const std::string& field) {
  for (const char* known : {"drag", "drag+thrust", "drag+damping", "drag+modulus", "drag+damping+modulus",
                            "drag+percolation", "auto", "auto+fin"})
    if (model == known) return;
  throw InputError(field + ": '" + clip_for_message(model) +
                   "' is not known (expected drag, drag+thrust, drag+damping, drag+modulus, "
                   "drag+damping+modulus, drag+percolation, auto or auto+fin)");
}

double aicc(double weighted_rss, int m, int p) {
  const int k = p + 1;  // sigma too
  if (m - k - 1 < 1 || !(weighted_rss > 0)) return std::numeric_limits<double>::quiet_NaN();
  return m * std::log(weighted_rss / m) + 2.0 * k + 2.0 * k * (k + 1) / (m - k - 1);
}

std::vector<double> least_squares_covariance(const std::vector<double>& jacobian, int m, int p,
                                             const std::vector<int>& n, double s2) {
  Eigen::MatrixXd j(m, p);
  for (int r = 0; r < m; ++r)
    for (int k = 0; k < p; ++k) j(r, k) = jacobian[r * p + k];
  Eigen::VectorXd w(m);
  for (int r = 0; r < m; ++r) w(r) = n[r];
  const Eigen::MatrixXd info = j.transpose() * w.asDiagonal() * j;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(info);
  if (!lu.isInvertible() || lu.rcond() < 1e-12) return {};
  const Eigen::MatrixXd cov = s2 * lu.inverse();
  std::vector<double> out(p * p);
  for (int a = 0; a < p; ++a)
    for (int b = 0; b < p; ++b) out[a * p + b] = 0.5 * (cov(a, b) + cov(b, a));
  return out;
}

void calibrate(const TrialPlan& plan, const FinMeans& data, const std::string& model, int threads,
               Calibration& c, const std::function<void()>* interrupt, const FitProgress* progress) {
  ThreadPool pool(resolve_thread_count(threads));
  Fit f{plan, data, {}, 0, 1, {}, pool, interrupt};
  for (std::size_t i = 0; i < data.n.size(); ++i)
    if (data.n[i] > 0) f.with_data.push_back(i);
  if (f.with_data.empty()) {
    c.skipped_because = "no fin has a measured trial";
    return;
  }
  const int m = static_cast<int>(f.with_data.size());
  int repeats = 0;  // trials beyond each fin's first: the within-fin spread's degrees of freedom
  for (const auto i : f.with_data) repeats += data.n[i] - 1;
  if (m < 2 && repeats == 0) {  // one number: a fit with no spread to judge it by, a zero-width interval
    c.skipped_because = "one trial of one fin measured (expected a second trial or a second fin)";
    return;
  }
  if (model == "drag+thrust" && m < 2) {
    c.skipped_because = "fitting drag and thrust needs measured trials of at least 2 fins";
    return;
  }
  const FinDesign& reference = plan.fins[f.with_data.front()].design;
  f.drag_before = c.drag_before = reference.body.surge_drag_coefficient;
  f.thrust_before = c.thrust_before = reference.water.fin_added_mass_coefficient;
  f.reference = reference;
  c.rms_before_cm_s = f.rms([&] {
    std::vector<double> v;
    for (const PlannedFin& p : plan.fins) v.push_back(p.predicted_cm_s);
    return v;
  }());
  const bool automatic = model == "auto" || model == "auto+fin";
  std::vector<std::vector<std::string>> models{automatic ? std::vector<std::string>{kDrag}
                                                         : model_keys(model)};
  // At least three fins a coefficient; AICc needs m - p >= 3. The body's yaw damping is not a candidate:
  // doubling it moves a steady speed by under 1 % (docs/lab-loop.md), so speed trials cannot identify it,
  // and AICc took it on noise in the simulated lab, with intervals that then covered far too little.
  // "auto+fin" adds the fin's damping scale and modulus factor. Not in "auto": in the simulated lab, whose
  // truth differs in body coefficients only, AICc took a fin coefficient on the prints' own modulus
  // spread and the predicted best's error rose from 2 % to 15 % (docs/lab-loop.md).
  if (automatic && m >= 6) models.push_back({kDrag, kThrust});
  if (model == "auto+fin" && m >= 6)
    for (const char* fin : {kDamping, kModulus}) models.push_back({kDrag, fin});
  if (model == "auto+fin" && m >= 9) models.push_back({kDrag, kDamping, kModulus});
  // Voxel fins measured: the blend's percolation threshold too (plans without them fit as before).
  const auto voxel = [&](std::size_t i) { return !plan.fins[i].design.fin.voxel_field.empty(); };
  if (model == "auto+fin" && m >= 6 && std::count_if(f.with_data.begin(), f.with_data.end(), voxel) >= 3)
    models.push_back({kDrag, kPercolation});
  models = identifiable(f, models, c.warnings);
  c.selection = models.size() > 1 ? "AICc" : "fixed";
  for (const auto& keys : models) {
    c.candidates.push_back(f.fit(keys));
    if (progress != nullptr) (*progress)(c.candidates.size(), models.size());
  }
  const ModelCandidate& best = *std::min_element(
      c.candidates.begin(), c.candidates.end(),
      [](auto& a, auto& b) { return !std::isnan(a.aicc) && (std::isnan(b.aicc) || a.aicc < b.aicc); });
  c.drag_after = std::exp(best.x[0]);
  const auto thrust = std::find(best.keys.begin(), best.keys.end(), kThrust);
  c.thrust_after = thrust != best.keys.end() ? std::exp(best.x[thrust - best.keys.begin()]) : c.thrust_before;
  c.calibrated_cm_s = f.speeds(best.keys, best.x);
  c.rms_after_cm_s = f.rms(c.calibrated_cm_s);
  record_uncertainty(f, best, c);
  c.done = true;
}

}  // namespace finforge
