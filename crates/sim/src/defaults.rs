//! The defaults of the controllers, which are the paper's numbers, named once: the controller
//! gains of section 4, the fuzzy scalings and the gravity of the ground model.
//! (Table 4's arm is `spacearm_planar::Arm::paper_table4`; eq. (9)'s circle is the default
//! `[trajectory]`.)

/// Initial PID gains kp⁰, ki⁰, kd⁰ (section 4), the same for both joints.
pub const KP0: f64 = 250.0;
/// ki⁰, see [`KP0`].
pub const KI0: f64 = 1.0;
/// kd⁰, see [`KP0`].
pub const KD0: f64 = 50.0;

/// Input scalings ("blurring factors") of e and ec: the fuzzy input is ke·e.
pub const KE: f64 = 10.0;
/// The scaling of ec = ė: the fuzzy input is kec·ė.
pub const KEC: f64 = 1.0;

/// Output scalings of eq. (8): kp = kp⁰ + k1·ΔKp, ki = ki⁰ + k2·ΔKi, kd = kd⁰ + k3·ΔKd.
pub const K1: f64 = 0.1;
/// k2 of eq. (8), see [`K1`].
pub const K2: f64 = 20.0;
/// k3 of eq. (8), see [`K1`].
pub const K3: f64 = 1.0;

/// The gravity the paper's PID compensates, m/s².
pub const G: f64 = 9.8;
