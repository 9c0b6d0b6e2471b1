//! Each joint's own calc: its placement at q, its motion subspace S applied to a rate, Sᵀ applied
//! to a force, `IA·S`. A revolute joint is a rotation about a fixed unit axis, so `S·q̇` is
//! `[0; a q̇]` and `Sᵀf` is `a·n`: no 6 × 6 product anywhere.

use crate::algebra::{
    ArticulatedInertia, Force, Motion, Transform, V3, axis_angle, quaternion_matrix,
};
use crate::model::{Hot, Motion1};

/// Placement of joint `h` in its parent at configuration `q` (the whole q vector).
/// The free-flyer's quaternion must be non-zero (checked by the callers).
#[inline(always)]
pub(crate) fn placement(h: &Hot, q: &[f64]) -> Transform {
    let p = &h.placement;
    match h.motion {
        Motion1::Revolute(axis) => Transform {
            rotation: p.rotation * axis_angle(&axis, q[h.iq]),
            translation: p.translation,
        },
        Motion1::Prismatic(axis) => Transform {
            rotation: p.rotation,
            translation: p.translation + p.rotation * (axis * q[h.iq]),
        },
        Motion1::FreeFlyer => {
            let i = h.iq;
            let quat = [q[i + 3], q[i + 4], q[i + 5], q[i + 6]];
            Transform {
                rotation: quaternion_matrix(quat).unwrap_or(p.rotation),
                translation: V3::new(q[i], q[i + 1], q[i + 2]),
            }
        }
    }
}

/// `S·x` for a 1-DOF joint (the free-flyer has no single column: callers handle it).
#[inline(always)]
pub(crate) fn motion(m: &Motion1, x: f64) -> Motion {
    match m {
        Motion1::Revolute(a) => Motion::new(V3::zeros(), a * x),
        Motion1::Prismatic(a) => Motion::new(a * x, V3::zeros()),
        Motion1::FreeFlyer => Motion::ZERO,
    }
}

/// `Sᵀ·f` for a 1-DOF joint.
#[inline(always)]
pub(crate) fn project(m: &Motion1, f: &Force) -> f64 {
    match m {
        Motion1::Revolute(a) => a.dot(&f.angular),
        Motion1::Prismatic(a) => a.dot(&f.linear),
        Motion1::FreeFlyer => 0.0,
    }
}

/// `IA·S` for a 1-DOF joint: a column of the articulated inertia.
#[inline(always)]
pub(crate) fn inertia_column(m: &Motion1, ia: &ArticulatedInertia) -> Force {
    match m {
        Motion1::Revolute(a) => Force::new(ia.b * a, ia.c * a),
        Motion1::Prismatic(a) => Force::new(ia.a * a, ia.b.tr_mul(a)),
        Motion1::FreeFlyer => Force::ZERO,
    }
}

/// The 6-vector `[v; ω]` of a 1-DOF joint's subspace, for Jacobian columns.
#[inline(always)]
pub(crate) fn unit(m: &Motion1) -> Motion {
    motion(m, 1.0)
}
