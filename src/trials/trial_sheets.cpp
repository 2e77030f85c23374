// The blind plan's two sheets: the operator's (fin codes, nothing predicted) and the key (codes to fins,
// with every prediction), kept apart so that the person timing cannot favour a prediction.
#include <algorithm>
#include <numbers>
#include <sstream>

#include "core/svg_plot.h"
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
    << " m. Whoever times should not see key.html.</p>\n";
  o << "<table><thead><tr><th>trial</th><th>block</th><th>fin</th><th>measured time s</th>"
       "<th>measured distance m</th><th>notes</th></tr></thead><tbody>\n";
  for (const auto& t : p.trials) {
    const PlannedFin& f = *std::find_if(p.fins.begin(), p.fins.end(), [&](auto& x) { return x.id == t.fin; });
    o << "<tr><td>" << t.trial << "</td><td>" << t.block << "</td><td><b>" << xml_escape(f.code)
      << "</b></td><td class=\"fill\"></td><td class=\"fill\"></td><td class=\"fill\" "
         "style=\"min-width:200px\"></td></tr>\n";
  }
  o << "</tbody></table>\n<p>Enter the results in plan.csv (measured_time_s, measured_distance_m, notes) and "
       "run <code>finforge trials analyze plan.json plan.csv</code>; it decodes the "
       "fins.</p>\n</body></html>\n";
  return o.str();
}

std::string key_sheet_html(const TrialPlan& p) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>finforge trial key</title>\n"
    << kStyle << "</head><body>\n<h1>Trial key: not for the person timing</h1>\n";
  o << "<p>Label each printed fin with its code before the session. Predicted speeds are the simulator's "
       "steady speeds; the range is over the material's modulus range, and the 95 % interval (calibrated "
       "designs) adds the calibration's uncertainty and the printer's thickness error.</p>\n";
  o << "<table><thead><tr><th>code</th><th>fin</th><th>material</th><th>L x H x t</th><th>servo</th>"
       "<th>predicted cm/s (range)</th><th>95 % interval cm/s</th><th>expected s</th></tr></thead><tbody>\n";
  for (const auto& f : p.fins) {
    const FinDesign& d = f.design;
    o << "<tr><td><b>" << xml_escape(f.code) << "</b></td><td>" << xml_escape(f.id) << "</td><td>"
      << xml_escape(d.fin.material.code) << "</td><td>" << num(d.fin.length_m * 100) << " x "
      << num(d.fin.height_m * 100) << " cm x " << num(d.fin.thickness_m * 1e3) << " mm</td><td>"
      << num(d.gait.frequency_hz) << " Hz &plusmn;" << num(d.gait.amplitude_rad * kDeg) << "&deg;</td><td>"
      << num(f.predicted_cm_s) << " (" << num(f.predicted_min_cm_s) << "&ndash;" << num(f.predicted_max_cm_s)
      << ")</td><td>"
      << (d.calibration ? num(f.predicted_low_95_cm_s) + "&ndash;" + num(f.predicted_high_95_cm_s)
                        : "&ndash;")
      << "</td><td>" << num(f.expected_time_s) << "</td></tr>\n";
  }
  o << "</tbody></table>\n</body></html>\n";
  return o.str();
}

}  // namespace finforge
