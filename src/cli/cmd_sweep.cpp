// finforge model / finforge sweep: speed against Young's modulus, from the anchored analytic model or
// through the ODE simulator in parallel.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "analytic_model.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "json_reader.h"
#include "simulation.h"
#include "svg_plot.h"
#include "thread_pool.h"
#include "units.h"

namespace finforge::cli {
namespace {

struct SweepArgs {
  std::string design_file, sweep, out;
  DesignFlags flags;
  int threads = 0;
};

std::vector<double> parse_sweep(const std::string& spec) {
  const auto first = spec.find(':'), second = spec.find(':', first == std::string::npos ? 0 : first + 1);
  if (first == std::string::npos || second == std::string::npos)
    throw InputError("--sweep-modulus: '" + spec +
                     "' is not a range (expected FROM:TO:STEP, e.g. 0.05GPa:5GPa:0.05GPa)");
  const double from = parse_quantity(spec.substr(0, first), Dimension::kPressure, "--sweep-modulus");
  const double to =
      parse_quantity(spec.substr(first + 1, second - first - 1), Dimension::kPressure, "--sweep-modulus");
  const double step = parse_quantity(spec.substr(second + 1), Dimension::kPressure, "--sweep-modulus");
  if (!(from > 0) || !(to >= from) || !(step > 0) || (to - from) / step > 100000)
    throw InputError("--sweep-modulus: '" + spec +
                     "' is out of range (expected 0 < FROM <= TO, STEP > 0, at most 100000 points)");
  std::vector<double> values;
  for (long i = 0;; ++i) {
    const double v = from + i * step;
    if (v > to * (1 + 1e-12)) break;
    values.push_back(v);
  }
  return values;
}

struct SweepPoint {
  double modulus_pa, speed_cm_s, steady_cm_s;
  bool valid;
};

int finish(const SweepArgs& a, const FinDesign& base, const std::vector<SweepPoint>& points, const char* what,
           bool steady_column) {
  std::ostringstream csv;
  csv << std::setprecision(10) << "youngs_modulus_gpa,fin_stiffness_n_m,speed_cm_s"
      << (steady_column ? ",steady_speed_cm_s" : "") << ",valid\n";
  std::size_t best = 0;
  PlotSeries line{what, {}, {}, {}, "#d62728", true, 2.0};
  for (std::size_t i = 0; i < points.size(); ++i) {
    FinDef fin = base.fin;
    fin.youngs_modulus_pa = points[i].modulus_pa;
    csv << points[i].modulus_pa * 1e-9 << ',' << fin_stiffness(fin) << ',' << points[i].speed_cm_s;
    if (steady_column) csv << ',' << points[i].steady_cm_s;
    csv << ',' << (points[i].valid ? 1 : 0) << '\n';
    if (points[i].valid && (!points[best].valid || points[i].speed_cm_s > points[best].speed_cm_s)) best = i;
    if (points[i].valid) {
      line.x.push_back(points[i].modulus_pa * 1e-9);
      line.y.push_back(points[i].speed_cm_s);
    }
  }
  if (!a.out.empty()) {
    write_file_atomically(a.out, csv.str());
    PlotSpec spec;
    spec.title = std::string(what) + ": speed against Young's modulus";
    spec.x_label = "Young's modulus (GPa)";
    spec.y_label = "speed (cm/s)";
    spec.series = {line};
    write_file_atomically(std::filesystem::path(a.out).replace_extension(".svg").string(), render_svg(spec));
  } else {
    std::cout << csv.str();
  }
  FinDef fin = base.fin;
  fin.youngs_modulus_pa = points[best].modulus_pa;
  std::cout << "argmax: E = " << points[best].modulus_pa * 1e-9 << " GPa (K = " << fin_stiffness(fin)
            << " N m), speed " << points[best].speed_cm_s << " cm/s\n";
  return 0;
}

// Evaluates `point_at(design with that modulus)` for every modulus of the sweep, in parallel.
template <typename PointAt>
int sweep_in_parallel(const SweepArgs& a, const char* what, bool steady_column, PointAt point_at) {
  const FinDesign base = resolve_design(a.design_file, a.flags);
  const std::vector<double> moduli = parse_sweep(a.sweep);
  std::vector<SweepPoint> points(moduli.size());
  ThreadPool pool(a.threads > 0 ? a.threads
                                : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  pool.parallel_for(moduli.size(), [&](std::size_t i) {
    FinDesign d = base;
    d.fin.youngs_modulus_pa = moduli[i];
    points[i] = point_at(d);
  });
  return finish(a, base, points, what, steady_column);
}

int run_model(const SweepArgs& a) {
  return sweep_in_parallel(a, "anchored model", false, [](const FinDesign& d) {
    return SweepPoint{d.fin.youngs_modulus_pa, predict_anchored(d).speed_m_s * 100.0, 0.0, true};
  });
}

int run_sweep(const SweepArgs& a) {
  return sweep_in_parallel(a, "ODE simulation", true, [](const FinDesign& d) {
    const SimulationResult r = simulate(make_model(d));
    return SweepPoint{d.fin.youngs_modulus_pa, r.mean_speed_m_s * 100.0, r.steady_speed_m_s * 100.0, r.valid};
  });
}

void add_common(CLI::App* c, SweepArgs& a) {
  c->add_option("design", a.design_file, "design file (JSON); omitted: the built-in paper fin");
  add_design_flags(*c, a.flags);
  c->add_option("--sweep-modulus", a.sweep, "FROM:TO:STEP, e.g. 0.05GPa:5GPa:0.05GPa")->required();
  c->add_option("--out", a.out, "CSV file (a figure is written beside it as .svg); omitted: CSV on stdout");
  c->add_option("--threads", a.threads, "worker threads [default: all cores]");
}

}  // namespace

void register_model(CLI::App& app, int& status) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* c = app.add_subcommand(
      "model",
      "Anchored-body analytic model (body held, massless segments): speed against modulus (Fig. 4).");
  add_common(c, *a);
  c->callback([a, &status] { status = guarded([&] { return run_model(*a); }); });
}

void register_sweep(CLI::App& app, int& status) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* c =
      app.add_subcommand("sweep", "ODE simulation of every modulus in a range, in parallel (Fig. 5).");
  add_common(c, *a);
  c->callback([a, &status] { status = guarded([&] { return run_sweep(*a); }); });
}

}  // namespace finforge::cli
