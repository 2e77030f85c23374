#include "svg_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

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
    else
      out += c;
  }
  return out;
}

std::string render_svg(const PlotSpec& spec) {
  const double left = 70, right = 20, top = 40, bottom = 55;
  const double w = spec.width - left - right, h = spec.height - top - bottom;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  const auto tx = [&](double x) { return spec.log_x ? std::log10(x) : x; };
  for (const auto& s : spec.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i]) || (spec.log_x && s.x[i] <= 0)) continue;
      const double e = i < s.y_error.size() ? s.y_error[i] : 0.0;
      x_lo = std::min(x_lo, tx(s.x[i]));
      x_hi = std::max(x_hi, tx(s.x[i]));
      y_lo = std::min(y_lo, s.y[i] - e);
      y_hi = std::max(y_hi, s.y[i] + e);
    }
  }
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  const bool categorical = !spec.x_categories.empty();
  if (categorical) {
    x_lo = -0.6;
    x_hi = static_cast<double>(spec.x_categories.size()) - 0.4;
  }
  if (x_hi <= x_lo) x_hi = x_lo + 1;
  y_lo = std::min(y_lo, 0.0);
  if (y_hi <= y_lo) y_hi = y_lo + 1;
  y_hi += 0.05 * (y_hi - y_lo);
  const auto px = [&](double x) { return left + (tx(x) - x_lo) / (x_hi - x_lo) * w; };
  const auto py = [&](double y) { return top + h - (y - y_lo) / (y_hi - y_lo) * h; };

  std::ostringstream o;
  o.precision(5);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << spec.width << "\" height=\"" << spec.height
    << "\" viewBox=\"0 0 " << spec.width << ' ' << spec.height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << spec.width / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
    << xml_escape(spec.title) << "</text>\n";
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << w << "\" height=\"" << h
    << "\" fill=\"none\" stroke=\"#333\"/>\n";
  const double ys = nice_step(y_lo, y_hi, 6);
  for (double y = std::ceil(y_lo / ys) * ys; y <= y_hi; y += ys) {
    o << "<line x1=\"" << left << "\" x2=\"" << left + w << "\" y1=\"" << py(y) << "\" y2=\"" << py(y)
      << "\" stroke=\"#ddd\"/><text x=\"" << left - 6 << "\" y=\"" << py(y) + 4 << "\" text-anchor=\"end\">"
      << (std::abs(y) < 1e-12 ? 0.0 : y) << "</text>\n";
  }
  if (categorical) {
    for (std::size_t i = 0; i < spec.x_categories.size(); ++i)
      o << "<text x=\"" << left + (static_cast<double>(i) - x_lo) / (x_hi - x_lo) * w << "\" y=\""
        << top + h + 16 << "\" text-anchor=\"middle\">" << xml_escape(spec.x_categories[i]) << "</text>\n";
  } else if (spec.log_x) {
    for (double d = std::floor(x_lo); d <= std::ceil(x_hi); d += 1.0) {
      if (d < x_lo - 1e-9 || d > x_hi + 1e-9) continue;
      const double x = left + (d - x_lo) / (x_hi - x_lo) * w;
      o << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << top << "\" y2=\"" << top + h
        << "\" stroke=\"#ddd\"/><text x=\"" << x << "\" y=\"" << top + h + 16 << "\" text-anchor=\"middle\">"
        << std::pow(10.0, d) << "</text>\n";
    }
  } else {
    const double xs = nice_step(x_lo, x_hi, 8);
    for (double x = std::ceil(x_lo / xs) * xs; x <= x_hi + 1e-12; x += xs) {
      const double p = left + (x - x_lo) / (x_hi - x_lo) * w;
      o << "<line x1=\"" << p << "\" x2=\"" << p << "\" y1=\"" << top << "\" y2=\"" << top + h
        << "\" stroke=\"#ddd\"/><text x=\"" << p << "\" y=\"" << top + h + 16 << "\" text-anchor=\"middle\">"
        << (std::abs(x) < 1e-12 ? 0.0 : x) << "</text>\n";
    }
  }
  o << "<text x=\"" << left + w / 2 << "\" y=\"" << spec.height - 12 << "\" text-anchor=\"middle\">"
    << xml_escape(spec.x_label) << "</text>\n";
  o << "<text transform=\"translate(16," << top + h / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << xml_escape(spec.y_label) << "</text>\n";
  for (const auto& s : spec.series) {
    if (s.line && s.x.size() > 1) {
      o << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"2\" stroke-opacity=\""
        << s.opacity << "\" points=\"";
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.y[i])) o << px(s.x[i]) << ',' << py(s.y[i]) << ' ';
      o << "\"/>\n";
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      if (s.bar_width > 0) {
        const double x0 = px(s.x[i] - 0.5 * s.bar_width), x1 = px(s.x[i] + 0.5 * s.bar_width);
        o << "<rect x=\"" << x0 << "\" y=\"" << std::min(py(s.y[i]), py(0)) << "\" width=\"" << x1 - x0
          << "\" height=\"" << std::abs(py(0) - py(s.y[i])) << "\" fill=\"" << s.color << "\" fill-opacity=\""
          << s.opacity << "\"/>\n";
      }
      if (i < s.y_error.size() && s.y_error[i] > 0)
        o << "<line x1=\"" << px(s.x[i]) << "\" x2=\"" << px(s.x[i]) << "\" y1=\""
          << py(s.y[i] - s.y_error[i]) << "\" y2=\"" << py(s.y[i] + s.y_error[i]) << "\" stroke=\""
          << (s.bar_width > 0 ? "#222" : s.color) << "\" stroke-width=\"1.5\"/>\n";
      if (s.marker_radius > 0)
        o << "<circle cx=\"" << px(s.x[i]) << "\" cy=\"" << py(s.y[i]) << "\" r=\"" << s.marker_radius
          << "\" fill=\"" << s.color << "\" fill-opacity=\"" << s.opacity << "\"/>\n";
    }
  }
  double ly = top + 14;
  std::size_t longest = 0;
  for (const auto& s : spec.series) longest = std::max(longest, s.label.size());
  const double legend_x = left + w - 26 - 6.5 * static_cast<double>(longest);  // ~6.5 px a character at 12 px
  for (const auto& s : spec.series) {
    if (s.label.empty()) continue;
    o << "<rect x=\"" << legend_x << "\" y=\"" << ly - 9 << "\" width=\"12\" height=\"10\" fill=\"" << s.color
      << "\"/><text x=\"" << legend_x + 18 << "\" y=\"" << ly << "\">" << xml_escape(s.label) << "</text>\n";
    ly += 16;
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace finforge
