//! Planar serial chains on a fixed or free-floating base: dynamics, kinematics, integrators.
