//! Forward dynamics by the articulated-body algorithm, O(n): one forward pass (twists, bias
//! accelerations, rigid inertias), one backward pass (articulated inertias, each 1-DOF joint
//! eliminated by a rank-one update), one forward pass (accelerations). On a free-flyer the base
//! is unactuated: its articulated inertia is solved for the base acceleration at the root.

use nalgebra::DVector;

use crate::algebra::{ArticulatedInertia, Motion};
use crate::data::Data;
use crate::dynamics::world_acceleration;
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
        self.aba_accelerations(d)
    }

    fn aba_forward(&self, d: &mut Data, q: &[f64], v: &[f64]) {
        for (i, h) in self.hot.iter().enumerate() {
            let x = joint::placement(h, q);
            d.li_m_i[i] = x;
            let (vi, ci) = match h.motion {
                Motion1::FreeFlyer => (base_twist(v, h.iv), Motion::ZERO),
                m => {
                    let vj = joint::motion(&m, v[h.iv]);
                    let vp = if h.parent == WORLD {
                        Motion::ZERO
                    } else {
                        d.v[h.parent]
                    };
                    let vi = x.act_inv_motion(&vp) + vj;
                    (vi, vi.cross(&vj))
                }
            };
            d.v[i] = vi;
            d.c[i] = ci;
            d.ia[i] = ArticulatedInertia::from(h.inertia);
            d.pa[i] = vi.cross_force(&h.inertia.apply(&vi));
        }
    }

    fn aba_backward(&self, d: &mut Data, tau: &[f64]) -> Result<(), SpatialError> {
        let base = self.base_dofs();
        for (i, h) in self.hot.iter().enumerate().rev() {
            let m = h.motion;
            if m == Motion1::FreeFlyer {
                continue;
            }
            let mut ia = d.ia[i];
            let u_col = joint::inertia_column(&m, &ia);
            let dd = joint::project(&m, &u_col);
            if !(dd > 0.0 && dd.is_finite()) {
                return Err(SpatialError::NotPositiveDefinite {
                    what: "articulated inertia of a joint",
                    pivot: h.iv,
                    value: dd,
                });
            }
            let d_inv = 1.0 / dd;
            let u = tau[h.iv - base] - joint::project(&m, &d.pa[i]);
            d.u_col[i] = u_col;
            d.d_inv[i] = d_inv;
            d.u[i] = u;
            if h.parent != WORLD {
                ia.sub_rank_one(&u_col, d_inv);
                let pa = d.pa[i] + ia.apply(&d.c[i]) + u_col * (u * d_inv);
                let x = d.li_m_i[i];
                let moved = ia.transformed(&x);
                d.ia[h.parent].add_assign(&moved);
                let fp = x.act_force(&pa);
                d.pa[h.parent] += fp;
            }
        }
        Ok(())
    }

    fn aba_accelerations(&self, d: &mut Data) -> Result<(), SpatialError> {
        let aw = world_acceleration(self.gravity());
        for (i, h) in self.hot.iter().enumerate() {
            let x = d.li_m_i[i];
            let ap = if h.parent == WORLD { aw } else { d.a[h.parent] };
            match h.motion {
                Motion1::FreeFlyer => {
                    let ia = d.ia[i].matrix();
                    let chol = ia.cholesky().ok_or(SpatialError::NotPositiveDefinite {
                        what: "articulated inertia of the base",
                        pivot: 0,
                        value: ia[(0, 0)],
                    })?;
                    let a0 = -chol.solve(&d.pa[i].to_vector());
                    let a0 = Motion::from_vector(&a0);
                    let rel = a0 - x.act_inv_motion(&ap);
                    d.ddq.rows_mut(h.iv, 6).copy_from(&rel.to_vector());
                    d.a[i] = a0;
                }
                m => {
                    let mut ai = x.act_inv_motion(&ap) + d.c[i];
                    let qdd = (d.u[i] - ai.dot(&d.u_col[i])) * d.d_inv[i];
                    ai += joint::motion(&m, qdd);
                    d.a[i] = ai;
                    d.ddq[h.iv] = qdd;
                }
            }
        }
        Ok(())
    }
}
