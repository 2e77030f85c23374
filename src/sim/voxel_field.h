// A voxel-graded fin (J-series printers, GrabCAD Voxel Print): the blade is a dither of a rigid resin in a
// soft one, and the rigid resin's volume fraction phi varies along the chord through a few control
// points, so the stiffness is a continuous field rather than bands. The simulator takes it without new
// physics: the material at a chord position is the blend at phi there (band_at), and every integral over
// the chord is cut at the control points (docs/voxel-fins.md).
//
// The blend model: the modulus by McLachlan's general effective-medium equation (percolation of the
// rigid phase at phi_c, exponent t), density and Poisson ratio by volume, the loss factor by volume (an
// estimate). Its uncertainty is large near phi_c: blend_material() gives the nominal value with the range
// over phi_c, t and both resins' modulus ranges.
#pragma once

#include <string>
#include <vector>

#include "sim/fin_material.h"

namespace finforge {

struct FieldPoint {
  double chord_fraction = 0.0;  // 0 (root) .. 1 (trailing edge), strictly increasing along the field
  double rigid_fraction = 0.0;  // phi: the rigid resin's share of the voxels, 0 .. 1
};

struct BlendLaw {
  double percolation_threshold = 0.3116;  // phi_c: site percolation on a simple cubic lattice (voxels)
  double percolation_min = 0.2, percolation_max = 0.45;  // the range the uncertainty spans
  double exponent = 2.0;                                 // t; elastic percolation exponents are 2 .. 3.5
  double exponent_min = 1.7, exponent_max = 3.0;
  // What a tank teaches (fin.percolation_factor, 1 until `trials analyze --coefficients
  // drag+percolation` fits it): a scale on phi_c and on the range it spans, so that voxel fins measured
  // on both sides of the rise place it.
  double percolation_factor = 1.0;
  // -1: every blend at the low end of its range, +1: at the high end, 0: nominal. A planning variant
  // (a trial plan's slowest and fastest print), never read from a file.
  int range_end = 0;
};

struct VoxelField {
  FinMaterial soft, rigid;         // the two base resins, from the database (codes and ranges)
  std::vector<FieldPoint> points;  // 2 .. 64, from chord fraction 0 to 1; phi linear between them
  BlendLaw law;
  bool empty() const { return points.empty(); }
};

// McLachlan's GEM modulus of a blend at rigid fraction phi: soft at 0, rigid at 1, monotone between.
double gem_modulus_pa(double soft_pa, double rigid_pa, double phi, double percolation_threshold,
                      double exponent);

// The blend's material at phi: nominal modulus with its range (modulus_min/max_pa), density, Poisson
// ratio, loss factor; code "" (a voxel blend is not a catalogue grade).
FinMaterial blend_material(const VoxelField& field, double phi);

// phi at a chord fraction (linear between the control points).
double rigid_fraction_at(const VoxelField& field, double chord_fraction);

// The phi whose nominal blend has modulus `modulus_pa` (the blend model inverted: a control point given
// by its modulus). InputError naming `field` unless the modulus lies between the soft and the rigid
// resin's nominal moduli, the blend's from phi 0 to 1.
double rigid_fraction_for_modulus(const VoxelField& field, double modulus_pa, const std::string& field_name);

// InputError naming "fin.voxel_field..." unless the points are 2 .. 64 from 0 to 1, increasing, each
// fraction in [0, 1], and the two resins soft and rigid.
void validate(const VoxelField& field);

}  // namespace finforge
