// Minimal self-contained SVG charts (lines, scatter and bars with axes and a legend): the figures of
// evolve, sweep and trials. No dependency; opens in any browser and embeds in HTML.
#pragma once

#include <string>
#include <vector>

namespace finforge {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> y_error;  // optional, half-widths: drawn as error bars
  std::string color = "#1f77b4";
  bool line = true;          // false: markers only
  double marker_radius = 0;  // > 0: draw markers
  double opacity = 1.0;
  double bar_width = 0;  // > 0: bars from 0 to y, this wide in x units (categorical charts)
};

struct PlotSpec {
  std::string title, x_label, y_label;
  bool log_x = false;
  bool log_y = false;  // decades up the axis: a quantity that spans orders of magnitude (EI along a hinge)
  std::vector<std::string> x_categories;  // non-empty: x = 0, 1, ... labelled by these
  int width = 640, height = 400;
  std::vector<PlotSeries> series;
};

std::string render_svg(const PlotSpec& spec);

// Text made safe inside XML/HTML elements and attribute values: & < > " escaped.
std::string xml_escape(const std::string& text);

}  // namespace finforge
