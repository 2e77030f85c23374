// The clamp's bending strain: eps = theta h / (2 l_segment) from the root joint's largest angle.
#include "sim/root_strain.h"

#include <gtest/gtest.h>

#include <cmath>

namespace finforge {
namespace {

FinDesign fin(double modulus_pa, double thickness_m, int segments) {
  FinDesign d;
  d.fin.material.youngs_modulus_pa = modulus_pa;
  d.fin.thickness_m = thickness_m;
  d.fin.segments = segments;
  d.simulation.duration_s = 4.0;
  return d;
}

TEST(RootStrain, IsTheRootJointsAngleOverOneSegmentAtThePlatesSurface) {
  const FinDesign d = fin(13e6, 1e-3, 3);
  const RootStrain r = peak_root_strain(d);
  EXPECT_GT(r.peak_joint_angle_rad, 0.01);
  EXPECT_LT(r.peak_joint_angle_rad, 1.5);
  EXPECT_DOUBLE_EQ(r.segment_length_m, d.fin.length_m / 3);
  EXPECT_DOUBLE_EQ(r.strain, r.peak_joint_angle_rad * 1e-3 / (2 * d.fin.length_m / 3));
}

TEST(RootStrain, AStifferRootBendsLessAndARigidFinNotAtAll) {
  // Ten times the modulus at the same thickness: a smaller bend at the clamp (K = E d h^3 / 12 l).
  const RootStrain soft = peak_root_strain(fin(5e6, 1e-3, 3));
  const RootStrain stiff = peak_root_strain(fin(50e6, 1e-3, 3));
  EXPECT_LT(stiff.peak_joint_angle_rad, 0.8 * soft.peak_joint_angle_rad);
  EXPECT_LT(stiff.strain, soft.strain);
  // One segment: no passive joint, nothing bends.
  EXPECT_EQ(peak_root_strain(fin(13e6, 1e-3, 1)).strain, 0.0);
}

}  // namespace
}  // namespace finforge
