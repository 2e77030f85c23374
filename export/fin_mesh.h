// The printable solids of a fin: the blade and its root tab, built and checked with CGAL.
//
// The fin prints as one continuous plate: its simulation segments are a modelling device only and leave
// no seam in the solid. Coordinates (m): x along the chord from the servo (blade from 0 to L, tab from
// -tab length to 0), y along the span (0 .. d), z through the thickness (the tray is z = 0; the blade is
// centred on the tab's mid-plane so that the clamp holds it symmetrically).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/fin_design.h"

namespace finforge {

// A triangle soup with shared vertices, outward counter-clockwise triangles. No CGAL in headers: it
// compiles slowly, so it stays inside fin_mesh.cpp.
struct TriangleMesh {
  std::vector<std::array<double, 3>> vertices;  // m
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// The root tab that clamps into the servo horn.
struct TabDef {
  bool enabled = true;
  double length_m = 0.010;     // along x, m; > 0 (the horn's clamp depth)
  double thickness_m = 0.003;  // along z, m; >= the blade thickness
  int hole_count = 0;          // mounting holes through the tab, 0 .. 8, in a row along y
  double hole_diameter_m = 0.0;
  double hole_spacing_m = 0.0;  // centre to centre, m
  std::string material_code;    // "" = the printer profile's default (VeroWhitePlus)
};

// "2x2mm@10mm": 2 holes of 2 mm diameter, 10 mm apart. Throws InputError naming `field`.
void parse_holes(const std::string& text, const std::string& field, TabDef& tab);

// An InputError ("--holes: ...") when the tab's holes do not fit a fin root of span `root_span_m`
// with 0.6 mm walls, or cut the tab in two.
void validate_holes(double root_span_m, const TabDef& tab);

// The root span a tab's hole row needs (the row and its two 0.6 mm walls), m; 0 without holes.
double root_span_for_holes_m(const TabDef& tab);

struct SolidCheck {
  bool closed = false;
  bool manifold = false;
  bool outward = false;
  bool self_intersecting = true;
  double volume_m3 = 0.0;
  std::string failure() const;  // "" if every check passed
};

// Closed, 2-manifold, outward-oriented, no self-intersection; and the volume (CGAL PMP).
SolidCheck check_solid(const TriangleMesh& mesh);

struct FinSolids {
  TriangleMesh blade;
  std::optional<TriangleMesh> tab;
  double blade_volume_m3 = 0.0;  // analytic
  double tab_volume_m3 = 0.0;    // analytic, the holes as true cylinders
};

// Builds the blade (L x d x h) and the tab (holes cut by a CGAL boolean difference), then checks each:
// a failed check (or a volume off the analytic one by more than 0.1 %) throws std::runtime_error, so
// that no bad solid is ever written. Bad geometry (holes that cut the tab in two) is an InputError.
FinSolids build_fin_solids(const FinDef& fin, const TabDef& tab);

// The blade and tab as one solid (CGAL boolean union), for formats without bodies (STL); checked.
TriangleMesh united_solid(const FinSolids& solids);

// A shaped, graded fin (docs/shaped-fins.md): the planform extruded through h(s), symmetric about the
// root's mid-span (y = d(0)/2) and the tab's mid-plane, cut into one body per band at the band
// boundaries. Consecutive bands of one material are one body. Neighbouring bodies share their
// boundary face exactly (the same four vertices), and their volumes sum to the blade's.
struct BandSolid {
  TriangleMesh mesh;
  double volume_m3 = 0.0;  // analytic: L x the integral of d h over the band
  std::string material_code;
  double start_fraction = 0.0, end_fraction = 1.0;
};

struct GradedSolids {
  FinSolids whole;               // the whole blade (one loft) and the tab over the root span
  std::vector<BandSolid> bands;  // root to tip
};

// Every body checked like build_fin_solids' (closed, 2-manifold, outward, no self-intersection, volume
// within 0.1 % of the analytic one).
GradedSolids build_graded_solids(const FinDef& fin, const TabDef& tab);

// The span the fin's solid covers, m: the largest span of its profile (the height for a rectangle).
double max_span(const FinDef& fin);

// The mesh moved by (dx, dy, dz), m.
TriangleMesh translated(TriangleMesh mesh, double dx, double dy, double dz);

// Volume from the triangles (divergence theorem), m^3, and the axis-aligned bounds.
double mesh_volume(const TriangleMesh& mesh);
std::array<double, 6> mesh_bounds(const TriangleMesh& mesh);  // min x, y, z, max x, y, z

}  // namespace finforge
