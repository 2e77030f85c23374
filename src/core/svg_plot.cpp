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
  bool log_x = false, log_y = false;
  double tx(double x) const { return log_x ? std::log10(x) : x; }
  double ty(double y) const { return log_y ? std::log10(y) : y; }
  double px(double x) const { return left + (tx(x) - x_lo) / (x_hi - x_lo) * w; }
  double py(double y) const { return top + h - (ty(y) - y_lo) / (y_hi - y_lo) * h; }
  // A point the axes can show (a log axis has no place for zero or below).
  bool shown(double x, double y) const {
    return std::isfinite(y) && !(log_x && x <= 0) && !(log_y && y <= 0);
  }
};

// The range of every point the axes can show and its error bar, widened to include y = 0 and a 5 % headroom
// (a log axis: to whole decades).
Frame frame_for(const PlotSpec& spec) {
  Frame f;
  f.log_x = spec.log_x;
  f.log_y = spec.log_y;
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
      if (!f.shown(s.x[i], s.y[i])) continue;
      const double e = i < s.y_error.size() && !f.log_y ? s.y_error[i] : 0.0;
      x_lo = std::min(x_lo, f.tx(s.x[i]));
      x_hi = std::max(x_hi, f.tx(s.x[i]));
      y_lo = std::min(y_lo, f.ty(s.y[i] - e));
      y_hi = std::max(y_hi, f.ty(s.y[i] + e));
    }
  }
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  if (!spec.x_categories.empty()) {
    x_lo = -0.6;
    x_hi = static_cast<double>(spec.x_categories.size()) - 0.4;
  }
  if (x_hi <= x_lo) x_hi = x_lo + 1;
  if (f.log_y) {  // whole decades around the data
    y_lo = std::floor(y_lo);
    y_hi = std::max(std::ceil(y_hi), y_lo + 1);
  } else {
    y_lo = std::min(y_lo, 0.0);
    if (y_hi <= y_lo) y_hi = y_lo + 1;
    y_hi += 0.05 * (y_hi - y_lo);
  }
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
  const double ys = f.log_y ? 1.0 : nice_step(f.y_lo, f.y_hi, 6);
  for (double t = std::ceil(f.y_lo / ys) * ys; t <= f.y_hi + 1e-12; t += ys) {
    const double y = f.log_y ? std::pow(10.0, t) : t, py = f.py(y);
    o << "<line x1=\"" << f.left << "\" x2=\"" << f.left + f.w << "\" y1=\"" << py << "\" y2=\"" << py
      << "\" stroke=\"#ddd\"/><text x=\"" << f.left - 6 << "\" y=\"" << py + 4 << "\" text-anchor=\"end\">"
      << (std::abs(y) < 1e-12 ? 0.0 : y) << "</text>\n";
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
        if (f.shown(s.x[i], s.y[i])) o << f.px(s.x[i]) << ',' << f.py(s.y[i]) << ' ';
      o << "\"/>\n";
    }
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (f.shown(s.x[i], s.y[i])) draw_point(o, s, i, f);
  }
}

struct Box {
  double x0, y0, x1, y1;
};

// Whether the segment (ax, ay)-(bx, by) crosses the box (Liang and Barsky's clipping).
bool segment_hits(const Box& b, double ax, double ay, double bx, double by) {
  double t0 = 0, t1 = 1;
  const double dx = bx - ax, dy = by - ay;
  for (const auto& [p, q] : {std::pair{-dx, ax - b.x0}, {dx, b.x1 - ax}, {-dy, ay - b.y0}, {dy, b.y1 - ay}}) {
    if (p == 0) {
      if (q < 0) return false;
      continue;
    }
    const double t = q / p;
    if (p < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

// How many marks of the chart (markers, line segments, error bars, bars) a box touches, in pixels.
int marks_inside(const PlotSpec& spec, const Frame& f, const Box& box) {
  int n = 0;
  for (const auto& s : spec.series) {
    const Box grown{box.x0 - s.marker_radius, box.y0 - s.marker_radius, box.x1 + s.marker_radius,
                    box.y1 + s.marker_radius};
    bool has_last = false;
    double lx = 0, ly = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!f.shown(s.x[i], s.y[i])) continue;
      const double x = f.px(s.x[i]), y = f.py(s.y[i]);
      n += (x >= grown.x0 && x <= grown.x1 && y >= grown.y0 && y <= grown.y1) ? 1 : 0;
      if (s.line && has_last && segment_hits(box, lx, ly, x, y)) ++n;
      if (i < s.y_error.size() && s.y_error[i] > 0 && !f.log_y &&
          segment_hits(box, x, f.py(s.y[i] - s.y_error[i]), x, f.py(s.y[i] + s.y_error[i])))
        ++n;
      if (s.bar_width > 0) {
        const double x0 = f.px(s.x[i] - 0.5 * s.bar_width), x1 = f.px(s.x[i] + 0.5 * s.bar_width);
        const double y0 = std::min(y, f.py(0)), y1 = std::max(y, f.py(0));
        n += (x0 <= box.x1 && x1 >= box.x0 && y0 <= box.y1 && y1 >= box.y0) ? 1 : 0;
      }
      has_last = true, lx = x, ly = y;
    }
  }
  return n;
}

// Where the legend goes: the corner of the plot whose box touches no mark (top right first), else
// beside the plot, on the right, where it hides nothing.
struct LegendPlace {
  double x = 0, y = 0, width = 0, height = 0;
  bool outside = false;
  int rows = 0;
};

LegendPlace place_legend(const PlotSpec& spec, const Frame& f) {
  LegendPlace at;
  std::size_t longest = 0;
  for (const auto& s : spec.series)
    if (!s.label.empty()) longest = std::max(longest, s.label.size()), ++at.rows;
  if (at.rows == 0) return at;
  at.width = 32 + 7.0 * static_cast<double>(longest), at.height = 16.0 * at.rows + 6;
  const double right_x = f.left + f.w - at.width - 4, left_x = f.left + 4;
  const double top_y = f.top + 4, bottom_y = f.top + f.h - at.height - 4;
  for (const auto& [x, y] :
       {std::pair{right_x, top_y}, {left_x, top_y}, {right_x, bottom_y}, {left_x, bottom_y}})
    if (marks_inside(spec, f, {x - 4, y - 4, x + at.width + 4, y + at.height + 4}) == 0) {
      at.x = x, at.y = y;
      return at;
    }
  at.outside = true;
  at.x = spec.width - f.right + 12, at.y = f.top;
  return at;
}

// On a pale background, so that even a legend beside the plot reads as one box.
void draw_legend(std::ostream& o, const PlotSpec& spec, const LegendPlace& at) {
  if (at.rows == 0) return;
  o << "<rect x=\"" << at.x << "\" y=\"" << at.y << "\" width=\"" << at.width << "\" height=\"" << at.height
    << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#ccc\" class=\"legend\"/>\n";
  double ly = at.y + 15;
  for (const auto& s : spec.series) {
    if (s.label.empty()) continue;
    o << "<rect x=\"" << at.x + 6 << "\" y=\"" << ly - 9 << "\" width=\"12\" height=\"10\" fill=\"" << s.color
      << "\"/><text x=\"" << at.x + 24 << "\" y=\"" << ly << "\">" << xml_escape(s.label) << "</text>\n";
    ly += 16;
  }
}

}  // namespace

std::string render_svg(const PlotSpec& spec) {
  const Frame frame = frame_for(spec);
  const LegendPlace legend = place_legend(spec, frame);
  const double width = legend.outside ? legend.x + legend.width + 8 : spec.width;
  std::ostringstream o;
  o.precision(5);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << spec.height
    << "\" viewBox=\"0 0 " << width << ' ' << spec.height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << spec.width / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
    << xml_escape(spec.title) << "</text>\n";
  draw_axes(o, spec, frame);
  draw_series(o, spec, frame);
  draw_legend(o, spec, legend);
  o << "</svg>\n";
  return o.str();
}

}  // namespace finforge
