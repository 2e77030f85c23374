// From an evolved modulus (or a whole design) to the printable materials nearest to it.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "materials/material_database.h"
#include "sim/batch.h"
#include "sim/fin_design.h"

namespace finforge {

// |ln E - ln E_range|: 0 inside [min, max], else the log distance to the nearer end.
double log_modulus_distance(const Material& material, double target_pa);

// The thickness that gives `fin` the same K = E' d h^3 / (12 l) with modulus `modulus_pa` and Poisson
// ratio `poisson_ratio` (E' the plate modulus E / (1 - nu^2)): h' = h (E'_fin / E'_material)^(1/3), m.
double stiffness_matched_thickness(const FinDef& fin, double modulus_pa, double poisson_ratio = 0.0);

// The design's fin made of `material`: its code, nominal modulus and density, and (where the database
// has them) its Poisson ratio and loss factor. Thickness unchanged.
FinDesign with_material(FinDesign design, const Material& material);

// Speeds in cm/s over a material's uncertainty: nominal at the nominal modulus and thickness, min and
// max over the cases simulated.
struct SpeedRange {
  double min_cm_s = 0.0;
  double nominal_cm_s = 0.0;
  double max_cm_s = 0.0;
  int cases = 0;                  // simulations behind the range
  bool all_valid = true;          // false: some case diverged (it counts as 0 speed)
  std::string thickness_warning;  // the printed thickness had to move from the matched one
};

struct MaterialMatch {
  const Material* material = nullptr;
  bool contains_target = false;
  double log_distance = 0.0;
  std::vector<std::string> resins;   // the resin in each slot, loaded ones first (the printer's state)
  std::vector<std::string> same_as;  // other codes of the same numbers (one row, simulated once)
  // With a design:
  std::optional<double> matched_thickness_m;  // K-preserving thickness at the nominal modulus
  double printed_thickness_m = 0.0;           // the matched one brought into the printable range
  std::string thickness_warning;              // empty if the matched thickness prints as it is
  // Stiffness-first matching (with a design): whether a printable thickness gives the design's K at the
  // material's nominal modulus, |ln K_printed / K_target| (0 when it does), and ln(K_max / K_min) over
  // the modulus range and the printer's thickness error at that thickness (smaller: more robust).
  bool reaches_target_stiffness = false;
  double stiffness_log_error = 0.0;
  double stiffness_log_spread = 0.0;
  std::optional<SpeedRange> predicted;
};

struct MatchOptions {
  bool robust = false;        // also vary the thickness by the printer's error; rank by worst-case speed
  int samples = 0;            // extra random (modulus, thickness) draws per material, robust only
  std::uint64_t seed = 1;     // for those draws
  int threads = 0;            // 0 = all cores; results do not depend on it
  bool steady_speed = false;  // the speed over the last cycles (what a tank trial times), not the mean
  // Rank by predicted speed, each material at its fastest printable thickness (a 0.05 mm grid from the
  // printer's minimum feature to 3 mm or the thin-plate limit), not at its stiffness-matched one.
  bool fastest = false;
  // Passed to every simulation (SimulationOptions::interrupt): Python's Ctrl-C. Not owned; no effect on
  // the numbers.
  const std::function<void()>* interrupt = nullptr;
  // Called after every simulation of each batch (the thickness grids, the speeds): a progress line.
  // Not owned; no effect on the numbers.
  const BatchProgress* progress = nullptr;
};

struct MatchReport {
  double target_modulus_pa = 0.0;
  std::vector<MaterialMatch> matches;  // best first
  std::string warning;                 // set when no range contains the target, or nothing is near
  std::string ranking = "log-modulus distance";
};

// Ranks every printable material by log distance to `target_pa` (ties by the distance of the nominal
// modulus, then by code). An InputError when the database has no printable material.
MatchReport rank_materials(const MaterialDatabase& db, double target_pa);

// Adds thickness, stiffness reach and predicted speeds for `design` to every match and re-ranks: by
// stiffness (whether and how robustly a printable thickness reaches the design's K), or (robust) by
// worst-case speed. The warning is kept only when no printable thickness of any material reaches K.
// Each case is one ODE run of the design with the material's modulus, density and thickness.
void predict_matches(const MaterialDatabase& db, const FinDesign& design, const MatchOptions& options,
                     MatchReport& report);

// The thickness a printer can make near `wanted_m`, and (if it had to move it) why, for a fin `height_m`.
// An InputError when no thickness prints: the minimum feature is above the blade's limit.
double printable_thickness(const PrinterProfile& printer, double wanted_m, double height_m,
                           std::string& warning);

// The design bound to `material`: its code, nominal modulus and density; with `keep_stiffness` also the
// thickness that keeps K (an InputError if that is not printable).
// The fastest grade of the report printed at the design's own thickness (each at its nominal modulus, by
// the speed the options rank by): what printing gives without moving the thickness, beside the match's
// pick. One simulation per grade.
struct GradeAtThickness {
  const Material* material = nullptr;  // none when the thickness does not print or no grade simulates
  double thickness_m = 0.0;
  double speed_cm_s = 0.0;
  std::string why_not;  // "thinner than the printer's minimum feature, 0.6 mm", ...
};
GradeAtThickness fastest_at_design_thickness(const MaterialDatabase& db, const FinDesign& design,
                                             const MatchOptions& options, const MatchReport& report);

FinDesign bind_material(const MaterialDatabase& db, const FinDesign& design, const Material& material,
                        bool keep_stiffness);

// The speed range of a design bound to a material in the database, over its modulus range (3 runs).
SpeedRange predict_speed_range(const MaterialDatabase& db, const FinDesign& design,
                               const MatchOptions& options);

nlohmann::json match_report_to_json(const MatchReport& report);

}  // namespace finforge
