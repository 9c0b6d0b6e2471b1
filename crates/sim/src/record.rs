//! The time series of one closed-loop run, one `Vec` per signal (column-major), sampled at every
//! control instant t_k = k·dt, k = 0..=N.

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
    /// Gains in force at this sample (constant for a plain PID).
    pub kp: Vec<Vec<f64>>,
    pub ki: Vec<Vec<f64>>,
    pub kd: Vec<Vec<f64>>,
    /// Desired end-effector position, world frame, m.
    pub x_des: Vec<f64>,
    pub y_des: Vec<f64>,
    /// Actual end-effector position, world frame, m.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Base centroid and attitude (free-floating base only; empty on a fixed base).
    pub base_x: Vec<f64>,
    pub base_y: Vec<f64>,
    pub base_angle: Vec<f64>,
    /// Samples at which the fuzzy engine found no rule firing for some output (it then used the
    /// output's default); zero for controllers without a fuzzy system.
    pub fuzzy_fallbacks: usize,
    /// Samples at which a scaled fuzzy input was outside its universe (clamped, or evaluated as
    /// given when saturation is off).
    pub fuzzy_saturations: usize,
    /// Samples at which some actuator's command exceeded its torque limit and was clipped.
    pub torque_limited_samples: usize,
    /// The controller's gravity estimate ĝ at each sample, m/s² (adaptive controllers only;
    /// empty otherwise). Written as a last CSV column `g_hat` when present.
    pub g_hat: Vec<f64>,
    /// Plant state [q; q̇] (all generalized coordinates) at the last sample, to continue from.
    pub final_state: Vec<f64>,
    /// Plant integration steps the run took: RK4 steps, or Dormand–Prince steps accepted and
    /// rejected (see [`crate::closed_loop::WorkLimit`]).
    pub plant_steps: u64,
}

impl Record {
    /// Empty record with room for `samples` samples of `joints` joints.
    pub fn with_capacity(joints: usize, samples: usize, free_base: bool) -> Self {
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
            kp: per_joint(),
            ki: per_joint(),
            kd: per_joint(),
            x_des: Vec::with_capacity(samples),
            y_des: Vec::with_capacity(samples),
            x: Vec::with_capacity(samples),
            y: Vec::with_capacity(samples),
            base_x: base(),
            base_y: base(),
            base_angle: base(),
            fuzzy_fallbacks: 0,
            fuzzy_saturations: 0,
            torque_limited_samples: 0,
            g_hat: Vec::new(),
            final_state: Vec::new(),
            plant_steps: 0,
        }
    }

    pub fn joints(&self) -> usize {
        self.q.len()
    }

    pub fn len(&self) -> usize {
        self.t.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    pub fn free_base(&self) -> bool {
        !self.base_x.is_empty()
    }

    /// CSV column names, in order: `t`, per joint j `q{j}_des q{j} e{j} tau{j} kp{j} ki{j} kd{j}`,
    /// `x_des y_des x y`, on a free base `base_x base_y base_angle`, and for an adaptive
    /// controller `g_hat`.
    pub fn columns(&self) -> Vec<String> {
        let mut c = vec!["t".to_string()];
        for j in 1..=self.joints() {
            for name in ["q{}_des", "q{}", "e{}", "tau{}", "kp{}", "ki{}", "kd{}"] {
                c.push(name.replace("{}", &j.to_string()));
            }
        }
        c.extend(["x_des", "y_des", "x", "y"].map(String::from));
        if self.free_base() {
            c.extend(["base_x", "base_y", "base_angle"].map(String::from));
        }
        if !self.g_hat.is_empty() {
            c.push("g_hat".to_string());
        }
        c
    }

    /// Row `k` in the order of [`Record::columns`].
    pub fn row(&self, k: usize, out: &mut Vec<f64>) {
        out.clear();
        out.push(self.t[k]);
        for j in 0..self.joints() {
            for s in [
                &self.q_des,
                &self.q,
                &self.e,
                &self.tau,
                &self.kp,
                &self.ki,
                &self.kd,
            ] {
                out.push(s[j][k]);
            }
        }
        out.extend([self.x_des[k], self.y_des[k], self.x[k], self.y[k]]);
        if self.free_base() {
            out.extend([self.base_x[k], self.base_y[k], self.base_angle[k]]);
        }
        if let Some(g) = self.g_hat.get(k) {
            out.push(*g);
        }
    }
}
