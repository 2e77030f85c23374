// finforge.Design, finforge.simulate, finforge.sweep and finforge.model.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>

#include "core/error.h"
#include "core/thread_pool.h"
#include "materials/speed_interval.h"
#include "python/bindings.h"
#include "python/json_convert.h"
#include "sim/design_io.h"
#include "sim/simulation.h"
#include "sim/simulation_report.h"
#include "sim/sweep.h"

namespace py = pybind11;

namespace finforge::python {
namespace {

// Every frame of a run, column by column, for numpy.
class ArrayRecorder : public TrajectoryObserver {
 public:
  explicit ArrayRecorder(int segments) : segments_(segments) {}
  void on_frame(const FrameView& f) override {
    time_.push_back(f.time_s);
    body_.insert(body_.end(), {f.body.x, f.body.y, f.body.yaw});
    torque_.push_back(f.servo_torque_n_m);
    for (const Pose2& s : f.segments) segment_.insert(segment_.end(), {s.x, s.y, s.yaw});
    joints_.insert(joints_.end(), f.joint_angles.begin(), f.joint_angles.end());
  }
  py::dict arrays() const {
    const auto frames = static_cast<py::ssize_t>(time_.size());
    const auto n = static_cast<py::ssize_t>(segments_);
    auto column = [&](const std::vector<double>& v, py::ssize_t stride, py::ssize_t offset,
                      py::ssize_t width) {
      py::array_t<double> a =
          width == 0 ? py::array_t<double>({frames}) : py::array_t<double>({frames, width});
      double* out = a.mutable_data();
      const py::ssize_t w = std::max<py::ssize_t>(width, 1);
      for (py::ssize_t t = 0; t < frames; ++t)
        for (py::ssize_t i = 0; i < w; ++i) out[t * w + i] = v[t * stride * w + i * stride + offset];
      return a;
    };
    py::dict d;
    d["time_s"] = column(time_, 1, 0, 0);
    d["body_x_m"] = column(body_, 3, 0, 0);
    d["body_y_m"] = column(body_, 3, 1, 0);
    d["body_yaw_rad"] = column(body_, 3, 2, 0);
    d["servo_torque_n_m"] = column(torque_, 1, 0, 0);
    d["segment_x_m"] = column(segment_, 3, 0, n);
    d["segment_y_m"] = column(segment_, 3, 1, n);
    d["segment_yaw_rad"] = column(segment_, 3, 2, n);
    d["joint_angle_rad"] = column(joints_, 1, 0, n);
    return d;
  }

 private:
  int segments_;
  std::vector<double> time_, body_, torque_, segment_, joints_;
};

py::dict simulate_design(const FinDesign& design, bool trajectory, double sample_interval_s,
                         const MaterialDatabase& db) {
  if (!(sample_interval_s >= 0))
    throw InputError("sample_interval_s: " + std::to_string(sample_interval_s) +
                     " is out of range (expected >= 0 s; 0 is every step)");
  SimulationResult r;
  ArrayRecorder recorder(design.fin.segments);
  without_gil([&] {
    const FishModel model = make_model(design);
    SimulationOptions options;
    if (trajectory) options.observer = &recorder;
    options.sample_interval_s = sample_interval_s;
    // Every 2 000 steps the GIL is taken to run Python's signal handlers: Ctrl-C stops a long run.
    const std::function<void()> interrupt = [] { with_gil([] {}); };
    options.interrupt = &interrupt;
    r = simulate(model, options);
  });
  nlohmann::json j = result_to_json(r);
  if (design.calibration)  // as the CLI: a calibrated prediction with its interval
    without_gil([&] {
      ThreadPool pool(resolve_thread_count(0));
      j["steady_speed_95_cm_s"] = speed_interval_to_json(predict_speed_interval(db, design, pool));
    });
  py::dict d = from_json(j);
  if (trajectory) d["trajectory"] = recorder.arrays();
  return d;
}

std::vector<double> moduli_pa(const py::object& moduli_gpa, const py::object& modulus_range) {
  if (moduli_gpa.is_none() == modulus_range.is_none())
    throw InputError(
        "moduli_gpa/modulus_range: " + std::string(moduli_gpa.is_none() ? "neither" : "both") +
        " given (expected one: a sequence of GPa, or 'FROM:TO:STEP' such as '0.05GPa:5GPa:0.05GPa')");
  if (!modulus_range.is_none())
    return parse_modulus_range(to_path(modulus_range, "modulus_range"), "modulus_range");
  std::vector<double> pa;
  for (const auto& v : moduli_gpa) {
    const double gpa = to_number(v, "moduli_gpa");
    if (!(gpa > 0))
      throw InputError("moduli_gpa: " + py::repr(v).cast<std::string>() +
                       " is not positive (expected GPa > 0)");
    pa.push_back(gpa * 1e9);
  }
  if (pa.empty()) throw InputError("moduli_gpa: empty (expected at least one modulus)");
  return pa;
}

// The sweep in chunks of a few points a thread, so Ctrl-C is seen between chunks. Each point is its own
// simulation, so the chunked sweep gives the bytes of the whole one.
// `progress`, when callable, is called between chunks with {"done": ..., "total": ...} (moduli).
py::dict sweep_design(const FinDesign& base, const std::vector<double>& moduli, SweepModel model, int threads,
                      const py::object& progress) {
  if (threads < 0)
    throw InputError("threads: " + std::to_string(threads) + " is out of range (expected >= 0)");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw InputError("progress: not callable (expected a function taking one dict)");
  ModulusSweep all;
  without_gil([&] {
    const std::size_t chunk = 4 * static_cast<std::size_t>(resolve_thread_count(threads));
    for (std::size_t i = 0; i < moduli.size(); i += chunk) {
      const std::vector<double> part(moduli.begin() + i, moduli.begin() + std::min(moduli.size(), i + chunk));
      ModulusSweep s = sweep_modulus(base, part, model, threads);
      all.points.insert(all.points.end(), s.points.begin(), s.points.end());
      with_gil([&] {
        if (progress.is_none()) return;
        py::dict d;
        d["done"] = all.points.size();
        d["total"] = moduli.size();
        progress(d);
      });
    }
  });
  const auto n = static_cast<py::ssize_t>(all.points.size());
  py::array_t<double> e(n), k(n), v(n), steady(n);
  py::array_t<bool> valid(n);
  std::size_t best = 0;
  for (py::ssize_t i = 0; i < n; ++i) {
    const SweepPoint& p = all.points[i];
    FinDef fin = base.fin;
    fin.material.youngs_modulus_pa = p.modulus_pa;
    e.mutable_at(i) = p.modulus_pa * 1e-9;
    k.mutable_at(i) = fin_stiffness(fin);
    v.mutable_at(i) = p.speed_cm_s;
    steady.mutable_at(i) = model == SweepModel::kSimulation ? p.steady_cm_s : std::nan("");
    valid.mutable_at(i) = p.valid;
    // sweep.h's rule: the fastest valid point, the first of equals.
    const SweepPoint& b = all.points[best];
    if (p.valid && (!b.valid || p.speed_cm_s > b.speed_cm_s)) best = static_cast<std::size_t>(i);
  }
  py::dict d;
  d["youngs_modulus_gpa"] = e;
  d["fin_stiffness_n_m"] = k;
  d["speed_cm_s"] = v;
  d["steady_speed_cm_s"] = steady;
  d["valid"] = valid;
  d["best"] = best;
  return d;
}

constexpr const char* kSimulateDoc =
    R"(Swim one fin design in the ODE simulator (the CLI's `finforge simulate --json`).

design: a Design, a dict in the design file's keys (length_cm, youngs_modulus_gpa, ...) or a path;
    None is the built-in paper fin.
trajectory: also return the motion, sampled every `sample_interval_s` seconds (0: every ODE step).

Returns a dict with the CLI's keys and units: valid, mean_speed_cm_s, steady_speed_cm_s,
fin_stiffness_n_m, lateral_drift_cm, heading_change_deg, peak_servo_torque_n_m, mean_servo_power_w,
steps (and error when not valid). With trajectory=True, "trajectory" holds numpy arrays over T frames:
time_s, body_x_m, body_y_m, body_yaw_rad, servo_torque_n_m (T,); segment_x_m, segment_y_m,
segment_yaw_rad (T, N segments, centre poses base to tip); joint_angle_rad (T, N: the servo angle,
then each passive joint). Raises ValueError for bad input, with the CLI's message.)";

constexpr const char* kSweepDoc =
    R"(Speed against Young's modulus, every point simulated in parallel (the CLI's `finforge sweep`).

Give the moduli as moduli_gpa (a sequence, GPa) or modulus_range ('FROM:TO:STEP' with units, e.g.
'0.05GPa:5GPa:0.05GPa'). threads: 0 is every core; the numbers do not depend on it.
Returns a dict of numpy arrays youngs_modulus_gpa, fin_stiffness_n_m (K = E d h^3/(12 l)), speed_cm_s
(mean speed from rest), steady_speed_cm_s, valid, and best (the index of the fastest valid point).
progress: called every few points with a dict {"done": ..., "total": ...} (moduli); raise in it to stop.)";

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<FinDesign>(
      m, "Design",
      "A fin design: the design file's contents (fin, gait, body, water, simulation), SI inside.")
      .def(py::init([](const py::object& values) { return to_design(values, "design"); }),
           py::arg("values") = py::none(),
           "A dict in the design file's keys (unknown keys are refused), or None for the built-in paper fin.")
      .def_static(
          "from_file",
          [](const py::object& path, const py::object& database, const py::object& printer) {
            return read_design_file(to_path(path, "path"), load_database(database, printer).get());
          },
          py::arg("path"), py::kw_only(), py::arg("database") = py::none(), py::arg("printer") = py::none(),
          "Reads and validates a design file (JSON); material codes are looked up in the database.")
      .def_static(
          "from_dict",
          [](const py::dict& values, const std::string& source, const py::object& database,
             const py::object& printer) {
            return design_from_json(to_json(values, source), source, load_database(database, printer).get());
          },
          py::arg("values"), py::arg("source") = "design", py::kw_only(), py::arg("database") = py::none(),
          py::arg("printer") = py::none(),
          "Reads and validates a dict in the design file's keys; errors name `source`.")
      .def(
          "to_dict", [](const FinDesign& d) { return from_json(design_to_json(d)); },
          "Every field, in the design file's units (the keys name them).")
      .def(
          "updated",
          [](const FinDesign& d, const py::dict& changes) {
            nlohmann::json j = design_to_json(d);
            j.merge_patch(to_json(changes, "changes"));
            return design_from_json(j, "changes", &default_material_database());
          },
          py::arg("changes"),
          "A copy with some keys changed, e.g. d.updated({'fin': {'youngs_modulus_gpa': 0.5}}); validated.")
      .def(
          "save",
          [](const FinDesign& d, const py::object& path) { write_design_file(to_path(path, "path"), d); },
          py::arg("path"), "Writes the design file (atomically).")
      .def_property_readonly(
          "fin_stiffness_n_m", [](const FinDesign& d) { return fin_stiffness(d.fin); },
          "K_s = E d h^3 / (12 l), N m")
      .def("__repr__", [](const FinDesign& d) {
        return "<finforge.Design " + std::to_string(d.fin.length_m * 100) + " cm x " +
               std::to_string(d.fin.height_m * 100) + " cm, E " +
               std::to_string(d.fin.material.youngs_modulus_pa * 1e-9) + " GPa, " +
               std::to_string(d.fin.segments) + " segments>";
      });

  m.def(
      "simulate",
      [](const py::object& design, bool trajectory, double sample_interval_s, const py::object& database,
         const py::object& printer) {
        const auto db = load_database(database, printer);
        return simulate_design(to_design(design, "design", db.get()), trajectory, sample_interval_s, *db);
      },
      py::arg("design") = py::none(), py::arg("trajectory") = false, py::arg("sample_interval_s") = 0.0,
      py::kw_only(), py::arg("database") = py::none(), py::arg("printer") = py::none(), kSimulateDoc);
  m.def(
      "sweep",
      [](const py::object& design, const py::object& moduli_gpa, const py::object& modulus_range, int threads,
         const py::object& progress) {
        return sweep_design(to_design(design), moduli_pa(moduli_gpa, modulus_range), SweepModel::kSimulation,
                            threads, progress);
      },
      py::arg("design") = py::none(), py::kw_only(), py::arg("moduli_gpa") = py::none(),
      py::arg("modulus_range") = py::none(), py::arg("threads") = 0, py::arg("progress") = py::none(),
      kSweepDoc);
  m.def(
      "model",
      [](const py::object& design, const py::object& moduli_gpa, const py::object& modulus_range,
         const py::object& progress) {
        return sweep_design(to_design(design), moduli_pa(moduli_gpa, modulus_range), SweepModel::kAnchored, 1,
                            progress);
      },
      py::arg("design") = py::none(), py::kw_only(), py::arg("moduli_gpa") = py::none(),
      py::arg("modulus_range") = py::none(), py::arg("progress") = py::none(),
      "The anchored-body analytic model (the CLI's `finforge model`, the paper's Fig. 4): the same dict as "
      "sweep(), steady_speed_cm_s NaN.");
}

std::shared_ptr<const MaterialDatabase> load_database(const py::object& database, const py::object& printer) {
  if (database.is_none() && printer.is_none()) return shared_default_material_database();
  return std::make_shared<const MaterialDatabase>(
      read_material_database(database.is_none() ? "" : to_path(database, "database"),
                             printer.is_none() ? "" : to_path(printer, "printer")));
}

std::shared_ptr<const MaterialDatabase> load_database(const py::object& database, const py::object& printer,
                                                      const std::vector<std::string>& resins) {
  std::shared_ptr<const MaterialDatabase> db = load_database(database, printer);
  if (resins.empty()) return db;
  return std::make_shared<const MaterialDatabase>(db->with_loaded_resins(resins, "resins"));
}

FinDesign to_design(const py::handle& o, const std::string& field, const MaterialCatalogue* db) {
  if (db == nullptr) db = &default_material_database();
  if (o.is_none()) return FinDesign{};
  if (py::isinstance<FinDesign>(o)) return o.cast<FinDesign>();
  if (py::isinstance<py::dict>(o)) return design_from_json(to_json(o, field), field, db);
  if (py::isinstance<py::str>(o) || py::hasattr(o, "__fspath__"))
    return read_design_file(to_path(o, field), db);
  throw InputError(field + ": a " + py::type::of(o).attr("__name__").cast<std::string>() +
                   " is not a design (expected finforge.Design, a dict or a design file's path)");
}

}  // namespace finforge::python
