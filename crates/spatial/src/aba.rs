//! Forward dynamics by the articulated-body algorithm, O(n), with every quantity in one
//! reference frame: the world on a fixed base, on a free-flyer the inertial frame that coincides
//! with the base frame at this instant (so precision does not depend on where the base has
//! drifted, and the base twist and acceleration need no change of frame). A child's
//! articulated inertia then adds into its parent's as it is, with no 6 × 6 change of frame.
//!
//! Pass 1 (out): placements, motion subspaces S, twists, bias accelerations c = v × S q̇, rigid
//! inertias and bias forces v ×* I v. Pass 2 (in): each 1-DOF joint eliminated by a rank-one
//! update of its articulated inertia. Pass 3 (out): accelerations; a free-flyer's base first,
//! from its 6 × 6 articulated inertia (the base is unactuated).

use nalgebra::DVector;

use crate::algebra::{Motion, Transform, V3, quaternion_matrix};
use crate::articulated::ArticulatedInertia;
use crate::data::Data;
use crate::error::SpatialError;
use crate::joint;
use crate::kinematics::base_twist;
use crate::model::{Model, Motion1, WORLD};

impl Model {
    /// Forward dynamics v̇ = M⁻¹(τ − h) into `d.ddq` (nv values). `tau` holds the n joint
    /// torques (forces for prismatic joints); a free-flyer's base receives no generalized force.
    pub fn aba<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
    ) -> Result<&'d DVector<f64>, SpatialError> {
        self.check_q(q)?;
        self.check_vec("v", v, self.nv)?;
        self.check_vec("tau", tau, self.n_actuated())?;
        self.aba_unchecked(d, q, v, tau)?;
        Ok(&d.ddq)
    }

    /// [`Model::aba`] without the argument checks (sizes must be right; a non-finite state
    /// surfaces as a [`SpatialError::NotPositiveDefinite`]).
    pub(crate) fn aba_unchecked(
        &self,
        d: &mut Data,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
    ) -> Result<(), SpatialError> {
        self.aba_forward(d, q, v);
        self.aba_backward(d, tau)?;
        self.aba_accelerations(d, q)
    }

    fn aba_forward(&self, d: &mut Data, q: &[f64], v: &[f64]) {
        for (i, h) in self.hot.iter().enumerate() {
            let (x, vi) = match h.motion {
                // The reference frame is the base frame: identity placement, the twist as given,
                // the inertia as it is.
                Motion1::FreeFlyer => {
                    let vi = base_twist(v, h.iv);
                    let ia = ArticulatedInertia::rigid_local(&h.inertia);
                    d.r_m_i[i] = Transform::IDENTITY;
                    d.v[i] = vi;
                    d.c[i] = Motion::ZERO;
                    d.pa[i] = vi.cross_force(&ia.apply_rigid(&vi));
                    d.ia[i] = ia;
                    continue;
                }
                m => {
                    let local = joint::placement(h, q);
                    let (x, vp) = if h.parent == WORLD {
                        (local, Motion::ZERO)
                    } else {
                        (d.r_m_i[h.parent] * local, d.v[h.parent])
                    };
                    let s = joint::subspace_in(&m, &x);
                    let vj = s * v[h.iv];
                    let vi = vp + vj;
                    d.s[i] = s;
                    d.c[i] = vi.cross(&vj);
                    (x, vi)
                }
            };
            d.r_m_i[i] = x;
            d.v[i] = vi;
            let ia = ArticulatedInertia::rigid(&h.inertia, &x);
            d.pa[i] = vi.cross_force(&ia.apply_rigid(&vi));
            d.ia[i] = ia;
        }
    }

    fn aba_backward(&self, d: &mut Data, tau: &[f64]) -> Result<(), SpatialError> {
        let base = self.base_dofs();
        for (i, h) in self.hot.iter().enumerate().rev() {
            if h.motion == Motion1::FreeFlyer {
                continue;
            }
            let s = d.s[i];
            let u_col = d.ia[i].apply(&s);
            let dd = s.dot(&u_col);
            if !(dd > 0.0 && dd.is_finite()) {
                return Err(SpatialError::NotPositiveDefinite {
                    what: "articulated inertia of a joint",
                    pivot: h.iv,
                    value: dd,
                });
            }
            let d_inv = 1.0 / dd;
            let u = tau[h.iv - base] - s.dot(&d.pa[i]);
            d.u_col[i] = u_col;
            d.d_inv[i] = d_inv;
            d.u[i] = u;
            if h.parent != WORLD {
                // Ia = IA − U Uᵀ/D, pa = pA + Ia c + U u/D, both into the parent.
                let ia = &mut d.ia[i];
                ia.sub_rank_one(&u_col, d_inv);
                let pa = d.pa[i] + ia.apply(&d.c[i]) + u_col * (u * d_inv);
                let ia = d.ia[i];
                d.ia[h.parent].add_assign(&ia);
                d.pa[h.parent] += pa;
            }
        }
        Ok(())
    }

    fn aba_accelerations(&self, d: &mut Data, q: &[f64]) -> Result<(), SpatialError> {
        // Gravity as an upward acceleration of the world, in the reference frame.
        let g = V3::new(0.0, 0.0, self.gravity());
        let aw = match self.base {
            crate::Base::FreeFlyer { .. } => {
                let r = quaternion_matrix([q[3], q[4], q[5], q[6]]).unwrap_or_default();
                Motion::new(r.tr_mul(&g), V3::zeros())
            }
            crate::Base::Fixed { .. } => Motion::new(g, V3::zeros()),
        };
        for (i, h) in self.hot.iter().enumerate() {
            let ap = if h.parent == WORLD { aw } else { d.a[h.parent] };
            if h.motion == Motion1::FreeFlyer {
                let a0 = -d.ia[i]
                    .solve(&d.pa[i])
                    .ok_or(SpatialError::NotPositiveDefinite {
                        what: "articulated inertia of the base",
                        pivot: 0,
                        value: d.ia[i].a.xx,
                    })?;
                d.ddq.rows_mut(h.iv, 6).copy_from(&(a0 - ap).to_vector());
                d.a[i] = a0;
            } else {
                let ai = ap + d.c[i];
                let qdd = (d.u[i] - ai.dot(&d.u_col[i])) * d.d_inv[i];
                d.a[i] = ai + d.s[i] * qdd;
                d.ddq[h.iv] = qdd;
            }
        }
        Ok(())
    }
}
