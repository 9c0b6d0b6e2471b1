//! The time series of one closed-loop run, one `Vec` per signal (column-major), sampled at every
//! control instant t_k = k·dt, k = 0..=N.

/// Names of what a controller publishes at every sample besides its torques, for the record
/// and the figures. The closed loop knows no particular controller: it records these by name.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Signals {
    /// One value per joint each, e.g. the gains in force `["kp", "ki", "kd"]`.
    pub per_joint: &'static [&'static str],
    /// One value each, e.g. a gravity estimate `["g_hat"]`.
    pub scalar: &'static [&'static str],
}

/// Every signal a run records. Per-joint signals are indexed `[joint][sample]`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Record {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Desired joint angles q_d, rad.
    pub q_des: Vec<Vec<f64>>,
    /// Measured joint angles q, rad.
    pub q: Vec<Vec<f64>>,
    /// Joint errors e = q_d − q, rad.
    pub e: Vec<Vec<f64>>,
    /// Joint torques applied from this sample to the next (zero-order hold), N·m.
    pub tau: Vec<Vec<f64>>,
    /// What the controller published per joint at each sample (see
    /// [`Signals`]), e.g. the gains in force `kp`, `ki`, `kd`.
    pub joint_signals: Vec<JointSignal>,
    /// Desired end-effector position, world frame, m.
    pub x_des: Vec<f64>,
    /// Desired end-effector y, world frame, m.
    pub y_des: Vec<f64>,
    /// Actual end-effector position, world frame, m.
    pub x: Vec<f64>,
    /// Actual end-effector y, world frame, m.
    pub y: Vec<f64>,
    /// A spatial tree's third coordinate of the desired and actual end effector, m (empty for
    /// the planar arm).
    pub z_des: Vec<f64>,
    /// Actual end-effector z, m (empty for the planar arm).
    pub z: Vec<f64>,
    /// Base centroid and attitude (free-floating base only; empty on a fixed base). A spatial
    /// tree records the root link's origin `base_x base_y base_z` and its attitude as a unit
    /// quaternion `[qx qy qz qw]` in `base_quat` (`base_angle` stays empty).
    pub base_x: Vec<f64>,
    /// Base y, world frame, m.
    pub base_y: Vec<f64>,
    /// Planar base attitude θ0, rad, counter-clockwise.
    pub base_angle: Vec<f64>,
    /// A tree's base z, m.
    pub base_z: Vec<f64>,
    /// A tree's base attitude, unit quaternion `[qx qy qz qw]` (world from base).
    pub base_quat: Vec<[f64; 4]>,
    /// Samples at which some actuator's command exceeded its torque limit and was clipped.
    pub torque_limited_samples: usize,
    /// What the controller published once per sample, e.g. an adaptive controller's gravity
    /// estimate `g_hat`. Written as the last CSV columns.
    pub signals: Vec<Signal>,
    /// What the controller counted over the run, e.g. samples at which its fuzzy system fired
    /// no rule (`fuzzy_fallbacks`).
    pub counters: Vec<(&'static str, usize)>,
    /// Plant state `[q; v]` (every configuration and velocity coordinate, in the engine's
    /// conventions) at the last sample, to continue from.
    pub final_state: Vec<f64>,
    /// Plant integration steps the run took: RK4 steps, or Dormand–Prince steps accepted and
    /// rejected (see [`crate::closed_loop::WorkLimit`]).
    pub plant_steps: u64,
}

/// A per-joint signal: `values[joint][sample]`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSignal {
    /// Its name (a CSV column stem: `kp` gives `kp1`, `kp2`, …).
    pub name: &'static str,
    /// `values[joint][sample]`.
    pub values: Vec<Vec<f64>>,
}

/// A signal with one value per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Its name (the CSV column).
    pub name: &'static str,
    /// One value per sample.
    pub values: Vec<f64>,
}

impl Record {
    /// Empty record with room for `samples` samples of `joints` joints and the controller's
    /// signals.
    pub fn with_capacity(joints: usize, samples: usize, free_base: bool, signals: Signals) -> Self {
        let per_joint = || {
            (0..joints)
                .map(|_| Vec::with_capacity(samples))
                .collect::<Vec<_>>()
        };
        let base = || {
            if free_base {
                Vec::with_capacity(samples)
            } else {
                Vec::new()
            }
        };
        Record {
            t: Vec::with_capacity(samples),
            q_des: per_joint(),
            q: per_joint(),
            e: per_joint(),
            tau: per_joint(),
            joint_signals: signals
                .per_joint
                .iter()
                .map(|&name| JointSignal {
                    name,
                    values: per_joint(),
                })
                .collect(),
            x_des: Vec::with_capacity(samples),
            y_des: Vec::with_capacity(samples),
            x: Vec::with_capacity(samples),
            y: Vec::with_capacity(samples),
            z_des: Vec::new(),
            z: Vec::new(),
            base_x: base(),
            base_y: base(),
            base_angle: base(),
            base_z: Vec::new(),
            base_quat: Vec::new(),
            torque_limited_samples: 0,
            signals: signals
                .scalar
                .iter()
                .map(|&name| Signal {
                    name,
                    values: Vec::with_capacity(samples),
                })
                .collect(),
            counters: Vec::new(),
            final_state: Vec::new(),
            plant_steps: 0,
        }
    }

    /// Joints recorded.
    pub fn joints(&self) -> usize {
        self.q.len()
    }

    /// Samples recorded.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether no sample is recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Whether the base pose is recorded (a free base, or a release into orbit).
    pub fn free_base(&self) -> bool {
        !self.base_x.is_empty()
    }

    /// Prepare a record of a spatial tree: room for z and, on a free base, the base's z and
    /// quaternion; the planar base angle is not recorded.
    pub fn make_spatial(&mut self, free_base: bool) {
        let samples = self.t.capacity();
        self.z_des = Vec::with_capacity(samples);
        self.z = Vec::with_capacity(samples);
        if free_base {
            self.base_z = Vec::with_capacity(samples);
            self.base_quat = Vec::with_capacity(samples);
            self.base_angle = Vec::new();
        }
    }

    /// A run of a spatial tree (end effector in 3D).
    pub fn spatial(&self) -> bool {
        !self.z.is_empty()
    }

    /// The per-joint signal the controller published under `name` (`[joint][sample]`).
    pub fn joint_signal(&self, name: &str) -> Option<&[Vec<f64>]> {
        self.joint_signals
            .iter()
            .find(|s| s.name == name)
            .map(|s| &s.values[..])
    }

    /// The signal the controller published under `name`.
    pub fn signal(&self, name: &str) -> Option<&[f64]> {
        self.signals
            .iter()
            .find(|s| s.name == name)
            .map(|s| &s.values[..])
    }

    /// The same record with the end-effector signals (desired and actual) in the task frame:
    /// origin at `anchor` (joint 1's starting position), axes turned by `angle` (the base's
    /// starting attitude).
    pub fn in_task_frame(&self, anchor: nalgebra::Vector2<f64>, angle: f64) -> Record {
        let (s, c) = (-angle).sin_cos();
        let map = |x: &[f64], y: &[f64]| -> (Vec<f64>, Vec<f64>) {
            x.iter()
                .zip(y)
                .map(|(&x, &y)| {
                    let (dx, dy) = (x - anchor.x, y - anchor.y);
                    (c * dx - s * dy, s * dx + c * dy)
                })
                .unzip()
        };
        let mut out = self.clone();
        (out.x, out.y) = map(&self.x, &self.y);
        (out.x_des, out.y_des) = map(&self.x_des, &self.y_des);
        out
    }

    /// The count the controller kept under `name`, 0 if it keeps none.
    pub fn counter(&self, name: &str) -> usize {
        self.counters
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(0, |(_, c)| *c)
    }

    /// CSV column names, in order: `t`; per joint j `q{j}_des q{j} e{j} tau{j}` and the
    /// controller's per-joint signals (`kp{j} ki{j} kd{j}` for the PIDs); `x_des y_des x y`; on
    /// a free base `base_x base_y base_angle`; the controller's other signals (`g_hat`). A
    /// spatial tree writes `x_des y_des z_des x y z` and, on a free base,
    /// `base_x base_y base_z base_qx base_qy base_qz base_qw` instead.
    pub fn columns(&self) -> Vec<String> {
        let mut c = vec!["t".to_string()];
        for j in 1..=self.joints() {
            for name in ["q{}_des", "q{}", "e{}", "tau{}"] {
                c.push(name.replace("{}", &j.to_string()));
            }
            c.extend(self.joint_signals.iter().map(|s| format!("{}{j}", s.name)));
        }
        if self.spatial() {
            c.extend(["x_des", "y_des", "z_des", "x", "y", "z"].map(String::from));
            if self.free_base() {
                let base = [
                    "base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz",
                ];
                c.extend(base.map(String::from));
                c.push("base_qw".into());
            }
        } else {
            c.extend(["x_des", "y_des", "x", "y"].map(String::from));
            if self.free_base() {
                c.extend(["base_x", "base_y", "base_angle"].map(String::from));
            }
        }
        c.extend(self.signals.iter().map(|s| s.name.to_string()));
        c
    }

    /// Row `k` in the order of [`Record::columns`].
    pub fn row(&self, k: usize, out: &mut Vec<f64>) {
        out.clear();
        out.push(self.t[k]);
        for j in 0..self.joints() {
            for s in [&self.q_des, &self.q, &self.e, &self.tau] {
                out.push(s[j][k]);
            }
            out.extend(self.joint_signals.iter().map(|s| s.values[j][k]));
        }
        if self.spatial() {
            out.extend([self.x_des[k], self.y_des[k], self.z_des[k]]);
            out.extend([self.x[k], self.y[k], self.z[k]]);
            if self.free_base() {
                out.extend([self.base_x[k], self.base_y[k], self.base_z[k]]);
                out.extend(self.base_quat[k]);
            }
        } else {
            out.extend([self.x_des[k], self.y_des[k], self.x[k], self.y[k]]);
            if self.free_base() {
                out.extend([self.base_x[k], self.base_y[k], self.base_angle[k]]);
            }
        }
        out.extend(self.signals.iter().map(|s| s.values[k]));
    }
}
