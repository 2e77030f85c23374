// finforge.trials: test-tank trial plans, their size, and the analysis of a filled sheet.
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/json_reader.h"
#include "core/output_lock.h"
#include "python/bindings.h"
#include "python/json_convert.h"
#include "sim/design_io.h"
#include "trials/next_fins.h"
#include "trials/trial_analysis.h"
#include "trials/trial_plan.h"
#include "trials/trial_statistics.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace finforge::python {
namespace {

// The plan reads design files, and plan.json names them: a Design or dict given here is first written
// to OUT/designs/<name>.json (<name>: the dict key, or fin<k>).
std::vector<std::string> design_files(const py::object& designs, const std::string& out,
                                      const MaterialDatabase& db) {
  std::vector<std::pair<std::string, py::object>> named;
  if (py::isinstance<py::dict>(designs)) {
    for (const auto& [k, v] : designs.cast<py::dict>())
      named.emplace_back(py::str(k).cast<std::string>(), py::reinterpret_borrow<py::object>(v));
  } else {
    int k = 1;
    for (const auto& v : designs)
      named.emplace_back("fin" + std::to_string(k++), py::reinterpret_borrow<py::object>(v));
  }
  std::vector<std::string> files;
  for (const auto& [name, d] : named) {
    if (py::isinstance<py::str>(d) || py::hasattr(d, "__fspath__")) {
      files.push_back(to_path(d, "designs[" + name + "]"));
      continue;
    }
    check_plain_name(name, "designs: a key");  // a name, never a path: "../../x" is refused
    const FinDesign design = to_design(d, "designs[" + name + "]", &db);
    fs::create_directories(fs::path(out) / "designs");
    files.push_back((fs::path(out) / "designs" / (name + ".json")).string());
    write_design_file(files.back(), design);
  }
  return files;
}

py::dict plan(const py::object& designs, const py::object& out_object, const TrialPlanDef& def,
              const MaterialDatabase& db, const py::object& progress) {
  const std::string out = to_path(out_object, "out");
  validate(def);
  const OutputFolderLock lock(out, "out");  // the CLI's rules: one writer, never a folder of the user's
  const std::vector<std::string> files = design_files(designs, out, db);
  TrialPlan p;
  ProgressRelay relay(progress);
  run_interruptible(
      [&](const std::function<void()>& interrupt) {  // Ctrl-C stops the plan's simulations
        TrialPlanDef with_interrupt = def;
        with_interrupt.interrupt = &interrupt;
        with_interrupt.progress = relay.hook();
        p = make_trial_plan(files, with_interrupt, db);
        p.def.interrupt = nullptr;  // the hooks end with this call
        p.def.progress = nullptr;
        write_trial_plan(p, out);
      },
      relay.poll());
  py::dict d = from_json(plan_to_json(p));
  d["warnings"] = p.warnings;
  return d;
}

py::dict power(double difference_cm_s, double sd_cm_s) {
  if (!(difference_cm_s > 0) || difference_cm_s > 1000.0)
    throw InputError("difference_cm_s: " + std::to_string(difference_cm_s) +
                     " is out of range (expected 0 .. 1000 cm/s)");
  if (!(sd_cm_s > 0) || sd_cm_s > 1000.0)
    throw InputError("sd_cm_s: " + std::to_string(sd_cm_s) + " is out of range (expected 0 .. 1000 cm/s)");
  const int n = replicates_for_power(difference_cm_s, sd_cm_s);
  py::dict d;
  d["replicates_per_fin"] = n;
  d["power"] = two_sample_power(difference_cm_s, sd_cm_s, n);
  d["test"] = "two-sided two-sample t test, alpha 0.05, power 0.8 wanted";
  return d;
}

// A path, or a list of paths (several sessions).
std::vector<std::string> paths(const py::object& o, const std::string& field) {
  std::vector<std::string> out;
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    for (const py::handle item : o) out.push_back(to_path(py::reinterpret_borrow<py::object>(item), field));
  } else {
    out.push_back(to_path(o, field));
  }
  return out;
}

py::dict analyze(const py::object& plan_object, const py::object& sheet_object, const py::object& out_object,
                 const AnalysisOptions& options, const MaterialDatabase& db, const py::object& progress) {
  const std::vector<std::string> plans = paths(plan_object, "plan"), sheets = paths(sheet_object, "sheet");
  if (plans.size() != sheets.size() || plans.empty())
    throw InputError("sheet: " + std::to_string(sheets.size()) + " sheets for " +
                     std::to_string(plans.size()) + " plans (expected one filled sheet a plan)");
  std::vector<TrialSession> sessions;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    TrialSession s;
    s.plan = plan_from_json(read_json_file(plans[i]), plans[i], &db);
    s.trials = read_filled_sheet(read_regular_file(sheets[i], "sheet", kMaxSheetBytes), sheets[i], s.plan);
    sessions.push_back(std::move(s));
  }
  const std::string out = out_object.is_none() ? (fs::path(plans[0]).parent_path() / "analysis").string()
                                               : to_path(out_object, "out");
  const OutputFolderLock lock(out, "out");
  TrialAnalysis a;
  ProgressRelay relay(progress);
  run_interruptible(
      [&](const std::function<void()>& interrupt) {  // Ctrl-C stops the fit
        AnalysisOptions with_interrupt = options;
        with_interrupt.interrupt = &interrupt;
        with_interrupt.progress = relay.hook();
        a = analyze_sessions(sessions, with_interrupt);
        write_trial_analysis(a, out);
      },
      relay.poll());
  py::dict d = from_json(analysis_to_json(a));
  d["out"] = out;
  return d;
}

// trials.next's keywords, each as the CLI's flag.
struct PythonNextArgs {
  int fins;
  std::vector<std::string> resins;
  std::vector<double> thicknesses_mm, frequencies_hz;
  int replicates;
  double sd_cm_s;
  bool random;
  std::uint64_t seed;
  int threads;
  bool converged;
  std::string criterion;
  bool replicate;
};

NextOptions python_next_options(const PythonNextArgs& a, const py::object& measured, const FinDesign& model,
                                const MaterialDatabase& db) {
  NextOptions o;
  o.fins = a.fins;
  o.resins = a.resins;
  for (const double t : a.thicknesses_mm) o.thicknesses_m.push_back(t * 1e-3);
  o.frequencies_hz = a.frequencies_hz;
  o.criterion = parse_next_criterion(a.criterion, "criterion");
  o.replicate = a.replicate;
  if (!measured.is_none()) o.measured = swum_designs(paths(measured, "measured"), db);
  o.replicates = a.replicates;
  o.trial_sd_cm_s = a.sd_cm_s;
  o.random = a.random;
  o.seed = a.random ? round_seed(a.seed, model) : a.seed;
  o.threads = a.threads;
  o.converged = a.converged;
  return o;
}

py::dict next_fins(const py::object& calibrated, const py::object& out, const PythonNextArgs& a,
                   const py::object& measured, const py::object& progress, const py::object& database,
                   const py::object& printer) {
  const std::shared_ptr<const MaterialDatabase> database_ptr = load_database(database, printer);
  const MaterialDatabase& db = *database_ptr;
  const FinDesign model = to_design(calibrated, "calibrated", &db);
  if (!model.calibration)
    throw InputError("calibrated: calibration: missing (expected the calibrated.json of trials analyze)");
  const NextOptions o = python_next_options(a, measured, model, db);
  const std::string dir = to_path(out, "out");
  TrialPlanDef def;
  def.converged = a.converged;
  def.replicates = a.replicates;
  def.seed = a.seed;
  def.assumed_sd_m_s = a.sd_cm_s / 100.0;
  def.threads = a.threads;
  validate(def);
  const OutputFolderLock lock(dir, "out");
  ProgressRelay relay(progress);
  run_interruptible(
      [&](const std::function<void()>& interrupt) {  // Ctrl-C stops the predictions
        NextOptions with_interrupt = o;
        with_interrupt.interrupt = &interrupt;
        with_interrupt.progress = relay.hook();
        write_next_fins(
            choose_next_fins(db, model, printable_candidates(db, model, with_interrupt), with_interrupt), def,
            db, dir);
      },
      relay.poll());
  return from_json(read_json_file((fs::path(dir) / "next.json").string()));
}

// trials.next, kept apart for its many options.
void bind_next(py::module_& m) {
  m.def(
      "next",
      [](const py::object& calibrated, const py::object& out, int fins,
         const std::vector<std::string>& resins, const std::vector<double>& thicknesses_mm, int replicates,
         double sd_cm_s, bool random, std::uint64_t seed, int threads, const py::object& progress,
         const py::object& database, const py::object& printer, bool converged,
         const std::vector<double>& frequencies_hz, const std::string& criterion, const py::object& measured,
         bool replicate) {
        const PythonNextArgs a{fins,   resins, thicknesses_mm, frequencies_hz, replicates, sd_cm_s,
                               random, seed,   threads,        converged,      criterion,  replicate};
        return next_fins(calibrated, out, a, measured, progress, database, printer);
      },
      py::arg("calibrated"), py::kw_only(), py::arg("out"), py::arg("fins") = 3,
      py::arg("resins") = std::vector<std::string>{}, py::arg("thicknesses_mm") = std::vector<double>{},
      py::arg("replicates") = 5, py::arg("sd_cm_s") = 0.3, py::arg("random") = false, py::arg("seed") = 1,
      py::arg("threads") = 0, py::arg("progress") = py::none(), py::arg("database") = py::none(),
      py::arg("printer") = py::none(), py::arg("converged") = false,
      py::arg("frequencies_hz") = std::vector<double>{}, py::arg("criterion") = "prediction",
      py::arg("measured") = py::none(), py::arg("replicate") = false,
      R"(Which fins to print next (the CLI's `finforge trials next`): the predicted optimum, then greedy
picks that most lower every candidate's relative prediction variance (criterion="d-optimal": the
calibrated coefficients' log det), from every material of the resin pair (default: the calibrated fin's
and the tab's) at each thickness (default 1, 1.5, 2 mm) and each of frequencies_hz (default: the
calibrated gait). measured: the plan.json (or a list) of fins swum already, not picked again unless
replicate. Writes the picks' designs, next.json and a blind plan into `out`; returns next.json's
contents (every candidate's predicted speed with its 95 % interval, sensitivity and pick). progress:
called on this thread as the candidates' simulations go, with {"done": ..., "total": ...}; raise in it
to stop. converged: every candidate on its own converged chain, as `trials plan`'s.)");
}

}  // namespace

void bind_trials(py::module_& parent) {
  py::module_ m =
      parent.def_submodule("trials", "Test-tank trials: plan them, size them, analyse the results.");
  m.def(
      "plan",
      [](const py::object& designs, const py::object& out, int replicates, std::uint64_t seed,
         double distance_m, double settle_s, double sd_cm_s, int threads, bool blind,
         const py::object& database, const py::object& printer, const std::vector<std::string>& resins,
         double tank_length_m, bool converged, const py::object& progress) {
        TrialPlanDef def;
        def.tank_length_m = tank_length_m;
        def.converged = converged;
        def.replicates = replicates;
        def.seed = seed;
        def.distance_m = distance_m;
        def.settle_s = settle_s;
        def.assumed_sd_m_s = sd_cm_s / 100.0;
        def.threads = threads;
        def.blind = blind;
        return plan(designs, out, def, *load_database(database, printer, resins), progress);
      },
      py::arg("designs"), py::kw_only(), py::arg("out"), py::arg("replicates") = 5, py::arg("seed") = 1,
      py::arg("distance_m") = 1.0, py::arg("settle_s") = 20.0, py::arg("sd_cm_s") = 0.3,
      py::arg("threads") = 0, py::arg("blind") = true, py::arg("database") = py::none(),
      py::arg("printer") = py::none(), py::arg("resins") = std::vector<std::string>{},
      py::arg("tank_length_m") = 0.0, py::arg("converged") = false, py::arg("progress") = py::none(),
      R"(A randomised complete block trial plan (the CLI's `finforge trials plan`), written to `out`.

designs: a list of design files or Designs (bound to materials), or a dict name -> design.
replicates: trials per fin (blocks, 1 .. 100; the paper: 5); seed: the order within blocks;
distance_m: the timed distance; settle_s: swimming before timing; sd_cm_s: the assumed trial-to-trial
sd for the power check; tank_length_m: the tank's length (0: not checked), every fin's settling swim,
timed distance and body must fit. converged: predict each fin on its own converged chain (distributed
forces, 3, 6, 12, ... segments until its speed settles within 1 %, up to 48) instead of its design's N.
blind: the operator's sheet shows fin codes only (key.html holds the
key); False: the open sheet. progress: called on this thread as the fins are predicted, with
{"done": ..., "total": ...} (fins); raise in it to stop. Returns plan.json's contents as a dict (fins with predicted speeds, trials),
plus warnings.)");
  bind_next(m);
  m.def("power", &power, py::arg("difference_cm_s"), py::arg("sd_cm_s") = 0.3,
        "Trials per fin to detect a speed difference (cm/s) at sd (cm/s): a two-sided two-sample t test, "
        "alpha 0.05, power 0.8. Returns a dict: replicates_per_fin, power, test.");
  m.def(
      "analyze",
      [](const py::object& plan, const py::object& sheet, const py::object& out, bool calibrate,
         bool fit_thrust, const std::string& coefficients, int threads, const py::object& database,
         const py::object& printer, const py::object& progress) {
        check_calibration_model(coefficients, "coefficients");
        AnalysisOptions o;
        o.calibrate = calibrate;
        o.fit_thrust = fit_thrust;
        o.coefficients = coefficients;
        o.threads = threads;
        return analyze(plan, sheet, out, o, *load_database(database, printer), progress);
      },
      py::arg("plan"), py::arg("sheet"), py::kw_only(), py::arg("out") = py::none(),
      py::arg("calibrate") = true, py::arg("fit_thrust") = false, py::arg("coefficients") = "drag",
      py::arg("threads") = 0, py::arg("database") = py::none(), py::arg("printer") = py::none(),
      py::arg("progress") = py::none(),
      R"(Analyse a filled sheet against its plan (the CLI's `finforge trials analyze`).

plan: plan.json; sheet: the filled plan.csv (or lists of both: sessions analysed together, the session a
factor); out: default analysis/ beside the (first) plan.
calibrate: fit the body's surge drag to the measured speeds; fit_thrust: also a fin force scale;
coefficients: 'drag', 'drag+thrust', 'drag+damping', 'drag+modulus', 'drag+damping+modulus', 'auto' or 'auto+fin' (AICc). The calibration reports each coefficient's 95 %
interval, the most correlated pair and the model gap; calibrated.json carries them.
progress: called on this thread after each of the calibration's fits with {"done": ..., "total": ...}
(fits); raise in it to stop.
Returns analysis.json's contents as a dict (per-fin mean, sd, ci95 in cm/s, predictions, Spearman,
the block model: block and session effects, drift, pairwise comparisons with Holm's correction; the
calibration), plus out.)");
}

}  // namespace finforge::python
