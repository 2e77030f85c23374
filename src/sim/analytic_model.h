// The paper's "mathematical model" for comparison with the simulator (its Figure 4): the body is held
// fixed (anchored) in a stream of speed U and the fin's segments are massless, carrying only the
// water's added mass. The same Lighthill/Wang forces and joint springs as the simulator, integrated on
// their own (no ODE): the passive joint angles follow
//   (S^T A S) q'' = S^T (B - A 1 theta0'') - K q - C q'
// with A, B the added-mass matrix and velocity terms in segment-angle space and S the map from joint
// to segment angles; springs and dampers are taken implicitly. The mean thrust T(U) over the last
// cycle of a periodic state is balanced against the body's drag 1/2 rho C_D S U^2 for the predicted speed.
#pragma once

#include "sim/fin_design.h"

namespace finforge {

struct AnalyticPrediction {
  double speed_m_s = 0;          // where mean thrust equals body drag (0 when no thrust at rest)
  double thrust_at_rest_n = 0;   // mean thrust with the body held in still water
  double thrust_at_speed_n = 0;  // mean thrust at the predicted speed
  // False where no balance can be read: the chain runs away (a soft fin folding past a right angle at
  // its joints) at every stream speed slower than the balance would be, or it balances above 2 m/s.
  bool valid = true;
};

AnalyticPrediction predict_anchored(const FinDesign& design);

// The model's step: steps a cycle at the fine step (the coarse one takes half as many). Its mean thrust
// is 2 T(dt) - T(2 dt), second order in dt, over a periodic state: cycles run until one cycle's mean
// moves less than 1e-8 (relative) from the last. Each thrust a root search asks for starts from the
// last one's periodic state.
inline constexpr int kAnchoredStepsPerCycle = 400;

// Mean thrust (N, + forward) of the anchored fin in a stream of speed U (m/s), from rest.
double anchored_mean_thrust(const FinDesign& design, double stream_speed_m_s,
                            int steps_per_cycle = kAnchoredStepsPerCycle);

}  // namespace finforge
