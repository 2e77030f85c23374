// The only translation unit with CGAL: it takes ~30 s and ~1.5 GB to compile on a 2-core machine.
#include "export/fin_mesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/files.h"
#include "core/units.h"

namespace finforge {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

constexpr int kHoleSides = 64;  // the polygon's area is 0.16 % short of the circle's

std::string mm(double m) {
  std::ostringstream s;
  s.precision(4);
  s << m * 1e3 << " mm";
  return s.str();
}

// Returns false if a face could not be added without breaking 2-manifoldness.
bool to_surface_mesh(const TriangleMesh& in, Mesh& out) {
  std::vector<Mesh::Vertex_index> v;
  v.reserve(in.vertices.size());
  for (const auto& p : in.vertices) v.push_back(out.add_vertex(Point(p[0], p[1], p[2])));
  bool ok = true;
  for (const auto& t : in.triangles) {
    if (t[0] >= v.size() || t[1] >= v.size() || t[2] >= v.size()) return false;
    ok = out.add_face(v[t[0]], v[t[1]], v[t[2]]) != Mesh::null_face() && ok;
  }
  return ok;
}

// Vertices sorted by position, each triangle started at its lowest vertex (orientation kept), triangles
// sorted: CGAL's corefinement orders its output by heap addresses, so without this the same solid could
// come out in a different order, and a file in different bytes, from one run to the next.
TriangleMesh canonical(const TriangleMesh& in) {
  std::vector<std::uint32_t> order(in.vertices.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return in.vertices[a] < in.vertices[b]; });
  std::vector<std::uint32_t> new_index(order.size());
  TriangleMesh out;
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    new_index[order[i]] = i;
    out.vertices.push_back(in.vertices[order[i]]);
  }
  for (const auto& t : in.triangles) {
    std::array<std::uint32_t, 3> r{new_index[t[0]], new_index[t[1]], new_index[t[2]]};
    std::rotate(r.begin(), std::min_element(r.begin(), r.end()), r.end());
    out.triangles.push_back(r);
  }
  std::sort(out.triangles.begin(), out.triangles.end());
  return out;
}

TriangleMesh from_surface_mesh(Mesh mesh) {
  mesh.collect_garbage();
  TriangleMesh out;
  for (const auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    out.vertices.push_back({p.x(), p.y(), p.z()});
  }
  for (const auto f : mesh.faces()) {
    std::array<std::uint32_t, 3> t{};
    int i = 0;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (i < 3) t[i] = static_cast<std::uint32_t>(v.idx());
      ++i;
    }
    if (i != 3)
      throw std::runtime_error("mesh: a face with " + std::to_string(i) + " sides (expected triangles)");
    out.triangles.push_back(t);
  }
  return canonical(out);
}

TriangleMesh box(double x0, double x1, double y0, double y1, double z0, double z1) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? x1 : x0, i & 2 ? y1 : y0, i & 4 ? z1 : z0});
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

// A regular prism along z standing in for a cylinder.
TriangleMesh prism(double cx, double cy, double radius, double z0, double z1) {
  TriangleMesh m;
  const auto n = static_cast<std::uint32_t>(kHoleSides);
  for (const double z : {z0, z1})
    for (std::uint32_t i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * i / n;
      m.vertices.push_back({cx + radius * std::cos(a), cy + radius * std::sin(a), z});
    }
  m.vertices.push_back({cx, cy, z0});
  m.vertices.push_back({cx, cy, z1});
  const std::uint32_t bottom = 2 * n, top = 2 * n + 1;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    m.triangles.push_back({bottom, j, i});
    m.triangles.push_back({top, n + i, n + j});
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  return m;
}

// Checks a solid and its volume against the analytic one; throws if it is not printable geometry.
void require_sound(const TriangleMesh& mesh, double analytic_m3, const std::string& what) {
  const SolidCheck c = check_solid(mesh);
  if (!c.failure().empty())
    throw std::runtime_error(what + ": the solid is " + c.failure() + " (not written)");
  if (std::abs(c.volume_m3 - analytic_m3) > 1e-3 * analytic_m3) {
    std::ostringstream s;
    s << what << ": volume " << c.volume_m3 * 1e9 << " mm^3 differs from the analytic " << analytic_m3 * 1e9
      << " mm^3 by more than 0.1 % (not written)";
    throw std::runtime_error(s.str());
  }
}

}  // namespace

namespace {
constexpr double kHoleWall = 0.6e-3;  // the printer's minimum feature: thinner webs break or do not print
}

double root_span_for_holes_m(const TabDef& tab) {
  if (tab.hole_count == 0) return 0.0;
  return (tab.hole_count - 1) * tab.hole_spacing_m + tab.hole_diameter_m + 2 * kHoleWall;
}

void validate_holes(double root_span_m, const TabDef& tab) {
  if (tab.hole_count == 0) return;
  const std::string field = "--holes";
  const double r = 0.5 * tab.hole_diameter_m;
  const double wall = kHoleWall;
  if (tab.hole_diameter_m + 2 * wall > tab.length_m)
    throw InputError(field + ": " + mm(tab.hole_diameter_m) + " holes in a " + mm(tab.length_m) +
                     " long tab would cut it in two (expected diameter <= tab length - 2 x 0.6 mm)");
  if (tab.hole_count > 1 && tab.hole_spacing_m < tab.hole_diameter_m + wall)
    throw InputError(field + ": spacing " + mm(tab.hole_spacing_m) + " for " + mm(tab.hole_diameter_m) +
                     " holes would join them and cut the tab in two (expected spacing >= diameter + 0.6 mm)");
  const double row = (tab.hole_count - 1) * tab.hole_spacing_m + 2 * r;
  if (root_span_for_holes_m(tab) > root_span_m)
    throw InputError(field + ": a row of " + std::to_string(tab.hole_count) + " holes spans " + mm(row) +
                     ", more than the tab's height " + mm(root_span_m) + " less 2 x 0.6 mm walls");
}

void parse_holes(const std::string& text, const std::string& field, TabDef& tab) {
  // Split by hand, not by std::regex: its recursive matcher overflows the stack on a long value.
  const auto refuse = [&] {
    throw InputError(field + ": '" + clip_for_message(text) +
                     "' is not a hole pattern (expected COUNTxDIAMETER@SPACING, e.g. 2x2mm@10mm)");
  };
  if (text.size() > 100) refuse();
  const auto trim = [](std::string s) {
    const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  };
  const std::size_t x = text.find('x'), at = text.find('@');
  if (x == std::string::npos || at == std::string::npos || at < x ||
      text.find('@', at + 1) != std::string::npos)
    refuse();
  const std::string digits = trim(text.substr(0, x)), diameter = trim(text.substr(x + 1, at - x - 1)),
                    spacing = trim(text.substr(at + 1));
  if (digits.empty() || diameter.empty() || spacing.empty() ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    refuse();
  const int count = digits.size() > 2 ? 99 : std::stoi(digits);  // "99999999999x..." must not overflow stoi
  if (count < 1 || count > 8)
    throw InputError(field + ": " + digits + " holes is out of range (expected 1 .. 8)");
  tab.hole_count = count;
  tab.hole_diameter_m = parse_quantity(diameter, Dimension::kLength, field + " diameter");
  tab.hole_spacing_m = parse_quantity(spacing, Dimension::kLength, field + " spacing");
  if (!(tab.hole_diameter_m > 0))
    throw InputError(field + ": diameter '" + diameter + "' is not positive (expected > 0)");
  if (tab.hole_spacing_m < 0) throw InputError(field + ": spacing '" + spacing + "' is negative");
}

std::string SolidCheck::failure() const {
  if (!closed) return "not closed";
  if (!manifold) return "not 2-manifold";
  if (!outward) return "not outward oriented";
  if (self_intersecting) return "self-intersecting";
  return "";
}

SolidCheck check_solid(const TriangleMesh& mesh) {
  SolidCheck c;
  Mesh sm;
  c.manifold = to_surface_mesh(mesh, sm);
  if (sm.number_of_faces() == 0) return c;
  std::vector<Mesh::Halfedge_index> pinched;
  PMP::non_manifold_vertices(sm, std::back_inserter(pinched));
  c.manifold = c.manifold && pinched.empty();
  c.closed = CGAL::is_closed(sm);
  if (!c.closed || !c.manifold) return c;
  c.outward = PMP::is_outward_oriented(sm);
  c.self_intersecting = PMP::does_self_intersect(sm);
  c.volume_m3 = PMP::volume(sm);
  return c;
}

FinSolids build_fin_solids(const FinDef& fin, const TabDef& tab) {
  if (!(fin.length_m > 0 && fin.height_m > 0 && fin.thickness_m > 0))
    throw InputError("fin.thickness_mm: " + mm(fin.thickness_m) +
                     " gives no solid (expected a plate > 0 in every size)");
  FinSolids s;
  const double h = fin.thickness_m;
  const double tab_t = tab.enabled ? tab.thickness_m : h;
  const double z0 = 0.5 * (tab_t - h);
  s.blade = box(0.0, fin.length_m, 0.0, fin.height_m, z0, z0 + h);
  s.blade_volume_m3 = fin.length_m * fin.height_m * h;
  require_sound(s.blade, s.blade_volume_m3, "blade");
  if (!tab.enabled) return s;
  if (!(tab.length_m > 0))
    throw InputError("--tab-length: " + mm(tab.length_m) + " is not positive (expected > 0)");
  if (tab.thickness_m < h)
    throw InputError("--tab-thickness: " + mm(tab.thickness_m) + " is thinner than the blade (" + mm(h) +
                     "; expected >= the blade, so the clamp holds it)");
  validate_holes(fin.height_m, tab);
  Mesh solid;
  to_surface_mesh(box(-tab.length_m, 0.0, 0.0, fin.height_m, 0.0, tab_t), solid);
  const double r = 0.5 * tab.hole_diameter_m;
  const double first_y = 0.5 * fin.height_m - 0.5 * (tab.hole_count - 1) * tab.hole_spacing_m;
  for (int i = 0; i < tab.hole_count; ++i) {
    Mesh cutter, result;
    // The cutter pokes out of both faces, so no face of it is coplanar with the tab's.
    to_surface_mesh(
        prism(-0.5 * tab.length_m, first_y + i * tab.hole_spacing_m, r, -0.5 * tab_t, 1.5 * tab_t), cutter);
    if (!PMP::corefine_and_compute_difference(solid, cutter, result))
      throw std::runtime_error("tab: the boolean difference for hole " + std::to_string(i + 1) + " failed");
    solid = std::move(result);
  }
  s.tab = from_surface_mesh(std::move(solid));
  s.tab_volume_m3 = tab.length_m * fin.height_m * tab_t - tab.hole_count * std::numbers::pi * r * r * tab_t;
  require_sound(*s.tab, s.tab_volume_m3, "tab");
  return s;
}

TriangleMesh united_solid(const FinSolids& solids) {
  if (!solids.tab) return solids.blade;
  Mesh blade, tab, united;
  to_surface_mesh(solids.blade, blade);
  to_surface_mesh(*solids.tab, tab);
  if (!PMP::corefine_and_compute_union(blade, tab, united))
    throw std::runtime_error("fin: the boolean union of blade and tab failed");
  TriangleMesh out = from_surface_mesh(std::move(united));
  require_sound(out, solids.blade_volume_m3 + solids.tab_volume_m3, "fin (blade and tab)");
  return out;
}

namespace {

// The blade's cross-section at a chord fraction: y in [y_lo, y_hi], z in [z_lo, z_hi].
struct Station {
  double x, y_lo, y_hi, z_lo, z_hi;
};

Station station_at(const FinDef& fin, double s, double y_mid, double z_mid) {
  const double d = span_at(fin, s), h = thickness_at(fin, s);
  return {s * fin.length_m, y_mid - 0.5 * d, y_mid + 0.5 * d, z_mid - 0.5 * h, z_mid + 0.5 * h};
}

// A closed loft through the stations (x increasing): box()'s topology between each pair, caps at the
// ends. Each side quad is planar: y or z is linear in x along it.
TriangleMesh loft(const std::vector<Station>& stations) {
  TriangleMesh m;
  for (const Station& st : stations)
    for (int i = 0; i < 4; ++i)
      m.vertices.push_back({st.x, i & 1 ? st.y_hi : st.y_lo, i & 2 ? st.z_hi : st.z_lo});
  // box() vertex b = x + 2y + 4z maps to station k + x, corner y + 2z.
  const auto at = [](std::uint32_t k, std::uint32_t b) {
    return 4 * (k + (b & 1)) + ((b >> 1) & 1) + 2 * ((b >> 2) & 1);
  };
  const std::array<std::array<std::uint32_t, 3>, 8> sides = {
      {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3}}};
  const auto n = static_cast<std::uint32_t>(stations.size());
  for (std::uint32_t k = 0; k + 1 < n; ++k)
    for (const auto& t : sides) m.triangles.push_back({at(k, t[0]), at(k, t[1]), at(k, t[2])});
  for (const auto& t : std::array<std::array<std::uint32_t, 3>, 2>{{{0, 4, 6}, {0, 6, 2}}})
    m.triangles.push_back({at(0, t[0]), at(0, t[1]), at(0, t[2])});
  for (const auto& t : std::array<std::array<std::uint32_t, 3>, 2>{{{1, 3, 7}, {1, 7, 5}}})
    m.triangles.push_back({at(n - 2, t[0]), at(n - 2, t[1]), at(n - 2, t[2])});
  return m;
}

// The stations of [a, b]: its ends and every profile point inside.
std::vector<Station> stations_between(const FinDef& fin, double a, double b, double y_mid, double z_mid) {
  std::vector<double> at = {a};
  for (const auto& p : fin.span_profile)
    if (p.chord_fraction > a && p.chord_fraction < b) at.push_back(p.chord_fraction);
  at.push_back(b);
  std::vector<Station> out;
  for (const double s : at) out.push_back(station_at(fin, s, y_mid, z_mid));
  return out;
}

// L x the integral of d h over [a, b]: Simpson's rule, exact on each linear piece of d and h.
double loft_volume(const FinDef& fin, double a, double b) {
  const std::vector<Station> st = stations_between(fin, a, b, 0.0, 0.0);
  double v = 0.0;
  for (std::size_t k = 0; k + 1 < st.size(); ++k) {
    const double s0 = st[k].x / fin.length_m, s1 = st[k + 1].x / fin.length_m, sm = 0.5 * (s0 + s1);
    const auto area = [&](double s) { return span_at(fin, s) * thickness_at(fin, s); };
    v += (st[k + 1].x - st[k].x) * (area(s0) + 4.0 * area(sm) + area(s1)) / 6.0;
  }
  return v;
}

}  // namespace

double max_span(const FinDef& fin) {
  double d = fin.span_profile.empty() ? fin.height_m : 0.0;
  for (const auto& p : fin.span_profile) d = std::max(d, p.span_m);
  return d;
}

GradedSolids build_graded_solids(const FinDef& fin, const TabDef& tab) {
  // The tab over the root span, from the rectangle of the root's span and thickness.
  FinDef root = fin;
  root.height_m = span_at(fin, 0.0);
  root.thickness_m = thickness_at(fin, 0.0);
  root.span_profile.clear();
  root.bands.clear();
  root.tip_thickness_m = 0.0;
  GradedSolids out;
  out.whole = build_fin_solids(root, tab);
  const double tab_t = tab.enabled ? tab.thickness_m : root.thickness_m;
  const double y_mid = 0.5 * root.height_m, z_mid = 0.5 * tab_t;
  out.whole.blade = loft(stations_between(fin, 0.0, 1.0, y_mid, z_mid));
  out.whole.blade_volume_m3 = loft_volume(fin, 0.0, 1.0);
  require_sound(out.whole.blade, out.whole.blade_volume_m3, "blade");
  // Bands, consecutive ones of one material merged.
  std::vector<BandSolid> bands;
  double start = 0.0;
  const std::vector<FinBand> list = fin.bands.empty() ? std::vector<FinBand>{band_at(fin, 0.0)} : fin.bands;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const bool last = i + 1 == list.size();
    if (!last && list[i + 1].material.code == list[i].material.code) continue;
    const double end = last ? 1.0 : list[i].end_fraction;
    BandSolid b{loft(stations_between(fin, start, end, y_mid, z_mid)), loft_volume(fin, start, end),
                list[i].material.code, start, end};
    require_sound(b.mesh, b.volume_m3,
                  "band " + std::to_string(bands.size() + 1) + " (" + b.material_code + ")");
    bands.push_back(std::move(b));
    start = end;
  }
  out.bands = std::move(bands);
  // Everything moved up so the flare's widest span sits on y = 0 .. max span, as a rectangle's does.
  const double y_shift = 0.5 * (max_span(fin) - root.height_m);
  if (y_shift > 0) {
    out.whole.blade = translated(std::move(out.whole.blade), 0.0, y_shift, 0.0);
    if (out.whole.tab) out.whole.tab = translated(std::move(*out.whole.tab), 0.0, y_shift, 0.0);
    for (auto& b : out.bands) b.mesh = translated(std::move(b.mesh), 0.0, y_shift, 0.0);
  }
  return out;
}

TriangleMesh translated(TriangleMesh mesh, double dx, double dy, double dz) {
  for (auto& v : mesh.vertices) {
    v[0] += dx;
    v[1] += dy;
    v[2] += dz;
  }
  return mesh;
}

double mesh_volume(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.vertices[t[0]];
    const auto& b = mesh.vertices[t[1]];
    const auto& c = mesh.vertices[t[2]];
    six_v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
             a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return six_v / 6.0;
}

std::array<double, 6> mesh_bounds(const TriangleMesh& mesh) {
  std::array<double, 6> b{1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
  for (const auto& v : mesh.vertices)
    for (int i = 0; i < 3; ++i) {
      b[i] = std::min(b[i], v[i]);
      b[i + 3] = std::max(b[i + 3], v[i]);
    }
  return b;
}

}  // namespace finforge
