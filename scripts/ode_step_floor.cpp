// ODE's own cost of the chain step's integration: N + 1 free bodies joined into one island by joints of
// no rows, each given a force and a torque every step, then dWorldStep, as sim/ode_chain_step.h leaves
// them (gyroscopic term off). Nothing of finforge: what a step costs before any constraint is solved.
// Usage: ode_step_floor SEGMENTS STEPS (scripts/ode_step_floor.sh counts its instructions).
#include <ode/ode.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: ode_step_floor SEGMENTS STEPS\n");
    return 2;
  }
  const int segments = std::atoi(argv[1]), steps = std::atoi(argv[2]);
  dInitODE2(0);
  const dWorldID world = dWorldCreate();
  const dThreadingImplementationID threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
  std::vector<dBodyID> bodies;
  for (int i = 0; i <= segments; ++i) {
    const dBodyID b = dBodyCreate(world);
    dMass m;
    dMassSetZero(&m);
    m.mass = 0.01;
    m.I[0] = m.I[5] = m.I[10] = 1e-6;
    dBodySetMass(b, &m);
    dBodySetPosition(b, -0.01 * i, 0, 0);
    dBodySetGyroscopicMode(b, 0);
    if (i > 0) dJointAttach(dJointCreateAMotor(world, nullptr), bodies.back(), b);
    bodies.push_back(b);
  }
  for (int s = 0; s < steps; ++s) {
    for (const dBodyID b : bodies) {
      dBodyAddForce(b, 1e-4, 1e-4, 0);
      dBodyAddTorque(b, 0, 0, 1e-7);
    }
    dWorldStep(world, 0.004);
  }
  std::printf("%.17g\n", dBodyGetPosition(bodies.back())[0]);  // the work is used
  dWorldDestroy(world);
  dThreadingFreeImplementation(threading);
  dCloseODE();
  return 0;
}
