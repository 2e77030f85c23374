#include "sim/sweep.h"

#include <cmath>
#include <iomanip>
#include <mutex>
#include <sstream>

#include "core/files.h"
#include "core/thread_pool.h"
#include "core/units.h"
#include "sim/analytic_model.h"
#include "sim/batch.h"

namespace finforge {
namespace {

const char* model_name(SweepModel model) {
  return model == SweepModel::kSimulation ? "ODE simulation" : "anchored model";
}

double stiffness_at(const FinDesign& base, double modulus_pa) {
  FinDef fin = base.fin;
  fin.material.youngs_modulus_pa = modulus_pa;
  return fin_stiffness(fin);
}

}  // namespace

std::vector<double> parse_modulus_range(const std::string& spec, const std::string& field) {
  const auto first = spec.find(':'), second = spec.find(':', first == std::string::npos ? 0 : first + 1);
  if (first == std::string::npos || second == std::string::npos)
    throw InputError(field + ": '" + spec +
                     "' is not a range (expected FROM:TO:STEP, e.g. 0.05GPa:5GPa:0.05GPa)");
  const double from = parse_quantity(spec.substr(0, first), Dimension::kPressure, field);
  const double to = parse_quantity(spec.substr(first + 1, second - first - 1), Dimension::kPressure, field);
  const double step = parse_quantity(spec.substr(second + 1), Dimension::kPressure, field);
  // Finite, and a step that moves FROM (1e-300 Pa is lost in 1 GPa: a loop without end).
  if (!std::isfinite(from) || !std::isfinite(to) || !std::isfinite(step) || !(from > 0) || !(to >= from) ||
      !(step > 0) || !((to - from) / step <= 100000) || (to > from && from + step == from))
    throw InputError(field + ": '" + clip_for_message(spec) +
                     "' is out of range (expected finite 0 < FROM <= TO, STEP > 0, at most 100000 points)");
  std::vector<double> values;
  for (long i = 0; i <= 100001; ++i) {
    const double v = from + i * step;
    if (v > to * (1 + 1e-12)) break;
    if (!values.empty() && !(v > values.back())) break;  // a step lost in FROM
    values.push_back(v);
  }
  return values;
}

ModulusSweep sweep_modulus(const FinDesign& base, const std::vector<double>& moduli, SweepModel model,
                           int threads, const BatchProgress* progress) {
  ModulusSweep sweep{base, model, std::vector<SweepPoint>(moduli.size()), 0};
  std::vector<FinDesign> designs(moduli.size(), base);
  for (std::size_t i = 0; i < moduli.size(); ++i) designs[i].fin.material.youngs_modulus_pa = moduli[i];
  if (model == SweepModel::kSimulation) {
    const std::vector<SimulationResult> results = simulate_all(designs, threads, nullptr, progress);
    for (std::size_t i = 0; i < moduli.size(); ++i)
      sweep.points[i] = {moduli[i], results[i].mean_speed_m_s * 100.0, results[i].steady_speed_m_s * 100.0,
                         results[i].valid};
  } else {
    ThreadPool pool(resolve_thread_count(threads));
    std::mutex counting;
    std::size_t done = 0;
    pool.parallel_for(moduli.size(), [&](std::size_t i) {
      const AnalyticPrediction prediction = predict_anchored(designs[i]);
      sweep.points[i] = {moduli[i], prediction.speed_m_s * 100.0, 0.0, prediction.valid};
      if (progress == nullptr) return;
      const std::lock_guard<std::mutex> lock(counting);
      (*progress)(++done, moduli.size());
    });
  }
  const auto& p = sweep.points;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p[i].valid && (!p[sweep.best].valid || p[i].speed_cm_s > p[sweep.best].speed_cm_s)) sweep.best = i;
  return sweep;
}

std::string sweep_csv(const ModulusSweep& sweep) {
  const bool steady_column = sweep.model == SweepModel::kSimulation;
  std::ostringstream csv;
  csv << std::setprecision(10) << "youngs_modulus_gpa,fin_stiffness_n_m,speed_cm_s"
      << (steady_column ? ",steady_speed_cm_s" : "") << ",valid\n";
  for (const SweepPoint& p : sweep.points) {
    csv << p.modulus_pa * 1e-9 << ',' << stiffness_at(sweep.base, p.modulus_pa) << ',' << p.speed_cm_s;
    if (steady_column) csv << ',' << p.steady_cm_s;
    csv << ',' << (p.valid ? 1 : 0) << '\n';
  }
  return csv.str();
}

PlotSpec sweep_figure(const ModulusSweep& sweep) {
  PlotSeries line{model_name(sweep.model), {}, {}, {}, "#d62728", true, 2.0};
  for (const SweepPoint& p : sweep.points) {
    if (!p.valid) continue;
    line.x.push_back(p.modulus_pa * 1e-9);
    line.y.push_back(p.speed_cm_s);
  }
  PlotSpec spec;
  spec.title = std::string(model_name(sweep.model)) + ": speed against Young's modulus";
  spec.x_label = "Young's modulus, GPa";
  spec.y_label = "speed, cm/s";
  spec.series = {line};
  return spec;
}

std::string sweep_summary(const ModulusSweep& sweep) {
  const SweepPoint& best = sweep.points[sweep.best];
  std::ostringstream s;
  s << "argmax: E = " << best.modulus_pa * 1e-9 << " GPa (K = " << stiffness_at(sweep.base, best.modulus_pa)
    << " N m), speed " << best.speed_cm_s << " cm/s\n";
  return s.str();
}

}  // namespace finforge
