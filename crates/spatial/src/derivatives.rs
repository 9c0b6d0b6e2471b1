//! Analytical derivatives of inverse and forward dynamics (Carpentier & Mansard, "Analytical
//! derivatives of rigid body dynamics algorithms", RSS 2018): ∂τ/∂q and ∂τ/∂v of the RNEA by
//! one extra backward pass, and those of the ABA as −M⁻¹ times the RNEA's at the ABA's
//! acceleration, with ∂q̈/∂τ = M⁻¹ from the ABA's own factors (their Minv algorithm, O(n d)).
//!
//! Everything is in the ABA's reference frame (the world on a fixed base, the base frame on a
//! free-flyer), so a body k's columns S_k, twists v and accelerations a (gravity as an upward
//! acceleration of the world) are those the ABA already has. Moving coordinate k along its
//! tangent moves the subtree of k rigidly by the twist S_k, so for a body j of that subtree
//! (λ the parent of k, Y_j its inertia, h_j = Y_j v_j, f_j = Y_j a_j + v_j ×* h_j):
//!
//! - ∂v_j = S_k × v_j + dV_k, ∂a_j = S_k × a_j + dV_k × v_j + dA_k, with dV_k = v_λ × S_k and
//!   dA_k = a_λ × S_k + v_λ × dV_k (they depend on k only);
//! - ∂f_j = S_k ×* f_j + Y_j dA_k + B_j dV_k, where B_j x = v_j ×* (Y_j x) − Y_j (v_j × x) + x ×* h_j;
//! - along v_k: ∂v_j = S_k, ∂a_j = S_k × v_j + dAv_k with dAv_k = v_k × S_k + v_λ × S_k, and
//!   ∂f_j = Y_j dAv_k + B_j S_k.
//!
//! With composite sums over subtrees (Yc, Bc, Fc) and τ_i = S_iᵀ Fc_i, the entry of row i and
//! column k is `S_iᵀ (Yc_i dA_k + Bc_i dV_k)` when k is i or above it (the S_k ×* term cancels
//! against ∂S_i), and `S_iᵀ G_k` with `G_k = S_k ×* Fc_k + Yc_k dA_k + Bc_k dV_k` when k is
//! below i; likewise for v with dAv_k and S_k in place of dA_k and dV_k. B of a rigid body has
//! a zero first block column: `B x = [−2 h_lin × x_ang; B₂₂ x_ang]` with
//! `B₂₂ = [ω] I + ([ω] I)ᵀ − (c vᵀ + v cᵀ) + 2 (v·c) 1 − [h_ang]` (c the first moment, I the
//! rotational inertia about the origin), so composites are a momentum and a 3 × 3 block.

use nalgebra::DMatrix;

use crate::algebra::{Force, M3, Motion, V3, cross};
use crate::articulated::ArticulatedInertia;
use crate::data::{Data, DerivBody, DerivColumn, DerivWork};
use crate::dense;
use crate::deriv_data::six;
use crate::error::SpatialError;
use crate::joint;
use crate::kinematics::base_twist;
use crate::model::{Model, Motion1, WORLD};

/// `a · b` in two lanes (even and odd entries), then their sum: fixed sizes the compiler turns
/// into packed multiplies and adds.
#[inline(always)]
fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut lanes = [0.0f64; 2];
    for (x, y) in a.chunks_exact(2).zip(b.chunks_exact(2)) {
        lanes[0] += x[0] * y[0];
        lanes[1] += x[1] * y[1];
    }
    lanes[0] + lanes[1]
}

impl Model {
    /// ∂τ/∂q and ∂τ/∂v of inverse dynamics τ = RNEA(q, v, a), nv × nv each, into `d.dtau_dq`
    /// and `d.dtau_dv` (∂τ/∂a is M, [`Model::mass_matrix`]). Column k is the derivative along
    /// coordinate k of the tangent space: on a free-flyer the first six columns move the base by
    /// q ⊕ δ (Pinocchio's `integrate`: the pose times exp(δ), δ a twist in the base frame), and
    /// rows 0–5 are the base wrench in the base frame as [`Model::inverse_dynamics`] returns it.
    #[allow(clippy::type_complexity)]
    pub fn rnea_derivatives<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<(&'d DMatrix<f64>, &'d DMatrix<f64>), SpatialError> {
        self.check_q(q)?;
        self.check_vec("v", v, self.nv)?;
        self.check_vec("a", a, self.nv)?;
        let aw = self.reference_gravity(q);
        self.reference_kinematics(d, q, v, Some(a), &aw);
        self.derivative_bodies(d, &aw);
        self.derivative_backward(d, &aw);
        Ok((&d.dtau_dq, &d.dtau_dv))
    }

    /// ∂q̈/∂q, ∂q̈/∂v and ∂q̈/∂τ = M⁻¹ of forward dynamics q̈ = ABA(q, v, τ), nv × nv each, into
    /// `d.dqdd_dq`, `d.dqdd_dv` and `d.dqdd_dtau`; q̈ itself into `d.ddq` (the same numbers as
    /// [`Model::forward_dynamics`]) and the RNEA derivatives at (q, v, q̈) into `d.dtau_dq`, `d.dtau_dv`.
    /// Columns along the tangent space as in [`Model::rnea_derivatives`]; on a free-flyer the
    /// first six columns of ∂q̈/∂τ are the response to a wrench on the base (in the base frame),
    /// which `tau` (the n joint torques) does not carry.
    #[allow(clippy::type_complexity)]
    pub fn aba_derivatives<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
    ) -> Result<(&'d DMatrix<f64>, &'d DMatrix<f64>, &'d DMatrix<f64>), SpatialError> {
        self.check_q(q)?;
        self.check_vec("v", v, self.nv)?;
        self.check_vec("tau", tau, self.n_actuated())?;
        self.aba_passes::<true>(d, q, v, tau)?;
        let aw = self.reference_gravity(q);
        self.derivative_bodies(d, &aw);
        self.derivative_backward(d, &aw);
        self.mass_inverse(d)?;
        dense::neg_products(
            &d.dqdd_dtau,
            &d.dtau_dq,
            &d.dtau_dv,
            &mut d.dqdd_dq,
            &mut d.dqdd_dv,
        );
        Ok((&d.dqdd_dq, &d.dqdd_dv, &d.dqdd_dtau))
    }

    /// Placements, columns S, twists and accelerations (gravity included; `a` absent: zero) of
    /// every body in the reference frame at (q, v, a), where the ABA leaves them, and their rigid
    /// inertias there (`d.work.deriv`).
    pub(crate) fn reference_kinematics(
        &self,
        d: &mut Data,
        q: &[f64],
        v: &[f64],
        a: Option<&[f64]>,
        aw: &Motion,
    ) {
        let bodies = &mut d.aba;
        for (i, h) in self.hot.iter().enumerate() {
            let (head, tail) = bodies.split_at_mut(i);
            let b = &mut tail[0];
            match h.motion {
                Motion1::FreeFlyer => {
                    b.x = crate::algebra::Transform::IDENTITY;
                    b.v = base_twist(v, h.iv);
                    b.c = Motion::ZERO;
                    b.a = *aw + a.map_or(Motion::ZERO, |a| base_twist(a, h.iv));
                    d.work.deriv[i].set_inertia(&ArticulatedInertia::rigid_local(&h.inertia));
                }
                m => {
                    let local = joint::placement(h, q);
                    let (x, vp, ap) = match head.get(h.parent) {
                        Some(p) => (p.x * local, p.v, p.a),
                        None => (local, Motion::ZERO, *aw),
                    };
                    let s = joint::subspace_in(&m, &x);
                    let vj = s * v[h.iv];
                    let vi = vp + vj;
                    b.x = x;
                    b.v = vi;
                    b.s = s;
                    b.c = vi.cross(&vj);
                    b.a = ap + b.c + s * a.map_or(0.0, |a| a[h.iv]);
                    let m = h.inertia.mass();
                    let ia = ArticulatedInertia::rigid_centroidal(m, &h.com, &h.centroidal, &x);
                    d.work.deriv[i].set_inertia(&ia);
                }
            }
        }
    }

    /// Per body: momentum, force and B in the reference frame from the rigid inertia the
    /// forward pass kept; per coordinate: S, dV, dA, dAv (module header).
    fn derivative_bodies(&self, d: &mut Data, aw: &Motion) {
        for (i, h) in self.hot.iter().enumerate() {
            let b = &d.aba[i];
            let (v, a) = (b.v, b.a);
            let body = &mut d.work.deriv[i];
            rigid_body(body, &v, &a);
            let (vp, ap) = match d.aba.get(h.parent) {
                Some(parent) => (parent.v, parent.a),
                None => (Motion::ZERO, *aw),
            };
            if h.motion == Motion1::FreeFlyer {
                for r in 0..6 {
                    let mut s = Motion::ZERO;
                    if r < 3 {
                        s.linear[r] = 1.0;
                    } else {
                        s.angular[r - 3] = 1.0;
                    }
                    // The backward pass treats the base's columns apart (`base_columns`).
                    d.work.cols[h.iv + r] = DerivColumn {
                        s,
                        ..DerivColumn::default()
                    };
                }
            } else {
                let s = b.s;
                let dv = vp.cross(&s);
                // v_k × S_k = v_λ × S_k for one column (S × S = 0).
                let da = ap.cross(&s) + vp.cross(&dv);
                d.work.cols[h.iv] = DerivColumn::new(s, dv, da, dv * 2.0);
            }
        }
    }

    /// The backward pass: composites summed leaf to root; at each body the rows of its
    /// coordinates against its support's columns (its own and its ancestors'), and its columns
    /// against its ancestors' rows (module header). A free-flyer's base columns are unit
    /// twists, so their entries are a few cross products (`base_columns`) and a joint column's
    /// base rows are G itself.
    fn derivative_backward(&self, d: &mut Data, aw: &Motion) {
        let nv = self.nv;
        let base = self.base_dofs();
        let Data {
            aba,
            work,
            dtau_dq,
            dtau_dv,
            ..
        } = d;
        let DerivWork { deriv, cols, .. } = &mut **work;
        let (dq, dv) = (dtau_dq.as_mut_slice(), dtau_dv.as_mut_slice());
        let vb = aba.first().map_or(Motion::ZERO, |b| b.v);
        // Pairs of joints on different branches stay zero.
        dq.fill(0.0);
        dv.fill(0.0);
        for (i, h) in self.hot.iter().enumerate().rev() {
            let body = deriv[i];
            let support = self.support(i);
            let own = h.nv();
            // The base's columns close every support on a free-flyer.
            let joints = &support[..support.len() - base];
            for r in h.iv..h.iv + own {
                let col = &cols[r];
                let (y, bt) = (body.inertia(&col.s), body.b_transpose(&col.s));
                let (yl, ya) = (&y.linear, &y.angular);
                let row = [yl.x, yl.y, yl.z, ya.x, ya.y, ya.z, bt.x, bt.y, bt.z, 0.0];
                for &k in joints {
                    let ck = &cols[k];
                    dq[r + nv * k] = dot(&row, &ck.q);
                    dv[r + nv * k] = dot(&row, &ck.v);
                }
                if base == 6 {
                    let (q6, v6) = base_columns(&y, &bt, &aw.linear, &vb);
                    for c in 0..6 {
                        dq[r + nv * c] = q6[c];
                        dv[r + nv * c] = v6[c];
                    }
                }
                if h.parent == WORLD {
                    continue;
                }
                let g = col.s.cross_force(&body.f) + body.inertia(&col.da) + body.b(&col.dv);
                let gv = body.inertia(&col.dav) + body.b(&col.s);
                let (g, gv) = (six(&g.linear, &g.angular), six(&gv.linear, &gv.angular));
                for &k in &joints[own.min(joints.len())..] {
                    let sk = &cols[k].s6;
                    dq[k + nv * r] = dot(sk, &g);
                    dv[k + nv * r] = dot(sk, &gv);
                }
                dq[nv * r..nv * r + base].copy_from_slice(&g[..base]);
                dv[nv * r..nv * r + base].copy_from_slice(&gv[..base]);
            }
            if let Some(parent) = deriv.get_mut(h.parent) {
                parent.add(&body);
            }
        }
    }
}

/// A row's entries in the six base columns (unit twists e_c in the base frame, dV = 0,
/// dA = a_w × e_c, dAv = v_b × e_c) from y = Yc S_r and the angular part of Bcᵀ S_r:
/// ∂τ/∂q is y_lin × g on the attitude (zero on the position, gravity being uniform), ∂τ/∂v is
/// y_lin × ω on the linear and y_lin × v + y_ang × ω + bt on the angular velocity.
#[inline(always)]
fn base_columns(y: &Force, bt: &V3, g: &V3, vb: &Motion) -> ([f64; 6], [f64; 6]) {
    let q = cross(&y.linear, g);
    let vl = cross(&y.linear, &vb.angular);
    let va = cross(&y.linear, &vb.linear) + cross(&y.angular, &vb.angular) + bt;
    ([0.0, 0.0, 0.0, q.x, q.y, q.z], six(&vl, &va))
}

impl Model {
    /// M⁻¹ into `d.dqdd_dtau` from the factors the ABA leaves (Carpentier & Mansard's
    /// algorithm): column c of M⁻¹ is the ABA's q̈ under the unit generalized force e_c with
    /// v = 0 and no gravity. Backward, the bias forces of every column at once (`F`, one 6-vector
    /// per column: a body's columns are those of its subtree, which siblings do not share, so
    /// one set serves the tree); then the base's 6 × 6 solve; forward, the accelerations (`A`,
    /// one set per body) for the upper triangle, mirrored.
    fn mass_inverse(&self, d: &mut Data) -> Result<(), SpatialError> {
        let nv = self.nv;
        let Data {
            aba,
            dqdd_dtau,
            work,
            ..
        } = d;
        let DerivWork {
            base_factors,
            minv_force: f,
            minv_accel: acc,
            ..
        } = &mut **work;
        let out = dqdd_dtau.as_mut_slice();
        f.fill(Force::ZERO);
        for (i, h) in self.hot.iter().enumerate().rev() {
            if h.motion == Motion1::FreeFlyer {
                continue;
            }
            let b = &aba[i];
            for c in h.iv..h.iv + h.subtree_nv {
                let unit = if c == h.iv { 1.0 } else { 0.0 };
                let w = (unit - b.s.dot(&f[c])) * b.d_inv;
                out[h.iv + nv * c] = w;
                f[c] += b.u_col * w;
            }
        }
        for (i, h) in self.hot.iter().enumerate() {
            let b = &aba[i];
            let (head, tail) = acc.split_at_mut(i * nv);
            let ai = &mut tail[..nv];
            if h.motion == Motion1::FreeFlyer {
                // The root: M⁻¹'s base rows solve IA_b x = e_c − F_c, with the factors the
                // ABA made (independent substitutions, one per column).
                let lu = &*base_factors;
                for (c, (fc, ac)) in f.iter().zip(ai.iter_mut()).enumerate() {
                    let mut rhs = -*fc;
                    if c < 3 {
                        rhs.linear[c] += 1.0;
                    } else if c < 6 {
                        rhs.angular[c - 3] += 1.0;
                    }
                    let x = lu.solve(&rhs);
                    let (l, a) = (&x.linear, &x.angular);
                    out[nv * c..nv * c + 6].copy_from_slice(&[l.x, l.y, l.z, a.x, a.y, a.z]);
                    *ac = x;
                }
                continue;
            }
            let end = h.iv + h.subtree_nv;
            let row = |c: usize| h.iv + nv * c;
            if h.parent == WORLD {
                // A fixed base's first joint: no acceleration from above.
                for c in h.iv..nv {
                    let m = if c < end { out[row(c)] } else { 0.0 };
                    ai[c] = b.s * m;
                }
                continue;
            }
            let parent = &head[h.parent * nv..(h.parent + 1) * nv];
            for c in h.iv..end {
                let ap = parent[c];
                let m = out[row(c)] - b.d_inv * ap.dot(&b.u_col);
                out[row(c)] = m;
                ai[c] = ap + b.s * m;
            }
            for c in end..nv {
                let ap = parent[c];
                let m = -(b.d_inv * ap.dot(&b.u_col));
                out[row(c)] = m;
                ai[c] = ap + b.s * m;
            }
        }
        for c in 0..nv {
            for r in c + 1..nv {
                out[r + nv * c] = out[c + nv * r];
            }
        }
        Ok(())
    }
}

/// A rigid body's share (module header), its inertia (m, first moment p, rotational inertia io
/// about the origin) already in `body`, from its twist v and acceleration a.
#[inline(always)]
fn rigid_body(body: &mut DerivBody, v: &Motion, a: &Motion) {
    let (m, p, io) = (body.m, body.p, body.io);
    let (vl, w) = (&v.linear, &v.angular);
    let hl = vl * m - cross(&p, w);
    let hn = io.mul(w) + cross(&p, vl);
    let ya = Force {
        linear: a.linear * m - cross(&p, &a.angular),
        angular: io.mul(&a.angular) + cross(&p, &a.linear),
    };
    body.f = ya + v.cross_force(&Force::new(hl, hn));
    // [ω] I: its columns are ω × (columns of I); entry (i, j) of B₂₂ is
    // W_ij + W_ji − (p_i v_j + v_i p_j) + 2 (v·p) δ_ij − [h_ang]_ij.
    let c = [
        cross(w, &V3::new(io.xx, io.xy, io.xz)),
        cross(w, &V3::new(io.xy, io.yy, io.yz)),
        cross(w, &V3::new(io.xz, io.yz, io.zz)),
    ];
    let (pa, va) = ([p.x, p.y, p.z], [vl.x, vl.y, vl.z]);
    let diag = 2.0 * (va[0] * pa[0] + va[1] * pa[1] + va[2] * pa[2]);
    let e = |i: usize, j: usize| c[j][i] + c[i][j] - (pa[i] * va[j] + va[i] * pa[j]);
    body.b22 = M3::new(
        e(0, 0) + diag,
        e(0, 1) + hn.z,
        e(0, 2) - hn.y,
        e(1, 0) - hn.z,
        e(1, 1) + diag,
        e(1, 2) + hn.x,
        e(2, 0) + hn.y,
        e(2, 1) - hn.x,
        e(2, 2) + diag,
    );
    body.hl = hl;
}
