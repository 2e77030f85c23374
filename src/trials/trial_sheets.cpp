// The blind plan's two sheets: the operator's (fin codes, nothing predicted) and the key (codes to fins,
// with every prediction), kept apart so that the person timing cannot favour a prediction.
#include <algorithm>
#include <sstream>

#include "core/svg_plot.h"
#include "trials/trial_part.h"
#include "trials/trial_plan.h"

namespace finforge {
namespace {

std::string num(double v, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

const char* kStyle =
    "<style>@page{size:A4 landscape;margin:12mm}body{font-family:sans-serif;font-size:11px}"
    "table{border-collapse:collapse;width:100%}td,th{border:1px solid #444;padding:4px 5px;text-align:left}"
    "td.fill{min-width:90px}tr{page-break-inside:avoid}.head td{border:none;padding:6px 8px 6px 0}"
    ".line{display:inline-block;min-width:150px;border-bottom:1px solid #000}</style>";

// The gait of the trial's fin, and whether the servo must be set again for it: a different gait from the
// trial before (the first trial always sets it).
const GaitDef& gait_of(const TrialPlan& p, const PlannedTrial& t) {
  return std::find_if(p.fins.begin(), p.fins.end(), [&](auto& x) { return x.id == t.fin; })->design.gait;
}

bool same_gait(const GaitDef& a, const GaitDef& b) {
  return a.frequency_hz == b.frequency_hz && a.amplitude_rad == b.amplitude_rad && a.bias_rad == b.bias_rad;
}

int gait_count(const TrialPlan& p) {
  std::vector<const GaitDef*> seen;
  for (const PlannedFin& f : p.fins)
    if (std::none_of(seen.begin(), seen.end(),
                     [&](const GaitDef* g) { return same_gait(*g, f.design.gait); }))
      seen.push_back(&f.design.gait);
  return static_cast<int>(seen.size());
}

double tank_needed(const TrialPlan& p) {
  double most = 0.0;
  for (const PlannedFin& f : p.fins) most = std::max(most, f.tank_needed_m);
  return most;
}

}  // namespace

std::string blind_sheet_html(const TrialPlan& p) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>finforge trial sheet "
       "(blind)</title>\n"
    << kStyle << "</head><body>\n<h1>Test-tank trial sheet (blind)</h1>\n";
  o << "<table class=\"head\"><tr><td>Date: <span class=\"line\"></span></td><td>Operator: <span "
       "class=\"line\"></span></td><td>Water temperature (&deg;C): <span class=\"line\"></span></td></tr>"
       "<tr><td>Servo settings checked: <span class=\"line\"></span></td><td>Battery voltage (V): <span "
       "class=\"line\"></span></td><td>Robot / tank: <span class=\"line\"></span></td></tr></table>\n";
  o << "<p>Fins are named by the code on their label. " << p.def.replicates
    << " blocks; every block swims every fin once in the order below (randomised). Let the fish swim "
    << num(p.def.settle_s, 4) << " s before timing, then time " << num(p.def.distance_m, 4)
    << " m: the tank needs at least " << num(tank_needed(p)) << " m of straight water"
    << (p.def.tank_length_m > 0 ? " (it has " + num(p.def.tank_length_m) + " m)" : "")
    << ". Whoever times should not see key.html.</p>\n";
  const int gaits = gait_count(p);
  if (gaits > 1)
    o << "<p><b>" << gaits << " servo settings in this plan:</b> set the servo again where a row says "
      << "<b>set servo</b>.</p>\n";
  o << "<table><thead><tr><th>trial</th><th>block</th><th>fin</th><th>servo</th><th>measured time s</th>"
       "<th>measured distance m</th><th>notes</th></tr></thead><tbody>\n";
  for (std::size_t i = 0; i < p.trials.size(); ++i) {
    const PlannedTrial& t = p.trials[i];
    const PlannedFin& f = *std::find_if(p.fins.begin(), p.fins.end(), [&](auto& x) { return x.id == t.fin; });
    const bool change = gaits > 1 && (i == 0 || !same_gait(gait_of(p, p.trials[i - 1]), f.design.gait));
    o << "<tr><td>" << t.trial << "</td><td>" << t.block << "</td><td><b>" << xml_escape(f.code)
      << "</b></td><td>" << (change ? "<b>set servo</b> " : "") << xml_escape(gait_text(f.design.gait))
      << "</td><td class=\"fill\"></td><td class=\"fill\"></td><td class=\"fill\" "
         "style=\"min-width:200px\"></td></tr>\n";
  }
  o << "</tbody></table>\n<p>Enter the results in plan.csv (measured_time_s, measured_distance_m, notes) and "
       "run <code>finforge trials analyze plan.json plan.csv</code>; it decodes the "
       "fins.</p>\n</body></html>\n";
  return o.str();
}

std::string key_sheet_html(const TrialPlan& p) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>finforge trial key</title>\n"
    << kStyle << "</head><body>\n<h1>Trial key: not for the person timing</h1>\n";
  o << "<p>Label each printed fin with its code before the session. The part is what is printed: each "
       "band's material and chord range (root 0 %, trailing edge 100 %; a voxel blade: its resins and the "
       "rigid fraction along the chord), length x root -> tip span, root -> tip thickness. Predicted "
       "speeds are the simulator's mean speeds over the first "
    << num(kTimedWindowS) << " s of timing after the " << num(p.def.settle_s)
    << " s settle; the range is over every band's modulus range and the printer's thickness error, and "
       "the 95 % interval (calibrated designs) adds the calibration's uncertainty.";
  if (!p.def.tab.empty()) o << " Every fin has the tab " << xml_escape(p.def.tab) << ".";
  o << "</p>\n<table><thead><tr><th>code</th><th>fin</th><th>part</th><th>resins</th><th>servo</th>"
       "<th>predicted cm/s (range)</th><th>95 % interval cm/s</th><th>expected s</th><th>tank m</th></tr>"
       "</thead><tbody>\n";
  for (const auto& f : p.fins) {
    const FinDesign& d = f.design;
    std::string resins;
    for (const std::string& r : f.resins) resins += (resins.empty() ? "" : " + ") + r;
    o << "<tr><td><b>" << xml_escape(f.code) << "</b></td><td>" << xml_escape(f.id) << "</td><td>"
      << xml_escape(f.part.empty() ? d.fin.material.code : f.part) << "</td><td>" << xml_escape(resins)
      << "</td><td>" << xml_escape(gait_text(d.gait)) << "</td><td>" << num(f.predicted_cm_s) << " ("
      << num(f.predicted_min_cm_s) << "&ndash;" << num(f.predicted_max_cm_s) << ")</td><td>"
      << (d.calibration ? num(f.predicted_low_95_cm_s) + "&ndash;" + num(f.predicted_high_95_cm_s)
                        : "&ndash;")
      << "</td><td>" << num(f.expected_time_s) << "</td><td>" << num(f.tank_needed_m) << "</td></tr>\n";
  }
  o << "</tbody></table>\n</body></html>\n";
  return o.str();
}

}  // namespace finforge
