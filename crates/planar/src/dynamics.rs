//! Lagrangian dynamics of a planar chain: M(q), h(q, q̇) = C(q, q̇)q̇ + G(q), G(q), C(q, q̇),
//! forward dynamics, energy, momentum. Every matrix and vector is written into [`Data`] and
//! returned by reference (Pinocchio's `data.M`, `data.C`, ...): nothing here allocates.
//!
//! Every body rotates about its inboard pivot `p_j`; angular coordinate j turns body j and
//! everything outboard of it. The recursions (positions and velocities outward, suffix sums
//! and Newton–Euler inward) live once in `recursion.rs`; this file runs them over the buffers
//! of [`Data`]. The Coriolis matrix is `C = Σ_k m_k J_kᵀ J̇_k`, so that `Ṁ = C + Cᵀ` and
//! `Ṁ − 2C = Cᵀ − C` is skew-symmetric (in the plane the angular Jacobians are constant, so
//! inertia adds nothing to C).
//!
//! Forward dynamics takes one of two paths, both allocation-free: up to 8 bodies (a free base
//! with 7 links) M is assembled on the stack and factorised (`fast.rs`, O(n³) with n small and
//! every loop unrolled); longer chains go through the articulated-body algorithm (`aba.rs`,
//! O(n)).

use nalgebra::{DMatrix, DVector, Vector2};

use crate::chain::Model;
use crate::data::{Data, V2};
use crate::error::ModelError;
use crate::recursion::{self, Sink, cross, dot};

/// The mass matrix, column-major nq × nq, written symmetrically.
struct Dense<'a> {
    m: &'a mut [f64],
    nq: usize,
    t: usize,
}

impl Sink for Dense<'_> {
    const MASS: bool = true;
    const FORCE: bool = false;
    #[inline(always)]
    fn angular(&mut self, i: usize, j: usize, value: f64) {
        let (ci, cj, nq) = (self.t + i, self.t + j, self.nq);
        self.m[cj * nq + ci] = value;
        self.m[ci * nq + cj] = value;
    }
    #[inline(always)]
    fn coupling(&mut self, j: usize, value: V2) {
        if self.t == 2 {
            let (cj, nq) = (self.t + j, self.nq);
            self.m[cj * nq] = value[0];
            self.m[cj] = value[0];
            self.m[cj * nq + 1] = value[1];
            self.m[nq + cj] = value[1];
        }
    }
}

/// A generalized force, nq values.
struct Forces<'a> {
    out: &'a mut [f64],
    t: usize,
}

impl Sink for Forces<'_> {
    const MASS: bool = false;
    const FORCE: bool = true;
    #[inline(always)]
    fn force(&mut self, j: usize, value: f64) {
        self.out[self.t + j] = value;
    }
}

impl Model {
    /// Positions of pivots, centroids and the tip for `q`; also angular velocities, velocities and
    /// velocity-product accelerations when `qd` is given.
    pub(crate) fn pass(&self, d: &mut Data, q: &[f64], qd: Option<&[f64]>) {
        let t = self.trans_dofs();
        d.root = if t == 2 { [q[0], q[1]] } else { [0.0, 0.0] };
        let rates = qd.map(|v| (&v[t..], if t == 2 { [v[0], v[1]] } else { [0.0, 0.0] }));
        let moving = rates.is_some();
        d.tip = recursion::outward(&self.bodies, &q[t..], rates, |j, frame| {
            d.pivot[j] = frame.pivot;
            d.com[j] = frame.com;
            if moving {
                d.omega[j] = frame.omega;
                d.pivot_vel[j] = frame.pivot_vel;
                d.com_vel[j] = frame.com_vel;
                d.com_acc[j] = frame.com_acc;
            }
        });
    }

    /// Fill `d.mass_matrix` from the positions of the last pass.
    pub(crate) fn fill_mass_matrix(&self, d: &mut Data) {
        let (t, nq) = (self.trans_dofs(), d.nq);
        let m = d.mass_matrix.as_mut_slice();
        let mut dense = Dense { m: &mut *m, nq, t };
        let totals = recursion::inward(&self.bodies, &d.pivot, &d.com, None, 0.0, &mut dense);
        if t == 2 {
            m[0] = totals.mass;
            m[nq + 1] = totals.mass;
            m[1] = 0.0;
            m[nq] = 0.0;
        }
    }

    /// Generalized force of the body forces `m_k (a_k + g ŷ)` of the last pass into `out`. With
    /// `velocity` false the accelerations are ignored, giving G(q).
    fn generalized_force(&self, d: &Data, g: f64, velocity: bool, out: &mut [f64]) {
        let t = self.trans_dofs();
        let acc = velocity.then_some(&d.com_acc[..]);
        let mut forces = Forces { out: &mut *out, t };
        let totals = recursion::inward(&self.bodies, &d.pivot, &d.com, acc, g, &mut forces);
        if t == 2 {
            out[..2].copy_from_slice(&totals.force);
        }
    }

    /// Check the lengths and finiteness of q and q̇.
    fn check_state(&self, q: &[f64], qd: Option<&[f64]>) -> Result<(), ModelError> {
        self.check_len("q", q, self.nq())?;
        if let Some(qd) = qd {
            self.check_len("qd", qd, self.nq())?;
        }
        Ok(())
    }

    /// Mass matrix M(q), symmetric positive definite, into `d.mass_matrix` (nq × nq; kg·m² on
    /// the angles, kg on the base translation, kg·m between them).
    ///
    /// # Errors
    ///
    /// `q` of the wrong length or not finite.
    pub fn mass_matrix<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d DMatrix<f64>, ModelError> {
        self.check_state(q, None)?;
        self.pass(d, q, None);
        self.fill_mass_matrix(d);
        Ok(&d.mass_matrix)
    }

    /// Bias h(q, q̇) = C(q, q̇)q̇ + G(q), into `d.bias`: the generalized force (N·m on angles,
    /// N on the base translation) the actuators must supply to keep q̈ = 0.
    ///
    /// # Errors
    ///
    /// `q` or `qd` of the wrong length or not finite.
    pub fn bias<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        qd: &[f64],
    ) -> Result<&'d DVector<f64>, ModelError> {
        self.check_state(q, Some(qd))?;
        self.pass(d, q, Some(qd));
        let mut h = std::mem::take(&mut d.bias);
        self.generalized_force(d, self.gravity(), true, h.as_mut_slice());
        d.bias = h;
        Ok(&d.bias)
    }

    /// Gravity vector G(q) = ∂V/∂q (zero on a free-floating base), into `d.gravity`.
    ///
    /// # Errors
    ///
    /// `q` of the wrong length or not finite.
    pub fn gravity_vector<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d DVector<f64>, ModelError> {
        self.gravity_vector_for(d, q, self.gravity())
    }

    /// Gravity vector of this chain as if it stood on the ground under `g` — what a controller
    /// with a ground model computes, whatever the plant's actual environment — into
    /// `d.gravity`. `g` (m/s², along −y) is not checked against [`crate::MAX_GRAVITY`].
    ///
    /// # Errors
    ///
    /// `q` of the wrong length or not finite.
    pub fn gravity_vector_for<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        g: f64,
    ) -> Result<&'d DVector<f64>, ModelError> {
        self.check_state(q, None)?;
        self.pass(d, q, None);
        let mut out = std::mem::take(&mut d.gravity);
        self.generalized_force(d, g, false, out.as_mut_slice());
        d.gravity = out;
        Ok(&d.gravity)
    }

    /// [`Model::gravity_vector_for`] into a caller's buffer of nq values: the form a
    /// controller's gravity compensation calls every sample.
    ///
    /// # Errors
    ///
    /// `q` of the wrong length or not finite; `out` not nq long (`"gravity output"`).
    pub fn gravity_into(
        &self,
        d: &mut Data,
        q: &[f64],
        g: f64,
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        self.check_state(q, None)?;
        if out.len() != self.nq() {
            return Err(ModelError::Dimension {
                what: "gravity output",
                expected: self.nq(),
                got: out.len(),
            });
        }
        self.pass(d, q, None);
        self.generalized_force(d, g, false, out);
        Ok(())
    }

    /// Coriolis matrix C(q, q̇) with C q̇ + G = h and Ṁ − 2C skew-symmetric, into
    /// `d.coriolis_matrix` (nq × nq).
    ///
    /// # Errors
    ///
    /// `q` or `qd` of the wrong length or not finite.
    pub fn coriolis_matrix<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        qd: &[f64],
    ) -> Result<&'d DMatrix<f64>, ModelError> {
        self.check_state(q, Some(qd))?;
        self.pass(d, q, Some(qd));
        let t = self.trans_dofs();
        let nb = self.bodies.len();
        let c = &mut d.coriolis_matrix;
        c.fill(0.0);
        for j in 0..nb {
            // Column of angular coordinate j: Σ_{k≥j} m_k J_kᵀ (ẑ × (ċ_k − ṗ_j)).
            for k in j..nb {
                let m = self.bodies[k].mass;
                let w = [
                    d.com_vel[k][0] - d.pivot_vel[j][0],
                    d.com_vel[k][1] - d.pivot_vel[j][1],
                ];
                if t == 2 {
                    c[(0, t + j)] += -m * w[1];
                    c[(1, t + j)] += m * w[0];
                }
                for i in 0..=k {
                    let r = [d.com[k][0] - d.pivot[i][0], d.com[k][1] - d.pivot[i][1]];
                    c[(t + i, t + j)] += m * dot(r, w);
                }
            }
        }
        Ok(&d.coriolis_matrix)
    }

    /// Inverse dynamics τ = M(q) a + h(q, q̇) (nq values: on a free base the first three are the
    /// force and torque on the base, zero when `a` is an acceleration the free arm can have
    /// unforced), into `d.tau`. `a` is a generalized acceleration of nq values. Also leaves M
    /// in `d.mass_matrix` and h in `d.bias`.
    ///
    /// # Errors
    ///
    /// `q`, `qd` or `a` of the wrong length or not finite.
    pub fn inverse_dynamics<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        qd: &[f64],
        a: &[f64],
    ) -> Result<&'d DVector<f64>, ModelError> {
        self.check_len("a", a, self.nq())?;
        self.bias(d, q, qd)?;
        let mut tau = std::mem::take(&mut d.tau);
        tau.copy_from(&d.bias);
        self.mass_matrix(d, q)?;
        for (i, t) in tau.iter_mut().enumerate() {
            *t += (0..a.len())
                .map(|j| d.mass_matrix[(i, j)] * a[j])
                .sum::<f64>();
        }
        d.tau = tau;
        Ok(&d.tau)
    }

    /// Forward dynamics q̈ = M⁻¹(τ − h); `tau` holds one torque per joint (N·m; the base of a
    /// free arm is unforced). Returns the nq generalized accelerations (rad/s², and m/s² for
    /// the base translation). Allocation-free: the result lives in `d.qdd`.
    ///
    /// # Errors
    ///
    /// `q`, `qd` (nq) or `tau` (n) of the wrong length or not finite;
    /// [`ModelError::NotPositiveDefinite`] if M cannot be factorised.
    pub fn forward_dynamics<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<&'d [f64], ModelError> {
        self.check_state(q, Some(qd))?;
        self.check_len("tau", tau, self.n_joints())?;
        self.forward_dynamics_unchecked(d, q, qd, tau)
    }

    /// [`Model::forward_dynamics`] without the argument checks, for integrators that already
    /// know the sizes. A non-finite joint angle surfaces as a factorisation error
    /// ([`ModelError::NotPositiveDefinite`]), but a non-finite rate, torque or base position
    /// (x0, y0) does not enter M and comes out as non-finite accelerations in an `Ok`: the
    /// caller checks the result. Arguments of the wrong length may panic.
    pub fn forward_dynamics_unchecked<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<&'d [f64], ModelError> {
        macro_rules! fixed {
            ($($n:literal)*) => {
                match self.bodies.len() {
                    $($n => {
                        crate::fast::forward_dynamics::<$n>(self, q, qd, tau, d.qdd.as_mut_slice())?;
                        return Ok(d.qdd.as_slice());
                    })*
                    _ => {}
                }
            };
        }
        fixed!(1 2 3 4 5 6 7 8);
        self.forward_dynamics_articulated(d, q, qd, tau)
    }

    /// Forward dynamics by the articulated-body algorithm, O(n) at any chain length.
    pub(crate) fn forward_dynamics_articulated<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<&'d [f64], ModelError> {
        self.pass(d, q, Some(qd));
        crate::aba::forward_dynamics(self, d, &qd[self.trans_dofs()..], tau)?;
        Ok(d.qdd.as_slice())
    }

    /// Kinetic energy ½ Σ (m |v_c|² + I ω²), J, computed from body velocities (not from M).
    ///
    /// # Errors
    ///
    /// `q` or `qd` of the wrong length or not finite.
    pub fn kinetic_energy(&self, d: &mut Data, q: &[f64], qd: &[f64]) -> Result<f64, ModelError> {
        self.check_state(q, Some(qd))?;
        self.pass(d, q, Some(qd));
        Ok(self
            .bodies
            .iter()
            .enumerate()
            .map(|(k, b)| {
                0.5 * (b.mass * dot(d.com_vel[k], d.com_vel[k])
                    + b.inertia * d.omega[k] * d.omega[k])
            })
            .sum())
    }

    /// Potential energy Σ m g y_c, J, zero at y = 0 (joint 1's height on a fixed mount; zero
    /// everywhere in orbit).
    ///
    /// # Errors
    ///
    /// `q` of the wrong length or not finite.
    pub fn potential_energy(&self, d: &mut Data, q: &[f64]) -> Result<f64, ModelError> {
        self.check_state(q, None)?;
        self.pass(d, q, None);
        let g = self.gravity();
        Ok(self
            .bodies
            .iter()
            .enumerate()
            .map(|(k, b)| b.mass * g * (d.root[1] + d.com[k][1]))
            .sum())
    }

    /// Centre of mass of every moving body (the base included on a free mount), world frame, m.
    ///
    /// # Errors
    ///
    /// `q` of the wrong length or not finite.
    pub fn center_of_mass(&self, d: &mut Data, q: &[f64]) -> Result<Vector2<f64>, ModelError> {
        self.check_state(q, None)?;
        self.pass(d, q, None);
        let mut s = [0.0, 0.0];
        for (k, b) in self.bodies.iter().enumerate() {
            s[0] += b.mass * d.com[k][0];
            s[1] += b.mass * d.com[k][1];
        }
        let mt = self.total_mass();
        Ok(Vector2::new(d.root[0] + s[0] / mt, d.root[1] + s[1] / mt))
    }

    /// Linear momentum Σ m v_c of every moving body, kg·m/s (conserved on a free base).
    ///
    /// # Errors
    ///
    /// `q` or `qd` of the wrong length or not finite.
    pub fn linear_momentum(
        &self,
        d: &mut Data,
        q: &[f64],
        qd: &[f64],
    ) -> Result<Vector2<f64>, ModelError> {
        self.check_state(q, Some(qd))?;
        self.pass(d, q, Some(qd));
        let mut p = Vector2::zeros();
        for (k, b) in self.bodies.iter().enumerate() {
            p += b.mass * Vector2::from(d.com_vel[k]);
        }
        Ok(p)
    }

    /// Angular momentum about the world origin, Σ (m c × v_c + I ω), kg·m²/s (conserved on a
    /// free base).
    ///
    /// # Errors
    ///
    /// `q` or `qd` of the wrong length or not finite.
    pub fn angular_momentum(&self, d: &mut Data, q: &[f64], qd: &[f64]) -> Result<f64, ModelError> {
        self.check_state(q, Some(qd))?;
        self.pass(d, q, Some(qd));
        Ok(self
            .bodies
            .iter()
            .enumerate()
            .map(|(k, b)| {
                let c = [d.root[0] + d.com[k][0], d.root[1] + d.com[k][1]];
                b.mass * cross(c, d.com_vel[k]) + b.inertia * d.omega[k]
            })
            .sum())
    }
}
