//! Spatial algebra: motions (twists, accelerations) and forces (wrenches, momenta) as pairs of
//! 3-vectors, rigid transforms (SE(3)) and their action on both, spatial inertias, the two cross
//! products. Everything is `Copy` and fixed-size: nothing here allocates.
//!
//! Order: linear part first, angular part second, inside and at the API (Pinocchio's [v; ω] and
//! [f; n]); a 6-vector from [`Motion::to_vector`] or [`Force::to_vector`] is in that order.

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

pub type V3 = Vector3<f64>;
pub type M3 = Matrix3<f64>;

// Small kernels written out on the fields: nalgebra's generic products go through index
// checks and loops that the hot passes cannot afford.

/// `a × b`.
#[inline(always)]
pub(crate) fn cross(a: &V3, b: &V3) -> V3 {
    V3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// `m v`.
#[inline(always)]
pub(crate) fn mv(m: &M3, v: &V3) -> V3 {
    V3::new(
        m.m11 * v.x + m.m12 * v.y + m.m13 * v.z,
        m.m21 * v.x + m.m22 * v.y + m.m23 * v.z,
        m.m31 * v.x + m.m32 * v.y + m.m33 * v.z,
    )
}

/// `mᵀ v`.
#[inline(always)]
pub(crate) fn mtv(m: &M3, v: &V3) -> V3 {
    V3::new(
        m.m11 * v.x + m.m21 * v.y + m.m31 * v.z,
        m.m12 * v.x + m.m22 * v.y + m.m32 * v.z,
        m.m13 * v.x + m.m23 * v.y + m.m33 * v.z,
    )
}

/// `a b`.
#[inline(always)]
pub(crate) fn mm(a: &M3, b: &M3) -> M3 {
    let col = |x: f64, y: f64, z: f64| mv(a, &V3::new(x, y, z));
    let (c0, c1, c2) = (
        col(b.m11, b.m21, b.m31),
        col(b.m12, b.m22, b.m32),
        col(b.m13, b.m23, b.m33),
    );
    M3::new(c0.x, c1.x, c2.x, c0.y, c1.y, c2.y, c0.z, c1.z, c2.z)
}

/// The cross-product matrix: `skew(a) * b == a × b`.
#[inline(always)]
pub fn skew(a: &V3) -> M3 {
    M3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// A spatial motion (twist or spatial acceleration) at the origin of the frame it is expressed
/// in: `linear` is the velocity of the point at the origin, `angular` the angular velocity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    pub linear: V3,
    pub angular: V3,
}

/// A spatial force (wrench or momentum) about the origin of the frame it is expressed in:
/// `linear` is the force (or linear momentum), `angular` the moment about the origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    pub linear: V3,
    pub angular: V3,
}

macro_rules! six_vector_ops {
    ($t:ident) => {
        impl $t {
            pub const ZERO: $t = $t {
                linear: V3::new(0.0, 0.0, 0.0),
                angular: V3::new(0.0, 0.0, 0.0),
            };
            #[inline(always)]
            pub fn new(linear: V3, angular: V3) -> Self {
                $t { linear, angular }
            }
            /// From a 6-vector `[linear; angular]`.
            #[inline]
            pub fn from_vector(v: &Vector6<f64>) -> Self {
                $t {
                    linear: V3::new(v[0], v[1], v[2]),
                    angular: V3::new(v[3], v[4], v[5]),
                }
            }
            /// As a 6-vector `[linear; angular]`.
            #[inline]
            pub fn to_vector(&self) -> Vector6<f64> {
                let (l, a) = (&self.linear, &self.angular);
                Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
            }
        }
        impl Add for $t {
            type Output = $t;
            #[inline(always)]
            fn add(self, o: $t) -> $t {
                $t::new(self.linear + o.linear, self.angular + o.angular)
            }
        }
        impl Sub for $t {
            type Output = $t;
            #[inline(always)]
            fn sub(self, o: $t) -> $t {
                $t::new(self.linear - o.linear, self.angular - o.angular)
            }
        }
        impl Neg for $t {
            type Output = $t;
            #[inline(always)]
            fn neg(self) -> $t {
                $t::new(-self.linear, -self.angular)
            }
        }
        impl Mul<f64> for $t {
            type Output = $t;
            #[inline(always)]
            fn mul(self, s: f64) -> $t {
                $t::new(self.linear * s, self.angular * s)
            }
        }
        impl AddAssign for $t {
            #[inline(always)]
            fn add_assign(&mut self, o: $t) {
                self.linear += o.linear;
                self.angular += o.angular;
            }
        }
        impl SubAssign for $t {
            #[inline(always)]
            fn sub_assign(&mut self, o: $t) {
                self.linear -= o.linear;
                self.angular -= o.angular;
            }
        }
    };
}
six_vector_ops!(Motion);
six_vector_ops!(Force);

impl Motion {
    /// Motion cross product `self ×ₘ m` (the derivative of `m` carried along by `self`).
    #[inline(always)]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            linear: cross(&self.angular, &m.linear) + cross(&self.linear, &m.angular),
            angular: cross(&self.angular, &m.angular),
        }
    }

    /// Force cross product `self ×* f`.
    #[inline(always)]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: cross(&self.angular, &f.linear),
            angular: cross(&self.angular, &f.angular) + cross(&self.linear, &f.linear),
        }
    }

    /// Power of a force along this motion.
    #[inline(always)]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }
}

/// A rigid transform `aMb`: the placement of frame b in frame a, so that a point with
/// coordinates `p_b` in b has `p_a = rotation · p_b + translation` in a.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub rotation: M3,
    pub translation: V3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        rotation: M3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        translation: V3::new(0.0, 0.0, 0.0),
    };

    pub fn new(rotation: M3, translation: V3) -> Self {
        Transform {
            rotation,
            translation,
        }
    }

    /// URDF's `<origin xyz rpy>`: roll about x, then pitch about y, then yaw about z, all about
    /// the parent's fixed axes (R = Rz(yaw)·Ry(pitch)·Rx(roll)).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Transform::new(rpy_matrix(rpy), V3::from(xyz))
    }

    /// `self · other`: with self = aMb and other = bMc, the placement aMc.
    #[inline(always)]
    pub fn compose(&self, other: &Transform) -> Transform {
        Transform {
            rotation: mm(&self.rotation, &other.rotation),
            translation: mv(&self.rotation, &other.translation) + self.translation,
        }
    }

    /// bMa from aMb.
    #[inline]
    pub fn inverse(&self) -> Transform {
        let rt = self.rotation.transpose();
        Transform {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Coordinates in a of a point with coordinates `p` in b.
    #[inline(always)]
    pub fn transform_point(&self, p: &V3) -> V3 {
        mv(&self.rotation, p) + self.translation
    }

    /// A motion expressed in b (at b's origin) re-expressed in a (at a's origin).
    #[inline(always)]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let angular = mv(&self.rotation, &m.angular);
        Motion {
            linear: mv(&self.rotation, &m.linear) + cross(&self.translation, &angular),
            angular,
        }
    }

    /// A motion expressed in a re-expressed in b: the inverse of [`Transform::act_motion`].
    #[inline(always)]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        let r = &self.rotation;
        Motion {
            linear: mtv(r, &(m.linear - cross(&self.translation, &m.angular))),
            angular: mtv(r, &m.angular),
        }
    }

    /// A force expressed in b (about b's origin) re-expressed in a (about a's origin).
    #[inline(always)]
    pub fn act_force(&self, f: &Force) -> Force {
        let linear = mv(&self.rotation, &f.linear);
        Force {
            linear,
            angular: mv(&self.rotation, &f.angular) + cross(&self.translation, &linear),
        }
    }

    /// A force expressed in a re-expressed in b: the inverse of [`Transform::act_force`].
    #[inline(always)]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        let r = &self.rotation;
        Force {
            linear: mtv(r, &f.linear),
            angular: mtv(r, &(f.angular - cross(&self.translation, &f.linear))),
        }
    }
}

impl Mul for Transform {
    type Output = Transform;
    #[inline(always)]
    fn mul(self, o: Transform) -> Transform {
        self.compose(&o)
    }
}

/// Rz(yaw)·Ry(pitch)·Rx(roll).
pub fn rpy_matrix([roll, pitch, yaw]: [f64; 3]) -> M3 {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    M3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// Rotation by `angle` about the unit `axis` (Rodrigues).
#[inline(always)]
pub fn axis_angle(axis: &V3, angle: f64) -> M3 {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    M3::new(
        c + t * x * x,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        c + t * y * y,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        c + t * z * z,
    )
}

/// Rotation matrix of the quaternion `[x, y, z, w]` (scalar last), normalised first.
/// `None` for a zero or non-finite quaternion.
#[inline]
pub fn quaternion_matrix(q: [f64; 4]) -> Option<M3> {
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if !(n2 > 1e-18 && n2.is_finite()) {
        return None;
    }
    let s = 2.0 / n2;
    let [x, y, z, w] = q;
    Some(M3::new(
        1.0 - s * (y * y + z * z),
        s * (x * y - w * z),
        s * (x * z + w * y),
        s * (x * y + w * z),
        1.0 - s * (x * x + z * z),
        s * (y * z - w * x),
        s * (x * z - w * y),
        s * (y * z + w * x),
        1.0 - s * (x * x + y * y),
    ))
}

/// The spatial inertia of a rigid body, kept about the origin of the frame it is expressed in:
/// mass m, first moment h = m·c (c the centre of mass) and the rotational inertia about the
/// origin. This form makes sums (composite bodies) plain additions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    mass: f64,
    first_moment: V3,
    /// Rotational inertia about the frame origin (symmetric).
    origin_inertia: M3,
}

impl Default for Inertia {
    fn default() -> Self {
        Inertia::ZERO
    }
}

impl Inertia {
    pub const ZERO: Inertia = Inertia {
        mass: 0.0,
        first_moment: V3::new(0.0, 0.0, 0.0),
        origin_inertia: M3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// Mass, centre of mass and rotational inertia about the centre of mass (axes of the frame).
    pub fn new(mass: f64, com: V3, inertia_com: M3) -> Self {
        let sym = 0.5 * (inertia_com + inertia_com.transpose());
        let sc = skew(&com);
        Inertia {
            mass,
            first_moment: com * mass,
            origin_inertia: sym - sc * sc * mass,
        }
    }

    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Centre of mass in the frame (the origin for a massless body).
    pub fn com(&self) -> V3 {
        if self.mass > 0.0 {
            self.first_moment / self.mass
        } else {
            V3::zeros()
        }
    }

    /// Rotational inertia about the centre of mass, frame axes.
    pub fn inertia_com(&self) -> M3 {
        if self.mass > 0.0 {
            let sh = skew(&self.first_moment);
            self.origin_inertia + sh * sh / self.mass
        } else {
            self.origin_inertia
        }
    }

    /// `m·c`.
    #[inline(always)]
    pub fn first_moment(&self) -> V3 {
        self.first_moment
    }

    /// Rotational inertia about the frame origin.
    #[inline(always)]
    pub fn origin_inertia(&self) -> M3 {
        self.origin_inertia
    }

    /// Momentum `I·v` of the body moving with twist `v` (same frame).
    #[inline(always)]
    pub fn apply(&self, v: &Motion) -> Force {
        Force {
            linear: v.linear * self.mass - cross(&self.first_moment, &v.angular),
            angular: mv(&self.origin_inertia, &v.angular) + cross(&self.first_moment, &v.linear),
        }
    }

    /// Kinetic energy ½ vᵀ I v.
    #[inline]
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.apply(v))
    }

    /// The same body expressed in frame a, given `x = aMb` and self expressed in b:
    /// h' = R h + m t, I' = R I Rᵀ − S(Rh) S(t) − (S(Rh) S(t))ᵀ − m S(t)² (S the cross-product
    /// matrix, [`skew`]). The products are written out (`mm`, `mv`) in the order nalgebra's
    /// generic products take, so the numbers are theirs, without their loops.
    #[inline(always)]
    pub fn transformed(&self, x: &Transform) -> Inertia {
        let r = &x.rotation;
        let t = &x.translation;
        let hr = mv(r, &self.first_moment);
        let st = skew(t);
        let sh = skew(&hr);
        let cross = mm(&sh, &st);
        let rirt = mm(&mm(r, &self.origin_inertia), &r.transpose());
        let tt = mm(&st, &st);
        let m = self.mass;
        let e = |i: usize, j: usize| rirt[(i, j)] - cross[(i, j)] - cross[(j, i)] - tt[(i, j)] * m;
        Inertia {
            mass: m,
            first_moment: hr + t * m,
            origin_inertia: M3::new(
                e(0, 0),
                e(0, 1),
                e(0, 2),
                e(1, 0),
                e(1, 1),
                e(1, 2),
                e(2, 0),
                e(2, 1),
                e(2, 2),
            ),
        }
    }

    /// As a 6 × 6 matrix acting on `[v; ω]` to give `[f; n]`, exactly symmetric:
    /// `[[m 1, −[h]], [[h], I_o]]`.
    pub fn matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        let sh = skew(&self.first_moment);
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(M3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sh));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&sh);
        let io = self.origin_inertia;
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&((io + io.transpose()) * 0.5));
        m
    }
}

impl Add for Inertia {
    type Output = Inertia;
    #[inline(always)]
    fn add(self, o: Inertia) -> Inertia {
        Inertia {
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            origin_inertia: self.origin_inertia + o.origin_inertia,
        }
    }
}

impl AddAssign for Inertia {
    #[inline(always)]
    fn add_assign(&mut self, o: Inertia) {
        *self = *self + o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tf() -> Transform {
        Transform::from_xyz_rpy([0.3, -1.2, 0.7], [0.4, -0.9, 2.1])
    }

    /// 6 × 6 motion transform of aMb acting on [v; ω], written from its definition.
    fn motion_matrix(x: &Transform) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&x.rotation);
        m.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(skew(&x.translation) * x.rotation));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&x.rotation);
        m
    }

    #[test]
    fn rpy_is_a_rotation_composed_about_fixed_axes() {
        let r = rpy_matrix([0.4, -0.9, 2.1]);
        assert!((r * r.transpose() - M3::identity()).norm() < 1e-14);
        assert!((r.determinant() - 1.0).abs() < 1e-14);
        let expected =
            axis_angle(&V3::z(), 2.1) * axis_angle(&V3::y(), -0.9) * axis_angle(&V3::x(), 0.4);
        assert!((r - expected).norm() < 1e-14);
    }

    #[test]
    fn quaternion_matrix_matches_axis_angle() {
        let axis = V3::new(1.0, -2.0, 0.5).normalize();
        let angle: f64 = 1.3;
        let (s, c) = (0.5 * angle).sin_cos();
        let q = [axis.x * s, axis.y * s, axis.z * s, c];
        let r = quaternion_matrix(q).unwrap();
        assert!((r - axis_angle(&axis, angle)).norm() < 1e-14);
        // Scaling the quaternion does not change the rotation.
        let r2 = quaternion_matrix(q.map(|v| 3.0 * v)).unwrap();
        assert!((r - r2).norm() < 1e-14);
        assert!(quaternion_matrix([0.0; 4]).is_none());
    }

    #[test]
    fn power_is_invariant_under_a_change_of_frame() {
        let x = tf();
        let v = Motion::new(V3::new(0.1, 0.2, -0.3), V3::new(-1.0, 0.5, 2.0));
        let f = Force::new(V3::new(3.0, -1.0, 0.2), V3::new(0.7, 0.1, -0.4));
        let p_b = v.dot(&f);
        let p_a = x.act_motion(&v).dot(&x.act_force(&f));
        assert!((p_a - p_b).abs() < 1e-13);
        // Inverse actions undo the actions, and agree with the inverse transform.
        let back = x.act_inv_motion(&x.act_motion(&v));
        assert!((back - v).to_vector().norm() < 1e-14);
        let back = x.act_inv_force(&x.act_force(&f));
        assert!((back - f).to_vector().norm() < 1e-14);
        let via_inverse = x.inverse().act_motion(&v);
        assert!((via_inverse - x.act_inv_motion(&v)).to_vector().norm() < 1e-14);
    }

    #[test]
    fn act_motion_is_the_velocity_of_a_rigid_frame() {
        // The point at b's origin moves with v_b; in a its velocity is R v_b, and the twist at
        // a's origin is that velocity moved along −t by ω: v_O = v_P + ω × (O − P).
        let x = tf();
        let v = Motion::new(V3::new(0.1, 0.2, -0.3), V3::new(-1.0, 0.5, 2.0));
        let va = x.act_motion(&v);
        let w = x.rotation * v.angular;
        let at_origin = x.rotation * v.linear + w.cross(&(-x.translation));
        assert!((va.linear - at_origin).norm() < 1e-14);
        assert!((motion_matrix(&x) * v.to_vector() - va.to_vector()).norm() < 1e-14);
    }

    #[test]
    fn cross_products_are_the_derivatives_of_the_transforms() {
        // d/dt X(t) m with X(t) = exp(t v̂): the motion transform's derivative is v ×ₘ.
        let v = Motion::new(V3::new(0.3, -0.1, 0.4), V3::new(0.2, 0.9, -0.5));
        let m = Motion::new(V3::new(1.0, 2.0, -1.0), V3::new(0.4, -0.3, 0.1));
        let f = Force::new(V3::new(-0.5, 1.5, 0.3), V3::new(0.8, 0.2, -0.6));
        let eps = 1e-6;
        let x = |t: f64| {
            // First order is enough for a central difference at t = 0.
            let r = axis_angle(&v.angular.normalize(), v.angular.norm() * t);
            Transform::new(r, v.linear * t)
        };
        let dm = (x(eps).act_motion(&m) - x(-eps).act_motion(&m)) * (0.5 / eps);
        assert!((dm - v.cross(&m)).to_vector().norm() < 1e-8);
        let df = (x(eps).act_force(&f) - x(-eps).act_force(&f)) * (0.5 / eps);
        assert!((df - v.cross_force(&f)).to_vector().norm() < 1e-8);
        // And the duality (v ×* f)·m = −f·(v ×ₘ m).
        assert!((v.cross_force(&f).dot_m(&m) + v.cross(&m).dot(&f)).abs() < 1e-13);
    }

    impl Force {
        fn dot_m(&self, m: &Motion) -> f64 {
            m.dot(self)
        }
    }

    fn body() -> Inertia {
        let ic = M3::new(0.4, 0.05, -0.02, 0.05, 0.3, 0.01, -0.02, 0.01, 0.5);
        Inertia::new(2.5, V3::new(0.1, -0.2, 0.3), ic)
    }

    #[test]
    fn inertia_keeps_mass_com_and_centroidal_inertia() {
        let i = body();
        assert!((i.com() - V3::new(0.1, -0.2, 0.3)).norm() < 1e-15);
        let ic = M3::new(0.4, 0.05, -0.02, 0.05, 0.3, 0.01, -0.02, 0.01, 0.5);
        assert!((i.inertia_com() - ic).norm() < 1e-14);
    }

    #[test]
    fn kinetic_energy_is_that_of_the_centre_of_mass_plus_rotation() {
        let i = body();
        let v = Motion::new(V3::new(0.3, -0.1, 0.4), V3::new(0.2, 0.9, -0.5));
        let vc = v.linear + v.angular.cross(&i.com());
        let t = 0.5 * i.mass() * vc.norm_squared()
            + 0.5 * v.angular.dot(&(i.inertia_com() * v.angular));
        assert!((i.kinetic_energy(&v) - t).abs() < 1e-13);
    }

    #[test]
    fn transformed_inertia_is_the_congruence_by_the_motion_transform() {
        let i = body();
        let x = tf();
        // Energy is frame-independent: vᵀ I_b v = (X v)ᵀ I_a (X v).
        let v = Motion::new(V3::new(0.3, -0.1, 0.4), V3::new(0.2, 0.9, -0.5));
        let ia = i.transformed(&x);
        assert!((ia.kinetic_energy(&x.act_motion(&v)) - i.kinetic_energy(&v)).abs() < 1e-13);
        // And as matrices: I_b = Xᵀ I_a X with X = motion matrix of aMb.
        let xm = motion_matrix(&x);
        let back = xm.transpose() * ia.matrix() * xm;
        assert!((back - i.matrix()).norm() < 1e-12);
        assert!((ia.com() - x.transform_point(&i.com())).norm() < 1e-14);
    }
}
