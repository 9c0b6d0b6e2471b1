//! The configuration space: q has nq entries and v nv, which differ on a free-flyer (a unit
//! quaternion carries the base attitude). Time derivative of q from v, the exact integration
//! q ⊕ v·dt on SE(3), and renormalisation of the quaternion.

use crate::algebra::{M3, Motion, V3, quaternion_matrix, skew};
use crate::error::SpatialError;
use crate::kinematics::base_twist;
use crate::model::Model;

impl Model {
    /// dq/dt from v into `out` (nq values): the base position moves with R·v (v in the base
    /// frame), the quaternion with ½ q ⊗ (ω, 0), the joints with their rates.
    pub fn configuration_rate(
        &self,
        q: &[f64],
        v: &[f64],
        out: &mut [f64],
    ) -> Result<(), SpatialError> {
        self.check_q(q)?;
        self.check_vec("v", v, self.nv)?;
        self.check_vec("output", out, self.nq)?;
        self.configuration_rate_unchecked(q, v, out);
        Ok(())
    }

    pub(crate) fn configuration_rate_unchecked(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        let b = self.base_dofs();
        if b == 6 {
            let quat = [q[3], q[4], q[5], q[6]];
            let r = quaternion_matrix(quat).unwrap_or_else(M3::identity);
            let tw = base_twist(v, 0);
            let pd = r * tw.linear;
            out[..3].copy_from_slice(pd.as_slice());
            let qd = quaternion_rate(quat, &tw.angular);
            out[3..7].copy_from_slice(&qd);
            out[7..].copy_from_slice(&v[6..]);
        } else {
            out.copy_from_slice(v);
        }
    }

    /// `out = q ⊕ v·dt`: joints advance by their rates, a free-flyer's base along the screw of
    /// the constant body twist (the SE(3) exponential, exact for a constant v).
    pub fn integrate_configuration(
        &self,
        q: &[f64],
        v: &[f64],
        dt: f64,
        out: &mut [f64],
    ) -> Result<(), SpatialError> {
        self.check_q(q)?;
        self.check_vec("v", v, self.nv)?;
        self.check_vec("dt", &[dt], 1)?;
        if out.len() != self.nq {
            return Err(SpatialError::Dimension {
                what: "output",
                expected: self.nq,
                got: out.len(),
            });
        }
        let b = self.base_dofs();
        // The joints follow the base: 7 coordinates and 6 rates on a free-flyer.
        let bq = self.nq - self.n_actuated();
        for (o, (qi, vi)) in out[bq..].iter_mut().zip(q[bq..].iter().zip(&v[b..])) {
            *o = qi + vi * dt;
        }
        if b == 6 {
            let quat = normalized([q[3], q[4], q[5], q[6]]);
            let r = quaternion_matrix(quat).unwrap_or_else(M3::identity);
            let (dr, dp) = se3_exp(&(base_twist(v, 0) * dt));
            let p = V3::new(q[0], q[1], q[2]) + r * dp;
            out[..3].copy_from_slice(p.as_slice());
            let dq = rotation_quaternion(&dr.0, dr.1);
            out[3..7].copy_from_slice(&normalized(quaternion_product(quat, dq)));
        }
        Ok(())
    }

    /// Scale a free-flyer's quaternion back to unit length (nothing on a fixed base).
    pub fn normalize_configuration(&self, q: &mut [f64]) {
        if self.base.is_free() && q.len() >= 7 {
            let n = normalized([q[3], q[4], q[5], q[6]]);
            q[3..7].copy_from_slice(&n);
        }
    }
}

/// ½ q ⊗ (ω, 0) for q = [x, y, z, w] and ω in the body frame.
#[inline(always)]
pub(crate) fn quaternion_rate(q: [f64; 4], w: &V3) -> [f64; 4] {
    let qv = V3::new(q[0], q[1], q[2]);
    let dv = (w * q[3] + qv.cross(w)) * 0.5;
    [dv.x, dv.y, dv.z, -0.5 * qv.dot(w)]
}

/// Hamilton product of two `[x, y, z, w]` quaternions.
pub(crate) fn quaternion_product(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    let (av, bv) = (V3::new(a[0], a[1], a[2]), V3::new(b[0], b[1], b[2]));
    let v = bv * a[3] + av * b[3] + av.cross(&bv);
    [v.x, v.y, v.z, a[3] * b[3] - av.dot(&bv)]
}

/// A quaternion scaled to unit length (returned as is when zero or non-finite).
pub(crate) fn normalized(q: [f64; 4]) -> [f64; 4] {
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    if n > 0.0 && n.is_finite() {
        q.map(|x| x / n)
    } else {
        q
    }
}

/// The quaternion of a rotation by `angle` about the unit `axis`.
fn rotation_quaternion(axis: &V3, angle: f64) -> [f64; 4] {
    let (s, c) = (0.5 * angle).sin_cos();
    [axis.x * s, axis.y * s, axis.z * s, c]
}

/// exp of the twist ξ = [ρ; φ]: the rotation (as axis, angle) and the translation V(φ)·ρ, with
/// V = I + (1 − cos θ)/θ² [φ] + (θ − sin θ)/θ³ [φ]².
fn se3_exp(xi: &Motion) -> ((V3, f64), V3) {
    let phi = xi.angular;
    let theta = phi.norm();
    let k = skew(&phi);
    let (a, b) = if theta < 1e-4 {
        let t2 = theta * theta;
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        (
            (1.0 - theta.cos()) / (theta * theta),
            (theta - theta.sin()) / (theta * theta * theta),
        )
    };
    let vmat = M3::identity() + k * a + k * k * b;
    let axis = if theta > 0.0 { phi / theta } else { V3::z() };
    ((axis, theta), vmat * xi.linear)
}
