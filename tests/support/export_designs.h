// Designs and options the export tests share.
#pragma once

#include "export/fin_export.h"
#include "sim/fin_design.h"

namespace finforge::testing_support {

inline FinDesign printed_fin(const std::string& material = "FLX9885-DM") {
  FinDesign d;  // 8 x 2.5 x 0.1 cm
  d.fin.material.code = material;
  return d;
}

inline TabDef no_tab() {
  TabDef t;
  t.enabled = false;
  return t;
}

inline ExportOptions with_holes() {
  ExportOptions o;
  parse_holes("2x2mm@10mm", "--holes", o.tab);
  return o;
}

}  // namespace finforge::testing_support

namespace finforge::testing_support {

// examples/shaped_graded_fin.json's fin: 2.0 -> 3.2 cm flare, 1.5 -> 0.8 mm taper, three Tango +
// VeroWhitePlus bands (FLX9895-DM to 35 %, FLX9885-DM to 70 %, FLX9870-DM to the tip).
inline FinDesign graded_fin() {
  FinDesign d;
  d.fin.segments = 10;
  d.fin.thickness_m = 1.5e-3;
  d.fin.tip_thickness_m = 0.8e-3;
  d.fin.span_profile = {{0.0, 0.020}, {1.0, 0.032}};
  d.fin.bands = {{0.35, {"FLX9895-DM", 16.9e6, 1160.0}},
                 {0.7, {"FLX9885-DM", 9.09e6, 1160.0}},
                 {1.0, {"FLX9870-DM", 5.29e6, 1160.0}}};
  d.fin.material.code = "FLX9895-DM";
  return d;
}

}  // namespace finforge::testing_support
