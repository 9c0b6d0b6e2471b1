//! Analytical derivatives of inverse and forward dynamics (Carpentier & Mansard, "Analytical
//! derivatives of rigid body dynamics algorithms", RSS 2018): ∂τ/∂q and ∂τ/∂v of the RNEA by
//! one extra backward pass, and those of the ABA as −M⁻¹ times the RNEA's at the ABA's
//! acceleration, with ∂q̈/∂τ = M⁻¹.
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

use crate::algebra::{Force, M3, Motion, V3, cross, mtv, mv};
use crate::articulated::{ArticulatedInertia, Sym3};
use crate::data::Data;
use crate::dense;
use crate::error::SpatialError;
use crate::joint;
use crate::kinematics::base_twist;
use crate::model::{Model, Motion1, WORLD};

/// A body's share of the derivative passes, then (after the backward pass reaches it) its
/// subtree's: rigid inertia (mass, first moment, rotational inertia about the reference origin),
/// linear momentum and the 3 × 3 block B₂₂ of B (see the module header), and the force f.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct DerivBody {
    m: f64,
    p: V3,
    io: Sym3,
    hl: V3,
    b22: M3,
    f: Force,
}

impl DerivBody {
    /// `Y x` (a momentum from a motion).
    #[inline(always)]
    fn inertia(&self, x: &Motion) -> Force {
        Force {
            linear: x.linear * self.m - cross(&self.p, &x.angular),
            angular: self.io.mul(&x.angular) + cross(&self.p, &x.linear),
        }
    }

    /// `B x`: only the angular part of x enters.
    #[inline(always)]
    fn b(&self, x: &Motion) -> Force {
        Force {
            linear: cross(&self.hl, &x.angular) * -2.0,
            angular: mv(&self.b22, &x.angular),
        }
    }

    /// The angular part of `Bᵀ s` (its linear part is zero).
    #[inline(always)]
    fn b_transpose(&self, s: &Motion) -> V3 {
        cross(&self.hl, &s.linear) * 2.0 + mtv(&self.b22, &s.angular)
    }

    #[inline(always)]
    fn add(&mut self, o: &DerivBody) {
        self.m += o.m;
        self.p += o.p;
        self.io.add_assign(&o.io);
        self.hl += o.hl;
        self.b22 += o.b22;
        self.f += o.f;
    }
}

/// One velocity coordinate k: its column S_k in the reference frame and dV_k, dA_k, dAv_k.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct DerivColumn {
    s: Motion,
    dv: Motion,
    da: Motion,
    dav: Motion,
}

impl Model {
    /// ∂τ/∂q and ∂τ/∂v of inverse dynamics τ = RNEA(q, v, a), nv × nv each, into `d.dtau_dq`
    /// and `d.dtau_dv` (∂τ/∂a is M, [`Model::crba`]). Column k is the derivative along
    /// coordinate k of the tangent space: on a free-flyer the first six columns move the base by
    /// q ⊕ δ (Pinocchio's `integrate`: the pose times exp(δ), δ a twist in the base frame), and
    /// rows 0–5 are the base wrench in the base frame as [`Model::rnea`] returns it.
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
        self.reference_kinematics(d, q, v, a, &aw);
        self.derivative_bodies(d, &aw);
        self.derivative_backward::<false>(d);
        Ok((&d.dtau_dq, &d.dtau_dv))
    }

    /// ∂q̈/∂q, ∂q̈/∂v and ∂q̈/∂τ = M⁻¹ of forward dynamics q̈ = ABA(q, v, τ), nv × nv each, into
    /// `d.dqdd_dq`, `d.dqdd_dv` and `d.dqdd_dtau`; q̈ itself into `d.ddq` (the same numbers as
    /// [`Model::aba`]) and the RNEA derivatives at (q, v, q̈) into `d.dtau_dq`, `d.dtau_dv`.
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
        self.aba_unchecked(d, q, v, tau)?;
        let aw = self.reference_gravity(q);
        self.derivative_bodies(d, &aw);
        self.derivative_backward::<true>(d);
        dense::invert_spd(&mut d.mass_scratch, &mut d.dqdd_dtau).map_err(|(pivot, value)| {
            SpatialError::NotPositiveDefinite {
                what: "mass matrix",
                pivot,
                value,
            }
        })?;
        dense::neg_product(&d.dqdd_dtau, &d.dtau_dq, &mut d.dqdd_dq);
        dense::neg_product(&d.dqdd_dtau, &d.dtau_dv, &mut d.dqdd_dv);
        Ok((&d.dqdd_dq, &d.dqdd_dv, &d.dqdd_dtau))
    }

    /// Placements, columns S, twists and accelerations (gravity included) of every body in the
    /// reference frame at (q, v, a), where the ABA leaves them.
    fn reference_kinematics(&self, d: &mut Data, q: &[f64], v: &[f64], a: &[f64], aw: &Motion) {
        let bodies = &mut d.aba;
        for (i, h) in self.hot.iter().enumerate() {
            let (head, tail) = bodies.split_at_mut(i);
            let b = &mut tail[0];
            match h.motion {
                Motion1::FreeFlyer => {
                    b.x = crate::algebra::Transform::IDENTITY;
                    b.v = base_twist(v, h.iv);
                    b.c = Motion::ZERO;
                    b.a = *aw + base_twist(a, h.iv);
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
                    b.a = ap + b.c + s * a[h.iv];
                }
            }
        }
    }

    /// Per body: rigid inertia, momentum, force and B in the reference frame; per coordinate:
    /// S, dV, dA, dAv (module header).
    fn derivative_bodies(&self, d: &mut Data, aw: &Motion) {
        for (i, h) in self.hot.iter().enumerate() {
            let b = &d.aba[i];
            let (m, p, io) = match h.motion {
                Motion1::FreeFlyer => {
                    let inertia = &h.inertia;
                    let io = Sym3::from_matrix(&inertia.origin_inertia());
                    (inertia.mass(), inertia.first_moment(), io)
                }
                _ => {
                    let m = h.inertia.mass();
                    let r = ArticulatedInertia::rigid_centroidal(m, &h.com, &h.centroidal, &b.x);
                    (m, V3::new(r.b.m23, r.b.m31, r.b.m12), r.c)
                }
            };
            let (v, a) = (b.v, b.a);
            let body = rigid_body(m, p, io, &v, &a);
            let (vp, ap) = match d.aba.get(h.parent) {
                Some(parent) => (parent.v, parent.a),
                None => (Motion::ZERO, *aw),
            };
            d.deriv[i] = body;
            match h.motion {
                Motion1::FreeFlyer => {
                    for r in 0..6 {
                        let mut s = Motion::ZERO;
                        if r < 3 {
                            s.linear[r] = 1.0;
                        } else {
                            s.angular[r - 3] = 1.0;
                        }
                        d.cols[h.iv + r] = DerivColumn {
                            s,
                            dv: Motion::ZERO,
                            da: ap.cross(&s),
                            dav: v.cross(&s),
                        };
                    }
                }
                _ => {
                    let s = b.s;
                    let dv = vp.cross(&s);
                    // v_k × S_k = v_λ × S_k for one column (S × S = 0).
                    d.cols[h.iv] = DerivColumn {
                        s,
                        dv,
                        da: ap.cross(&s) + vp.cross(&dv),
                        dav: dv * 2.0,
                    };
                }
            }
        }
    }

    /// The backward pass: composites summed leaf to root; at each body the rows of its
    /// coordinates against its own and its ancestors' columns, and its columns against its
    /// ancestors' rows (module header). With `MASS`, M (the same products against S) into
    /// `d.mass_scratch`.
    fn derivative_backward<const MASS: bool>(&self, d: &mut Data) {
        d.dtau_dq.fill(0.0);
        d.dtau_dv.fill(0.0);
        if MASS {
            d.mass_scratch.fill(0.0);
        }
        for (i, h) in self.hot.iter().enumerate().rev() {
            let body = d.deriv[i];
            for r in h.iv..h.iv + h.nv() {
                let col = d.cols[r];
                let y = body.inertia(&col.s);
                let bt = body.b_transpose(&col.s);
                let mut j = i;
                loop {
                    let hj = &self.hot[j];
                    for k in hj.iv..hj.iv + hj.nv() {
                        let ck = &d.cols[k];
                        d.dtau_dq[(r, k)] = ck.da.dot(&y) + bt.dot(&ck.dv.angular);
                        d.dtau_dv[(r, k)] = ck.dav.dot(&y) + bt.dot(&ck.s.angular);
                        if MASS && k <= r {
                            let m = ck.s.dot(&y);
                            d.mass_scratch[(r, k)] = m;
                            d.mass_scratch[(k, r)] = m;
                        }
                    }
                    if hj.parent == WORLD {
                        break;
                    }
                    j = hj.parent;
                }
                if h.parent == WORLD {
                    continue;
                }
                let g = col.s.cross_force(&body.f) + body.inertia(&col.da) + body.b(&col.dv);
                let gv = body.inertia(&col.dav) + body.b(&col.s);
                let mut j = h.parent;
                loop {
                    let hj = &self.hot[j];
                    for k in hj.iv..hj.iv + hj.nv() {
                        let sk = &d.cols[k].s;
                        d.dtau_dq[(k, r)] = sk.dot(&g);
                        d.dtau_dv[(k, r)] = sk.dot(&gv);
                    }
                    if hj.parent == WORLD {
                        break;
                    }
                    j = hj.parent;
                }
            }
            if h.parent != WORLD {
                d.deriv[h.parent].add(&body);
            }
        }
    }
}

/// A rigid body's share (module header) from its inertia (m, first moment p, rotational inertia
/// io about the origin), twist v and acceleration a.
#[inline(always)]
fn rigid_body(m: f64, p: V3, io: Sym3, v: &Motion, a: &Motion) -> DerivBody {
    let (vl, w) = (&v.linear, &v.angular);
    let hl = vl * m - cross(&p, w);
    let hn = io.mul(w) + cross(&p, vl);
    let ya = Force {
        linear: a.linear * m - cross(&p, &a.angular),
        angular: io.mul(&a.angular) + cross(&p, &a.linear),
    };
    let f = ya + v.cross_force(&Force::new(hl, hn));
    // [ω] I: its columns are ω × (columns of I).
    let c0 = cross(w, &V3::new(io.xx, io.xy, io.xz));
    let c1 = cross(w, &V3::new(io.xy, io.yy, io.yz));
    let c2 = cross(w, &V3::new(io.xz, io.yz, io.zz));
    let wi = M3::from_columns(&[c0, c1, c2]);
    let sym = wi + wi.transpose();
    let pv = p * vl.transpose();
    let diag = 2.0 * vl.dot(&p);
    let b22 = sym - pv - pv.transpose() + M3::from_diagonal_element(diag) - crate::skew(&hn);
    DerivBody {
        m,
        p,
        io,
        hl,
        b22,
        f,
    }
}
