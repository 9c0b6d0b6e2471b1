//! Trajectories, controllers, the closed loop, metrics and scenarios.
