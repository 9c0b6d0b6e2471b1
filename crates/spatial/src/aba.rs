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
use crate::model::{Model, Motion1};

impl Model {
    /// Forward dynamics v̇ = M⁻¹(τ − h) into `d.ddq` (nv values). `tau` holds the n joint
    /// torques (forces for prismatic joints); a free-flyer's base receives no generalized force.
    #[doc(alias = "aba")]
    pub fn forward_dynamics<'d>(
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

    /// [`Model::forward_dynamics`] without the argument checks (sizes must be right; a non-finite state
    /// surfaces as a [`SpatialError::NotPositiveDefinite`]).
    pub(crate) fn aba_unchecked(
        &self,
        d: &mut Data,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
    ) -> Result<(), SpatialError> {
        self.aba_passes::<false>(d, q, v, tau)
    }

    /// The three passes; with `KEEP`, every body's rigid inertia in the reference frame and a
    /// free-flyer base's factors are also kept for the derivatives (`d.work.deriv`, `d.work.base_factors`).
    pub(crate) fn aba_passes<const KEEP: bool>(
        &self,
        d: &mut Data,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
    ) -> Result<(), SpatialError> {
        self.aba_forward::<KEEP>(d, q, v);
        self.aba_backward(d, tau)?;
        self.aba_accelerations::<KEEP>(d, q)
    }

    fn aba_forward<const KEEP: bool>(&self, d: &mut Data, q: &[f64], v: &[f64]) {
        let bodies = &mut d.aba;
        for (i, h) in self.hot.iter().enumerate() {
            let (head, tail) = bodies.split_at_mut(i);
            let b = &mut tail[0];
            let ia = match h.motion {
                // The reference frame is the base frame: identity placement, the twist as given,
                // the inertia as it is.
                Motion1::FreeFlyer => {
                    b.x = Transform::IDENTITY;
                    b.v = base_twist(v, h.iv);
                    b.c = Motion::ZERO;
                    ArticulatedInertia::rigid_local(&h.inertia)
                }
                m => {
                    let local = joint::placement(h, q);
                    let (x, vp) = match head.get(h.parent) {
                        Some(p) => (p.x * local, p.v),
                        None => (local, Motion::ZERO),
                    };
                    let s = joint::subspace_in(&m, &x);
                    let vj = s * v[h.iv];
                    let vi = vp + vj;
                    b.x = x;
                    b.v = vi;
                    b.s = s;
                    b.c = vi.cross(&vj);
                    ArticulatedInertia::rigid_centroidal(
                        h.inertia.mass(),
                        &h.com,
                        &h.centroidal,
                        &x,
                    )
                }
            };
            if KEEP {
                d.work.deriv[i].set_inertia(&ia);
            }
            let vi = b.v;
            b.pa = vi.cross_force(&ia.apply_rigid(&vi));
            b.ia = ia;
        }
    }

    // Inlined into each instantiation of the passes, as it was with one: called, it costs the
    // ABA a few percent.
    #[inline(always)]
    fn aba_backward(&self, d: &mut Data, tau: &[f64]) -> Result<(), SpatialError> {
        let base = self.base_dofs();
        let bodies = &mut d.aba;
        for (i, h) in self.hot.iter().enumerate().rev() {
            if h.motion == Motion1::FreeFlyer {
                continue;
            }
            let (head, tail) = bodies.split_at_mut(i);
            let b = &mut tail[0];
            let (s, mut ia) = (b.s, b.ia);
            let u_col = ia.apply(&s);
            let dd = s.dot(&u_col);
            if !(dd > 0.0 && dd.is_finite()) {
                return Err(SpatialError::NotPositiveDefinite {
                    what: "articulated inertia of a joint",
                    pivot: h.iv,
                    value: dd,
                });
            }
            let d_inv = 1.0 / dd;
            let u = tau[h.iv - base] - s.dot(&b.pa);
            b.u_col = u_col;
            b.d_inv = d_inv;
            b.u = u;
            if let Some(p) = head.get_mut(h.parent) {
                // Ia = IA − U Uᵀ/D and pa = pA + Ia c + U u/D go into the parent as they are.
                ia.sub_rank_one(&u_col, d_inv);
                let pa = b.pa + ia.apply(&b.c) + u_col * (u * d_inv);
                p.ia.add_assign(&ia);
                p.pa += pa;
            }
        }
        Ok(())
    }

    /// Gravity as an upward acceleration of the world, in the reference frame of the ABA.
    #[inline(always)]
    pub(crate) fn reference_gravity(&self, q: &[f64]) -> Motion {
        let g = V3::new(0.0, 0.0, self.gravity());
        match self.base {
            crate::Base::FreeFlyer { .. } => {
                let r = quaternion_matrix([q[3], q[4], q[5], q[6]]).unwrap_or_default();
                Motion::new(r.tr_mul(&g), V3::zeros())
            }
            crate::Base::Fixed { .. } => Motion::new(g, V3::zeros()),
        }
    }

    fn aba_accelerations<const KEEP: bool>(
        &self,
        d: &mut Data,
        q: &[f64],
    ) -> Result<(), SpatialError> {
        let aw = self.reference_gravity(q);
        let bodies = &mut d.aba;
        for (i, h) in self.hot.iter().enumerate() {
            let (head, tail) = bodies.split_at_mut(i);
            let b = &mut tail[0];
            let ap = head.get(h.parent).map_or(aw, |p| p.a);
            if h.motion == Motion1::FreeFlyer {
                let singular = SpatialError::NotPositiveDefinite {
                    what: "articulated inertia of the base",
                    pivot: 0,
                    value: b.ia.a.xx,
                };
                // The same numbers either way; the derivatives keep the factors.
                let a0 = if KEEP {
                    let lu = b.ia.factor().ok_or(singular)?;
                    d.work.base_factors = lu;
                    -lu.solve(&b.pa)
                } else {
                    -b.ia.solve(&b.pa).ok_or(singular)?
                };
                d.ddq.rows_mut(h.iv, 6).copy_from(&(a0 - ap).to_vector());
                b.a = a0;
            } else {
                let ai = ap + b.c;
                let qdd = (b.u - ai.dot(&b.u_col)) * b.d_inv;
                b.a = ai + b.s * qdd;
                d.ddq[h.iv] = qdd;
            }
        }
        Ok(())
    }
}
