// Trial plans' fins and filled sheets for the trials tests: three printed fins and a sheet filled from a
// speed per fin.
#pragma once

#include <algorithm>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "materials/material_database.h"
#include "sim/design_io.h"
#include "trials/trial_plan.h"

namespace finforge::testing_support {

// Three printed fins of different materials in `dir`, short runs.
inline std::vector<std::string> three_fins(const std::filesystem::path& dir) {
  std::vector<std::string> files;
  for (const char* code : {"FLX9860-DM", "FLX9885-DM", "RGD835"}) {
    FinDesign d;
    d.fin.material.code = code;
    d.fin.material.youngs_modulus_pa = default_material_database().at(code).nominal_modulus_pa();
    d.simulation.duration_s = 6.0;
    files.push_back((dir / (std::string(code) + ".json")).string());
    write_design_file(files.back(), d);
  }
  return files;
}

inline std::string filled_sheet(const TrialPlan& plan,
                                const std::function<double(const PlannedFin&)>& speed_cm_s) {
  std::ostringstream o;
  o << "trial,block,fin,measured_time_s,measured_distance_m,notes\n";
  for (const auto& t : plan.trials) {
    const PlannedFin& f =
        *std::find_if(plan.fins.begin(), plan.fins.end(), [&](auto& x) { return x.id == t.fin; });
    o.precision(12);
    o << t.trial << ',' << t.block << ',' << sheet_label(plan, f) << ',' << 100.0 / speed_cm_s(f)
      << ",1.0,\"calm, 21 C\"\n";
  }
  return o.str();
}

}  // namespace finforge::testing_support
