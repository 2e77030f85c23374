# The simulator: fin design and its file, hydrodynamic forces, the ODE rollout, trajectories, the
# anchored analytic model, and the batch API every layer above uses to simulate many designs.
add_library(finforge_sim fin_material.cpp fin_design.cpp design_fields.cpp voxel_field.cpp fin_geometry.cpp fin_shape.cpp calibration.cpp design_io.cpp hydrodynamics.cpp simulation.cpp chain_constraints.cpp ode_chain_step.cpp trajectory.cpp
            simulation_report.cpp analytic_model.cpp batch.cpp sweep.cpp root_strain.cpp)
find_package(Boost 1.74 REQUIRED)  # Boost.Math: the analytic model's root finder
target_link_libraries(finforge_sim PUBLIC finforge_core PkgConfig::ODE Eigen3::Eigen PRIVATE Boost::headers)
