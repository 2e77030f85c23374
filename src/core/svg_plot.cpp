#include "core/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace finforge {
namespace {

// Rounded tick step giving about `count` ticks over [lo, hi].
double nice_step(double lo, double hi, int count) {
  const double raw = (hi - lo) / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
      out += "\xEF\xBF\xBD";  // U+FFFD: a control character would make the page ill-formed XML
    else
      out += c;
  }
  return out;
}

namespace {

// The plot area in pixels and the data range it shows.
struct Frame {
  double left = 70, right = 20, top = 40, bottom = 55;
  bool slanted_categories = false;  // category labels too long to sit side by side: drawn at 45 degrees
  double w = 0, h = 0;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;  // x in plotted units (log10 when log_x)
  bool log_x = false;
  double tx(double x) const { return log_x ? std::log10(x) : x; }
  double px(double x) const { return left + (tx(x) - x_lo) / (x_hi - x_lo) * w; }
  double py(double y) const { return top + h - (y - y_lo) / (y_hi - y_lo) * h; }
};

// The range of every finite point and error bar, widened to include y = 0 and a 5 % headroom.
Frame frame_for(const PlotSpec& spec) {
  Frame f;
  f.log_x = spec.log_x;
  std::size_t longest = 0;
  for (const std::string& c : spec.x_categories) longest = std::max(longest, c.size());
  constexpr double kCharWidth = 7.0;  // px at the charts' 12 px sans-serif, a little generous
  if (spec.x_categories.size() * (longest + 1) * kCharWidth > spec.width - f.left - f.right) {
    f.slanted_categories = true;
    f.bottom += 0.71 * longest * kCharWidth;  // the slanted label's height
  }
  f.w = spec.width - f.left - f.right;
  f.h = spec.height - f.top - f.bottom;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const auto& s : spec.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i]) || (spec.log_x && s.x[i] <= 0)) continue;
      const double e = i < s.y_error.size() ? s.y_error[i] : 0.0;
      x_lo = std::min(x_lo, f.tx(s.x[i]));
      x_hi = std::max(x_hi, f.tx(s.x[i]));
      y_lo = std::min(y_lo, s.y[i] - e);
      y_hi = std::max(y_hi, s.y[i] + e);
    }
  }
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  if (!spec.x_categories.empty()) {
    x_lo = -0.6;
    x_hi = static_cast<double>(spec.x_categories.size()) - 0.4;
  }
  if (x_hi <= x_lo) x_hi = x_lo + 1;
  y_lo = std::min(y_lo, 0.0);
  if (y_hi <= y_lo) y_hi = y_lo + 1;
  y_hi += 0.05 * (y_hi - y_lo);
  f.x_lo = x_lo, f.x_hi = x_hi, f.y_lo = y_lo, f.y_hi = y_hi;
  return f;
}

// A vertical grid line with its label under the axis, at pixel x.
void x_tick(std::ostream& o, const Frame& f, double x, double label) {
  o << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << f.top << "\" y2=\"" << f.top + f.h
    << "\" stroke=\"#ddd\"/><text x=\"" << x << "\" y=\"" << f.top + f.h + 16 << "\" text-anchor=\"middle\">"
    << label << "</text>\n";
}

void draw_axes(std::ostream& o, const PlotSpec& spec, const Frame& f) {
  o << "<rect x=\"" << f.left << "\" y=\"" << f.top << "\" width=\"" << f.w << "\" height=\"" << f.h
    << "\" fill=\"none\" stroke=\"#333\"/>\n";
  const double ys = nice_step(f.y_lo, f.y_hi, 6);
  for (double y = std::ceil(f.y_lo / ys) * ys; y <= f.y_hi; y += ys) {
    o << "<line x1=\"" << f.left << "\" x2=\"" << f.left + f.w << "\" y1=\"" << f.py(y) << "\" y2=\""
      << f.py(y) << "\" stroke=\"#ddd\"/><text x=\"" << f.left - 6 << "\" y=\"" << f.py(y) + 4
      << "\" text-anchor=\"end\">" << (std::abs(y) < 1e-12 ? 0.0 : y) << "</text>\n";
  }
  if (!spec.x_categories.empty()) {
    for (std::size_t i = 0; i < spec.x_categories.size(); ++i) {
      const double x = f.left + (static_cast<double>(i) - f.x_lo) / (f.x_hi - f.x_lo) * f.w;
      if (f.slanted_categories)
        o << "<text transform=\"translate(" << x + 4 << "," << f.top + f.h + 12
          << ") rotate(-45)\" text-anchor=\"end\">" << xml_escape(spec.x_categories[i]) << "</text>\n";
      else
        o << "<text x=\"" << x << "\" y=\"" << f.top + f.h + 16 << "\" text-anchor=\"middle\">"
          << xml_escape(spec.x_categories[i]) << "</text>\n";
    }
  } else if (spec.log_x) {
    for (double d = std::floor(f.x_lo); d <= std::ceil(f.x_hi); d += 1.0) {
      if (d < f.x_lo - 1e-9 || d > f.x_hi + 1e-9) continue;
      x_tick(o, f, f.left + (d - f.x_lo) / (f.x_hi - f.x_lo) * f.w, std::pow(10.0, d));
    }
  } else {
    const double xs = nice_step(f.x_lo, f.x_hi, 8);
    for (double x = std::ceil(f.x_lo / xs) * xs; x <= f.x_hi + 1e-12; x += xs)
      x_tick(o, f, f.left + (x - f.x_lo) / (f.x_hi - f.x_lo) * f.w, std::abs(x) < 1e-12 ? 0.0 : x);
  }
  o << "<text x=\"" << f.left + f.w / 2 << "\" y=\"" << spec.height - 12 << "\" text-anchor=\"middle\">"
    << xml_escape(spec.x_label) << "</text>\n";
  o << "<text transform=\"translate(16," << f.top + f.h / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << xml_escape(spec.y_label) << "</text>\n";
}

// One point's bar, error bar and marker.
void draw_point(std::ostream& o, const PlotSeries& s, std::size_t i, const Frame& f) {
  if (s.bar_width > 0) {
    const double x0 = f.px(s.x[i] - 0.5 * s.bar_width), x1 = f.px(s.x[i] + 0.5 * s.bar_width);
    o << "<rect x=\"" << x0 << "\" y=\"" << std::min(f.py(s.y[i]), f.py(0)) << "\" width=\"" << x1 - x0
      << "\" height=\"" << std::abs(f.py(0) - f.py(s.y[i])) << "\" fill=\"" << s.color << "\" fill-opacity=\""
      << s.opacity << "\"/>\n";
  }
  if (i < s.y_error.size() && s.y_error[i] > 0)
    o << "<line x1=\"" << f.px(s.x[i]) << "\" x2=\"" << f.px(s.x[i]) << "\" y1=\""
      << f.py(s.y[i] - s.y_error[i]) << "\" y2=\"" << f.py(s.y[i] + s.y_error[i]) << "\" stroke=\""
      << (s.bar_width > 0 ? "#222" : s.color) << "\" stroke-width=\"1.5\"/>\n";
  if (s.marker_radius > 0)
    o << "<circle cx=\"" << f.px(s.x[i]) << "\" cy=\"" << f.py(s.y[i]) << "\" r=\"" << s.marker_radius
      << "\" fill=\"" << s.color << "\" fill-opacity=\"" << s.opacity << "\"/>\n";
}

void draw_series(std::ostream& o, const PlotSpec& spec, const Frame& f) {
  for (const auto& s : spec.series) {
    if (s.line && s.x.size() > 1) {
      o << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"2\" stroke-opacity=\""
        << s.opacity << "\" points=\"";
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.y[i])) o << f.px(s.x[i]) << ',' << f.py(s.y[i]) << ' ';
      o << "\"/>\n";
    }
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.y[i])) draw_point(o, s, i, f);
  }
}

// How many points (and line vertices) of the chart fall inside a box, in pixels.
int points_inside(const PlotSpec& spec, const Frame& f, double x0, double y0, double x1, double y1) {
  int n = 0;
  for (const auto& s : spec.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      const double x = f.px(s.x[i]), y = f.py(s.y[i]);
      n += (x >= x0 && x <= x1 && y >= y0 && y <= y1) ? 1 : 0;
    }
  return n;
}

// In the corner of the plot that covers the fewest points (top right first on a tie), on a pale
// background, so that a legend never hides the data it names.
void draw_legend(std::ostream& o, const PlotSpec& spec, const Frame& f) {
  std::size_t longest = 0, rows = 0;
  for (const auto& s : spec.series)
    if (!s.label.empty()) longest = std::max(longest, s.label.size()), ++rows;
  if (rows == 0) return;
  const double width = 30 + 6.5 * static_cast<double>(longest), height = 16.0 * static_cast<double>(rows) + 6;
  const double right_x = f.left + f.w - width - 4, left_x = f.left + 4;
  const double top_y = f.top + 4, bottom_y = f.top + f.h - height - 4;
  const std::pair<double, double> corners[] = {
      {right_x, top_y}, {left_x, top_y}, {right_x, bottom_y}, {left_x, bottom_y}};
  std::pair<double, double> at = corners[0];
  int fewest = -1;
  for (const auto& [x, y] : corners) {
    const int n = points_inside(spec, f, x - 4, y - 4, x + width + 4, y + height + 4);
    if (fewest < 0 || n < fewest) fewest = n, at = {x, y};
  }
  o << "<rect x=\"" << at.first << "\" y=\"" << at.second << "\" width=\"" << width << "\" height=\""
    << height << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#ccc\"/>\n";
  double ly = at.second + 15;
  for (const auto& s : spec.series) {
    if (s.label.empty()) continue;
    o << "<rect x=\"" << at.first + 6 << "\" y=\"" << ly - 9 << "\" width=\"12\" height=\"10\" fill=\""
      << s.color << "\"/><text x=\"" << at.first + 24 << "\" y=\"" << ly << "\">" << xml_escape(s.label)
      << "</text>\n";
    ly += 16;
  }
}

}  // namespace

std::string render_svg(const PlotSpec& spec) {
  const Frame frame = frame_for(spec);
  std::ostringstream o;
  o.precision(5);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << spec.width << "\" height=\"" << spec.height
    << "\" viewBox=\"0 0 " << spec.width << ' ' << spec.height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << spec.width / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
    << xml_escape(spec.title) << "</text>\n";
  draw_axes(o, spec, frame);
  draw_series(o, spec, frame);
  draw_legend(o, spec, frame);
  o << "</svg>\n";
  return o.str();
}

}  // namespace finforge
