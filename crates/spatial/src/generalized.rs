//! The derivative of the generalized Jacobian's product, ∂(J*(q) q̇)/∂q: how the end effector's
//! zero-momentum twist for fixed joint rates changes with the configuration (tangent-space
//! columns, as the dynamics derivatives). Analytical, in the ABA's reference frame.
//!
//! J* q̇ is the frame's LOCAL_WORLD_ALIGNED twist when the base moves with ν_b = −H_b⁻¹ H_bm q̇
//! (zero momentum). With v = [ν_b; q̇] held, moving coordinate k (a twist S_k carrying the
//! subtree of k) changes a body's twist by S_k × v_e + dV_k (dV_k = v_λ × S_k) and the frame's
//! origin p by the point velocity S_k at p; and it changes the base's rows of the momentum,
//! [H_b H_bm] v (the momentum in the base frame), by S_k ×* Hc_k + Yc_k dV_k (Hc, Yc: the
//! subtree's momentum and inertia), which ν_b answers with −H_b⁻¹ times that. A move of the
//! whole tree (the base's columns) leaves the momentum in the base frame unchanged.

use nalgebra::DMatrix;

use crate::algebra::{Force, M3, Motion, V3, cross, mv};
use crate::articulated::{ArticulatedInertia, Sym3};
use crate::data::Data;
use crate::error::SpatialError;
use crate::model::{Model, Motion1, WORLD};

impl Model {
    /// ∂(J*(q) q̇)/∂q (6 × nv) into `d.generalized_jacobian_derivative`, for the frame `frame`
    /// and the n joint rates `qd`: column k is the change of [`Model::generalized_jacobian`]
    /// times `qd` along coordinate k of the tangent space (on a free-flyer the first six move the
    /// base by q ⊕ δ; the position's columns are zero, the attitude's turn the world axes). On a
    /// fixed base it is the derivative of the frame's twist J q̇.
    pub fn generalized_jacobian_derivative<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        qd: &[f64],
        frame: usize,
    ) -> Result<&'d DMatrix<f64>, SpatialError> {
        let f = self.check_frame(frame)?;
        self.check_q(q)?;
        self.check_vec("qd", qd, self.n_actuated())?;
        let b = self.base_dofs();
        d.generalized_jacobian_derivative.fill(0.0);
        let Some(e) = f.parent else {
            return Ok(&d.generalized_jacobian_derivative);
        };
        // The kinematics with the base at rest, then the base twist of zero momentum added to
        // every body (in the reference frame a body's twist is the base's plus the joints').
        d.work.rates.fill(0.0);
        d.work.rates[b..].copy_from_slice(qd);
        let rates = std::mem::take(&mut d.work.rates);
        self.reference_kinematics(d, q, &rates, None, &Motion::ZERO);
        d.work.rates = rates;
        let (hb_lu, nu) = self.zero_momentum_base(d)?;
        for body in &mut d.aba {
            body.v += nu;
        }
        self.subtree_momenta(d);
        let placement = d.aba[e].x * self.frame_in_joint[frame];
        let p = placement.translation;
        let ve = d.aba[e].v;
        // World axes: the reference frame is the base's (its attitude R0) or the world.
        let r0 = match self.base {
            crate::Base::FreeFlyer { .. } => {
                crate::algebra::quaternion_matrix([q[3], q[4], q[5], q[6]]).unwrap_or_default()
            }
            crate::Base::Fixed { .. } => M3::identity(),
        };
        for (i, h) in self.hot.iter().enumerate() {
            let vp = d.aba.get(h.parent).map_or(Motion::ZERO, |parent| parent.v);
            for k in h.iv..h.iv + h.nv() {
                let s = column(h.motion, &d.aba[i].s, k - h.iv);
                let dv = vp.cross(&s);
                let mut col = Motion::ZERO;
                if self.supports(e, i) {
                    let dve = s.cross(&ve) + dv;
                    let dp = s.linear + cross(&s.angular, &p);
                    col.linear = dve.linear + cross(&dve.angular, &p) + cross(&ve.angular, &dp);
                    col.angular = dve.angular;
                }
                if let (Some(lu), true) = (&hb_lu, h.motion != Motion1::FreeFlyer) {
                    let c = &d.work.deriv[i];
                    let dh = s.cross_force(&c.momentum()) + c.inertia(&dv);
                    let x = -lu.solve(&dh);
                    col.linear += x.linear + cross(&x.angular, &p);
                    col.angular += x.angular;
                }
                let out = [mv(&r0, &col.linear), mv(&r0, &col.angular)];
                let dst = &mut d.generalized_jacobian_derivative;
                for (r, value) in out.iter().flat_map(|x| x.iter()).enumerate() {
                    dst[(r, k)] = *value;
                }
            }
        }
        Ok(&d.generalized_jacobian_derivative)
    }

    /// Whether joint `i` is `e` or above it.
    fn supports(&self, e: usize, i: usize) -> bool {
        let mut j = e;
        loop {
            if j == i {
                return true;
            }
            match self.hot[j].parent {
                WORLD => return false,
                parent => j = parent,
            }
        }
    }

    /// On a free-flyer, with the base at rest in `d.aba`: the factors of H_b (the whole tree's
    /// inertia in the base frame) and the base twist −H_b⁻¹ H_bm q̇ that makes the momentum
    /// vanish. On a fixed base, nothing and zero.
    #[allow(clippy::type_complexity)]
    fn zero_momentum_base(
        &self,
        d: &Data,
    ) -> Result<(Option<crate::articulated::Ldlt6>, Motion), SpatialError> {
        if !self.base.is_free() {
            return Ok((None, Motion::ZERO));
        }
        let (mut total, mut h) = (Rigid::default(), Force::ZERO);
        for (body, b) in d.work.deriv.iter().zip(&d.aba) {
            total.add(body);
            h += body.inertia(&b.v);
        }
        let lu = total
            .articulated()
            .factor()
            .ok_or(SpatialError::NotPositiveDefinite {
                what: "base inertia H_b",
                pivot: 0,
                value: total.m,
            })?;
        let nu = -lu.solve(&h);
        Ok((Some(lu), nu))
    }

    /// Each body's momentum, then subtree sums of inertia and momentum, leaf to root, in
    /// `d.work.deriv`.
    fn subtree_momenta(&self, d: &mut Data) {
        for (body, b) in d.work.deriv.iter_mut().zip(&d.aba) {
            let h = body.inertia(&b.v);
            body.set_momentum(h);
        }
        for (i, h) in self.hot.iter().enumerate().rev() {
            if h.parent != WORLD {
                let c = d.work.deriv[i];
                d.work.deriv[h.parent].add_rigid(&c);
            }
        }
    }
}

/// Column `k` of a joint's motion subspace in the reference frame: the 1-DOF joint's S, or the
/// free-flyer's unit twist k (base frame).
fn column(motion: Motion1, s: &Motion, k: usize) -> Motion {
    if motion != Motion1::FreeFlyer {
        return *s;
    }
    let mut e = Motion::ZERO;
    if k < 3 {
        e.linear[k] = 1.0;
    } else {
        e.angular[k - 3] = 1.0;
    }
    e
}

/// A rigid inertia summed over bodies: mass, first moment, rotational inertia about the origin.
#[derive(Default)]
struct Rigid {
    m: f64,
    p: V3,
    io: Sym3,
}

impl Rigid {
    fn add(&mut self, b: &crate::deriv_data::DerivBody) {
        self.m += b.m;
        self.p += b.p;
        self.io.add_assign(&b.io);
    }

    /// As the 6 × 6 symmetric matrix the LDLᵀ of [`ArticulatedInertia`] factors.
    fn articulated(&self) -> ArticulatedInertia {
        let (m, p) = (self.m, &self.p);
        ArticulatedInertia {
            a: Sym3 {
                xx: m,
                yy: m,
                zz: m,
                ..Sym3::default()
            },
            b: M3::new(0.0, p.z, -p.y, -p.z, 0.0, p.x, p.y, -p.x, 0.0),
            c: self.io,
        }
    }
}
