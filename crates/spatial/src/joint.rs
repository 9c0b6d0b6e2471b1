//! Each joint's own calc. Inside the model every 1-DOF joint frame is turned so that its axis is
//! z (see `build::align`): a revolute joint's placement is its fixed placement times Rz(q) —
//! two columns mixed by cos and sin —, its motion subspace is `[0; ẑ]`, `S·q̇` is `[0; (0, 0, q̇)]`
//! and `Sᵀf` is the moment's z. No 6 × 6 product anywhere.

use crate::algebra::{Force, M3, Motion, Transform, V3, cross, quaternion_matrix};
use crate::model::{Hot, Motion1};

/// Placement of joint `h` in its parent at configuration `q` (the whole q vector).
/// The free-flyer's quaternion must be non-zero (checked by the callers).
#[inline(always)]
pub(crate) fn placement(h: &Hot, q: &[f64]) -> Transform {
    let p = &h.placement;
    match h.motion {
        Motion1::Revolute => {
            let (s, c) = sin_cos(q[h.iq]);
            let r = &p.rotation;
            // R·Rz(q): columns 0 and 1 turn by q, column 2 (the axis) stays.
            let (x0, x1) = (r.m11 * c + r.m12 * s, r.m12 * c - r.m11 * s);
            let (y0, y1) = (r.m21 * c + r.m22 * s, r.m22 * c - r.m21 * s);
            let (z0, z1) = (r.m31 * c + r.m32 * s, r.m32 * c - r.m31 * s);
            Transform {
                rotation: M3::new(x0, x1, r.m13, y0, y1, r.m23, z0, z1, r.m33),
                translation: p.translation,
            }
        }
        Motion1::Prismatic => Transform {
            rotation: p.rotation,
            translation: p.translation + axis(&p.rotation) * q[h.iq],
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

/// `S·x` for a 1-DOF joint in its own frame (the free-flyer has no single column).
#[inline(always)]
pub(crate) fn motion(m: &Motion1, x: f64) -> Motion {
    let z = V3::new(0.0, 0.0, x);
    match m {
        Motion1::Revolute => Motion::new(V3::zeros(), z),
        Motion1::Prismatic => Motion::new(z, V3::zeros()),
        Motion1::FreeFlyer => Motion::ZERO,
    }
}

/// `m += S x` for a 1-DOF joint in its own frame: one coordinate (adding S x in full adds exact
/// zeros to the other five).
#[inline(always)]
pub(crate) fn add_rate(j: &Motion1, m: &mut Motion, x: f64) {
    match j {
        Motion1::Revolute => m.angular.z += x,
        Motion1::Prismatic => m.linear.z += x,
        Motion1::FreeFlyer => {}
    }
}

/// `a += v × (S q̇)`, the bias acceleration of a 1-DOF joint in its own frame, written out: for
/// a rotation about z, `(v_y q̇, −v_x q̇, 0)` on both parts (the general cross product's other
/// terms are products with zero).
#[inline(always)]
pub(crate) fn add_bias(j: &Motion1, a: &mut Motion, v: &Motion, qd: f64) {
    match j {
        Motion1::Revolute => {
            a.linear.x += v.linear.y * qd;
            a.linear.y += -(v.linear.x * qd);
            a.angular.x += v.angular.y * qd;
            a.angular.y += -(v.angular.x * qd);
        }
        Motion1::Prismatic => {
            a.linear.x += v.angular.y * qd;
            a.linear.y += -(v.angular.x * qd);
        }
        Motion1::FreeFlyer => {}
    }
}

/// `Sᵀ·f` for a 1-DOF joint in its own frame.
#[inline(always)]
pub(crate) fn project(m: &Motion1, f: &Force) -> f64 {
    match m {
        Motion1::Revolute => f.angular.z,
        Motion1::Prismatic => f.linear.z,
        Motion1::FreeFlyer => 0.0,
    }
}

/// The unit column S of a 1-DOF joint in its own frame.
#[inline(always)]
pub(crate) fn unit(m: &Motion1) -> Motion {
    motion(m, 1.0)
}

/// The z column of a rotation: a joint frame's axis.
#[inline(always)]
fn axis(r: &M3) -> V3 {
    V3::new(r.m13, r.m23, r.m33)
}

/// S of a 1-DOF joint whose frame is placed at `x` in a reference frame: the joint's z axis
/// `w = R ẑ` and, for a rotation, the velocity `t × w` of the reference origin.
#[inline(always)]
pub(crate) fn subspace_in(m: &Motion1, x: &Transform) -> Motion {
    let w = axis(&x.rotation);
    match m {
        Motion1::Revolute => Motion::new(cross(&x.translation, &w), w),
        Motion1::Prismatic => Motion::new(w, V3::zeros()),
        Motion1::FreeFlyer => Motion::ZERO,
    }
}

// π/2 in three parts (33, 33 and 53 significant bits), so that k·P1 and k·P2 are exact for
// |k| < 2^20 and the reduction x − k π/2 keeps about 119 bits of π/2.
const P1: f64 = 1.5707963267341256;
const P2: f64 = 6.077100506303966e-11;
const P3: f64 = 2.0222662487959506e-21;
/// 1.5 · 2^52: adding and subtracting it rounds to the nearest integer.
const ROUND: f64 = 6755399441055744.0;

/// sin x and cos x together, for the joint angles of every forward pass: one reduction by π/2
/// (Cody–Waite), then the Taylor series on [−π/4, π/4] to x^17 and x^18, whose first neglected
/// terms are below 1e-19. Within a few ulps of the library's; arguments beyond 1e5 rad (and
/// non-finite ones) go to the library.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= 1e5 {
        return x.sin_cos();
    }
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = ((x - k * P1) - k * P2) - k * P3;
    let r2 = r * r;
    // sin r = r (1 − r²/3! + r⁴/5! − ...), cos r = 1 − r²/2! + r⁴/4! − ...
    let s = r + r
        * r2
        * (-1.0 / 6.0
            + r2 * (1.0 / 120.0
                + r2 * (-1.0 / 5040.0
                    + r2 * (1.0 / 362880.0
                        + r2 * (-1.0 / 39916800.0
                            + r2 * (1.0 / 6227020800.0
                                + r2 * (-1.0 / 1307674368000.0
                                    + r2 * (1.0 / 355687428096000.0))))))));
    let c = 1.0 - 0.5 * r2
        + r2 * r2
            * (1.0 / 24.0
                + r2 * (-1.0 / 720.0
                    + r2 * (1.0 / 40320.0
                        + r2 * (-1.0 / 3628800.0
                            + r2 * (1.0 / 479001600.0
                                + r2 * (-1.0 / 87178291200.0
                                    + r2 * (1.0 / 20922789888000.0
                                        + r2 * (-1.0 / 6402373705728000.0))))))));
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn sin_cos_agrees_with_the_library_to_a_few_ulps() {
        let mut worst: f64 = 0.0;
        let mut x = -2.0e4;
        while x < 2.0e4 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            x += 0.0137;
        }
        assert!(worst < 4e-16, "worst difference {worst:e}");
        // Multiples of π/2 (where the reduction cancels most) and tiny arguments.
        for k in -1000..1000 {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() < 4e-16 && (c - c0).abs() < 4e-16, "x = {x}");
        }
        assert_eq!(sin_cos(1e-300), (1e-300, 1.0));
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert_eq!(sin_cos(1e6), 1e6f64.sin_cos());
    }
}
