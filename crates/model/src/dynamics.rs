//! Lagrangian dynamics of a planar chain: M(q), h(q, q̇) = C(q, q̇)q̇ + G(q), forward dynamics,
//! energy, momentum.
//!
//! Every body rotates about its inboard pivot `p_j`; angular coordinate j turns body j and
//! everything outboard of it. For a point `c` outboard of pivot `p` the Jacobian column is
//! `ẑ × (c − p)`, which gives the closed forms used below:
//!
//! - `M[θi, θj] = Σ_{k ≥ max(i,j)} m_k (c_k − p_i)·(c_k − p_j) + I_k`, evaluated with suffix sums;
//! - `h = Σ_k J_kᵀ m_k (a_k + g ŷ)` with `a_k` the velocity-product acceleration of centroid k
//!   (a recursive Newton–Euler pass with q̈ = 0);
//! - `C = Σ_k m_k J_kᵀ J̇_k`, so that `Ṁ = C + Cᵀ` and `Ṁ − 2C = Cᵀ − C` is skew-symmetric
//!   (in the plane the angular Jacobians are constant, so inertia adds nothing to C).
//!
//! Positions are taken relative to the root (world origin, or the base centroid) so that a base
//! that drifts far away costs no precision.

use nalgebra::{DMatrix, DVector, Dyn, Matrix, RawStorage, Vector2};

use crate::chain::Model;
use crate::data::{Data, V2};
use crate::error::ModelError;

#[inline(always)]
fn cross(a: V2, b: V2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[inline(always)]
fn dot(a: V2, b: V2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

impl Model {
    /// Positions of pivots, centroids and the tip for `q`; also angular velocities, velocities and
    /// velocity-product accelerations when `qd` is given.
    pub(crate) fn pass(&self, d: &mut Data, q: &[f64], qd: Option<&[f64]>) {
        let t = self.trans_dofs();
        d.root = if t == 2 { [q[0], q[1]] } else { [0.0, 0.0] };
        let mut phi = 0.0;
        let mut omega = 0.0;
        let mut p = [0.0, 0.0];
        let mut acc = [0.0, 0.0];
        let mut vel = match (t, qd) {
            (2, Some(v)) => [v[0], v[1]],
            _ => [0.0, 0.0],
        };
        for (j, body) in self.bodies.iter().enumerate() {
            phi += q[t + j];
            let (s, c) = phi.sin_cos();
            let u = [-s, c];
            d.axis[j] = u;
            d.pivot[j] = p;
            d.com[j] = [p[0] + body.to_com * u[0], p[1] + body.to_com * u[1]];
            if let Some(qd) = qd {
                omega += qd[t + j];
                d.omega[j] = omega;
                // du/dt = ω ẑ×u = ω (−cos φ, −sin φ); d²u/dt² ⊃ −ω² u.
                let du = [-c * omega, -s * omega];
                let w2 = omega * omega;
                d.pivot_vel[j] = vel;
                d.com_vel[j] = [vel[0] + body.to_com * du[0], vel[1] + body.to_com * du[1]];
                d.com_acc[j] = [
                    acc[0] - body.to_com * w2 * u[0],
                    acc[1] - body.to_com * w2 * u[1],
                ];
                vel = [vel[0] + body.to_next * du[0], vel[1] + body.to_next * du[1]];
                acc = [
                    acc[0] - body.to_next * w2 * u[0],
                    acc[1] - body.to_next * w2 * u[1],
                ];
            }
            p = [p[0] + body.to_next * u[0], p[1] + body.to_next * u[1]];
        }
        d.tip = p;
    }

    /// Fill `d.mass_matrix` from the positions of the last pass.
    pub(crate) fn fill_mass_matrix(&self, d: &mut Data) {
        let t = self.trans_dofs();
        let nq = d.nq;
        // Column-major storage: entry (r, c) at c·nq + r. Written symmetrically.
        let m = d.mass_matrix.as_mut_slice();
        let (mut s0, mut s1, mut s2) = (0.0, [0.0, 0.0], 0.0);
        for j in (0..self.bodies.len()).rev() {
            let b = &self.bodies[j];
            let c = d.com[j];
            s0 += b.mass;
            s1 = [s1[0] + b.mass * c[0], s1[1] + b.mass * c[1]];
            s2 += b.mass * dot(c, c) + b.inertia;
            let pj = d.pivot[j];
            let cj = t + j;
            for (i, &pi) in d.pivot[..=j].iter().enumerate() {
                let v = s2 - dot([pi[0] + pj[0], pi[1] + pj[1]], s1) + dot(pi, pj) * s0;
                let ci = t + i;
                m[cj * nq + ci] = v;
                m[ci * nq + cj] = v;
            }
            if t == 2 {
                let mx = -(s1[1] - pj[1] * s0);
                let my = s1[0] - pj[0] * s0;
                m[cj * nq] = mx;
                m[cj] = mx;
                m[cj * nq + 1] = my;
                m[nq + cj] = my;
            }
        }
        if t == 2 {
            m[0] = s0;
            m[nq + 1] = s0;
            m[1] = 0.0;
            m[nq] = 0.0;
        }
    }

    /// Generalized force of the body forces `m_k (a_k + g ŷ)` into `out` (a Newton–Euler backward
    /// pass). With `velocity` false the accelerations are ignored, giving G(q).
    fn generalized_force(&self, d: &Data, g: f64, velocity: bool, out: &mut [f64]) {
        let t = self.trans_dofs();
        let (mut f, mut torque) = ([0.0, 0.0], 0.0);
        for j in (0..self.bodies.len()).rev() {
            let m = self.bodies[j].mass;
            let a = if velocity { d.com_acc[j] } else { [0.0, 0.0] };
            let fj = [m * a[0], m * (a[1] + g)];
            f = [f[0] + fj[0], f[1] + fj[1]];
            torque += cross(d.com[j], fj);
            out[t + j] = torque - cross(d.pivot[j], f);
        }
        if t == 2 {
            out[0] = f[0];
            out[1] = f[1];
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

    /// Mass matrix M(q), symmetric positive definite, into `d.mass_matrix`.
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

    /// Bias h(q, q̇) = C(q, q̇)q̇ + G(q), into `d.bias`.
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

    /// Gravity vector G(q) = ∂V/∂q (zero on a free-floating base).
    pub fn gravity_vector(&self, d: &mut Data, q: &[f64]) -> Result<DVector<f64>, ModelError> {
        self.gravity_vector_for(d, q, self.gravity())
    }

    /// Gravity vector of this chain as if it stood on the ground under `g` — what a controller
    /// with a ground model computes, whatever the plant's actual environment.
    pub fn gravity_vector_for(
        &self,
        d: &mut Data,
        q: &[f64],
        g: f64,
    ) -> Result<DVector<f64>, ModelError> {
        let mut out = DVector::zeros(self.nq());
        self.gravity_into(d, q, g, out.as_mut_slice())?;
        Ok(out)
    }

    /// [`Model::gravity_vector_for`] into a caller's buffer of nq values, without allocating:
    /// the form a controller's gravity compensation calls every sample.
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

    /// Coriolis matrix C(q, q̇) with C q̇ + G = h and Ṁ − 2C skew-symmetric.
    pub fn coriolis_matrix(
        &self,
        d: &mut Data,
        q: &[f64],
        qd: &[f64],
    ) -> Result<DMatrix<f64>, ModelError> {
        self.check_state(q, Some(qd))?;
        self.pass(d, q, Some(qd));
        let t = self.trans_dofs();
        let nb = self.bodies.len();
        let mut c = DMatrix::zeros(self.nq(), self.nq());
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
        Ok(c)
    }

    /// Forward dynamics q̈ = M⁻¹(τ − h) by a Cholesky solve; `tau` holds one torque per joint.
    /// Allocation-free: the result lives in `d.qdd`.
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
    /// know the sizes. A non-finite state still surfaces as a factorisation error.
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
        self.forward_dynamics_general(d, q, qd, tau)
    }

    /// The general path of forward dynamics: any chain length, M and h kept in `d`.
    pub(crate) fn forward_dynamics_general<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<&'d [f64], ModelError> {
        self.pass(d, q, Some(qd));
        self.fill_mass_matrix(d);
        let nq = self.nq();
        let base = self.base_dofs();
        let mut rhs = std::mem::take(&mut d.qdd);
        self.generalized_force(d, self.gravity(), true, rhs.as_mut_slice());
        d.bias.copy_from(&rhs);
        for (i, r) in rhs.iter_mut().enumerate() {
            let drive = if i >= base { tau[i - base] } else { 0.0 };
            *r = drive - *r;
        }
        let result = cholesky_solve(&d.mass_matrix, &mut d.factor, rhs.as_mut_slice(), nq);
        d.qdd = rhs;
        result?;
        Ok(d.qdd.as_slice())
    }

    /// Kinetic energy ½ Σ (m |v_c|² + I ω²), computed from body velocities (not from M).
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

    /// Potential energy Σ m g y_c, zero at y = 0 (zero in orbit).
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

    /// Centre of mass of every moving body, world frame.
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

    /// Linear momentum Σ m v_c of every moving body.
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

    /// Angular momentum about the world origin, Σ (m c × v_c + I ω).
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

/// Solve `A x = b` for symmetric positive definite `A` (n × n) by an LDLᵀ factorisation,
/// overwriting `b` with `x`. `factor` (n² + n values) is scratch for sizes without a
/// specialisation. LDLᵀ rather than LLᵀ: no square roots and one division per pivot. No
/// allocation.
pub(crate) fn cholesky_solve<S: RawStorage<f64, Dyn, Dyn>>(
    a: &Matrix<f64, Dyn, Dyn, S>,
    factor: &mut [f64],
    b: &mut [f64],
    n: usize,
) -> Result<(), ModelError> {
    // Fixed sizes let the compiler unroll everything and drop bounds checks: at n = 5 this is
    // several times faster than the general loop, and n ≤ 8 covers a free base with 5 links.
    macro_rules! fixed {
        ($($n:literal)*) => {
            match n {
                $($n => {
                    let mut m = [[0.0; $n]; $n];
                    for (i, row) in m.iter_mut().enumerate() {
                        for (j, v) in row.iter_mut().enumerate().take(i + 1) {
                            *v = a[(i, j)];
                        }
                    }
                    let got = b.len();
                    let rhs: &mut [f64; $n] = b.try_into().map_err(|_| ModelError::Dimension {
                        what: "right-hand side",
                        expected: $n,
                        got,
                    })?;
                    return ldlt_solve_fixed(&mut m, rhs);
                })*
                _ => {}
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8);
    ldlt_solve_general(a, factor, b, n)
}

/// LDLᵀ solve on the lower triangle of `m` (overwritten by L and D), `b` overwritten by x.
pub(crate) fn ldlt_solve_fixed<const N: usize>(
    m: &mut [[f64; N]; N],
    b: &mut [f64; N],
) -> Result<(), ModelError> {
    let mut inv_d = [0.0; N];
    for j in 0..N {
        // w_k = L_jk d_k, reused down column j.
        let mut w = [0.0; N];
        let mut d = m[j][j];
        for k in 0..j {
            w[k] = m[j][k] * m[k][k];
            d -= m[j][k] * w[k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(ModelError::NotPositiveDefinite { pivot: j, value: d });
        }
        m[j][j] = d;
        inv_d[j] = 1.0 / d;
        for row in m[j + 1..].iter_mut() {
            let mut s = row[j];
            for k in 0..j {
                s -= row[k] * w[k];
            }
            row[j] = s * inv_d[j];
        }
    }
    for i in 0..N {
        for k in 0..i {
            b[i] -= m[i][k] * b[k];
        }
    }
    for i in 0..N {
        b[i] *= inv_d[i];
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            b[i] -= m[k][i] * b[k];
        }
    }
    Ok(())
}

/// The same factorisation for any n; `factor` holds L and D (n²) then 1/D (n).
fn ldlt_solve_general<S: RawStorage<f64, Dyn, Dyn>>(
    a: &Matrix<f64, Dyn, Dyn, S>,
    factor: &mut [f64],
    b: &mut [f64],
    n: usize,
) -> Result<(), ModelError> {
    let (l, inv_d) = factor.split_at_mut(n * n);
    for j in 0..n {
        let rj = j * n;
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[rj + k] * l[rj + k] * l[k * n + k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(ModelError::NotPositiveDefinite { pivot: j, value: d });
        }
        l[rj + j] = d;
        let inv = 1.0 / d;
        inv_d[j] = inv;
        for i in j + 1..n {
            let ri = i * n;
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= l[ri + k] * l[rj + k] * l[k * n + k];
            }
            l[ri + j] = s * inv;
        }
    }
    // L y = b, D z = y, Lᵀ x = z.
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s;
    }
    for i in 0..n {
        b[i] *= inv_d[i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The specialised and the general factorisations solve the same SPD systems, at every size.
    #[test]
    fn fixed_and_general_ldlt_agree() {
        for n in 1..=10 {
            // A = BᵀB + n I, SPD; b = A·x_true.
            let bm = DMatrix::from_fn(n, n, |i, j| {
                ((i * 7 + j * 3) % 5) as f64 - 2.0 + 0.1 * (i as f64)
            });
            let a = bm.transpose() * &bm + DMatrix::identity(n, n) * n as f64;
            let x_true = DVector::from_fn(n, |i, _| 1.0 + i as f64 * 0.5);
            let rhs = &a * &x_true;
            let mut x1 = rhs.as_slice().to_vec();
            let mut factor = vec![0.0; n * n + n];
            cholesky_solve(&a, &mut factor, &mut x1, n).unwrap();
            let mut x2 = rhs.as_slice().to_vec();
            ldlt_solve_general(&a, &mut factor, &mut x2, n).unwrap();
            for i in 0..n {
                assert!((x1[i] - x_true[i]).abs() < 1e-10, "n = {n}");
                assert!((x2[i] - x_true[i]).abs() < 1e-10, "n = {n}");
            }
        }
        let not_pd = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let mut b = [1.0, 1.0];
        assert!(matches!(
            cholesky_solve(&not_pd, &mut [0.0; 6], &mut b, 2),
            Err(ModelError::NotPositiveDefinite { pivot: 1, .. })
        ));
    }
}
