//! Articulated-body inertias for the ABA, kept in one reference frame for the whole tree (the
//! world, or a free-flyer's base frame) so that a child's inertia adds into its parent's without
//! a 6 × 6 change of frame. Symmetric 3 × 3 blocks are stored by their six entries.

use crate::algebra::{Force, Inertia, M3, Motion, Transform, V3, cross, mtv, mv};

/// A symmetric 3 × 3 matrix by its six distinct entries.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Sym3 {
    pub xx: f64,
    pub yy: f64,
    pub zz: f64,
    pub xy: f64,
    pub xz: f64,
    pub yz: f64,
}

impl Sym3 {
    #[inline(always)]
    pub fn mul(&self, v: &V3) -> V3 {
        V3::new(
            self.xx * v.x + self.xy * v.y + self.xz * v.z,
            self.xy * v.x + self.yy * v.y + self.yz * v.z,
            self.xz * v.x + self.yz * v.y + self.zz * v.z,
        )
    }

    /// `R S Rᵀ`.
    #[inline(always)]
    pub fn rotated(&self, r: &M3) -> Sym3 {
        // Rows of R, rows of T = R S (S symmetric: row a of T is S times row a of R), then
        // entries (a, b) = T_a · R_b.
        let (r0, r1, r2) = (
            V3::new(r.m11, r.m12, r.m13),
            V3::new(r.m21, r.m22, r.m23),
            V3::new(r.m31, r.m32, r.m33),
        );
        let (t0, t1, t2) = (self.mul(&r0), self.mul(&r1), self.mul(&r2));
        Sym3 {
            xx: t0.dot(&r0),
            yy: t1.dot(&r1),
            zz: t2.dot(&r2),
            xy: t0.dot(&r1),
            xz: t0.dot(&r2),
            yz: t1.dot(&r2),
        }
    }

    /// `self −= s · u uᵀ`.
    #[inline(always)]
    pub fn sub_outer(&mut self, u: &V3, s: f64) {
        let w = u * s;
        self.xx -= w.x * u.x;
        self.yy -= w.y * u.y;
        self.zz -= w.z * u.z;
        self.xy -= w.x * u.y;
        self.xz -= w.x * u.z;
        self.yz -= w.y * u.z;
    }

    #[inline(always)]
    pub fn add_assign(&mut self, o: &Sym3) {
        self.xx += o.xx;
        self.yy += o.yy;
        self.zz += o.zz;
        self.xy += o.xy;
        self.xz += o.xz;
        self.yz += o.yz;
    }

    /// The symmetric part of `m`.
    pub fn from_matrix(m: &M3) -> Sym3 {
        Sym3 {
            xx: m[(0, 0)],
            yy: m[(1, 1)],
            zz: m[(2, 2)],
            xy: 0.5 * (m[(0, 1)] + m[(1, 0)]),
            xz: 0.5 * (m[(0, 2)] + m[(2, 0)]),
            yz: 0.5 * (m[(1, 2)] + m[(2, 1)]),
        }
    }

    #[cfg(test)]
    pub fn matrix(&self) -> M3 {
        M3::new(
            self.xx, self.xy, self.xz, self.xy, self.yy, self.yz, self.xz, self.yz, self.zz,
        )
    }
}

/// A symmetric 6 × 6 inertia in blocks: `f = A v + B ω`, `n = Bᵀ v + C ω`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ArticulatedInertia {
    pub a: Sym3,
    pub b: M3,
    pub c: Sym3,
}

impl ArticulatedInertia {
    /// A rigid body's inertia, given in its own frame b, expressed in the reference frame r
    /// where `x = rMb`: mass m, first moment h' = R h + m t and, about r's origin,
    /// I' = R I Rᵀ − (t h_Rᵀ + h_R tᵀ − 2 (h_R·t) 1) − m (t tᵀ − |t|² 1) with h_R = R h.
    /// A rigid body's inertia in its own frame (no change of frame).
    #[inline(always)]
    pub fn rigid_local(inertia: &Inertia) -> ArticulatedInertia {
        let m = inertia.mass();
        let h = inertia.first_moment();
        ArticulatedInertia {
            a: Sym3 {
                xx: m,
                yy: m,
                zz: m,
                ..Sym3::default()
            },
            b: M3::new(0.0, h.z, -h.y, -h.z, 0.0, h.x, h.y, -h.x, 0.0),
            c: Sym3::from_matrix(&inertia.origin_inertia()),
        }
    }

    /// The same from mass m, centre of mass c and centroidal inertia I_c (frame b): with
    /// c' = R c + t, I' = R I_c Rᵀ + m (|c'|² 1 − c' c'ᵀ) and h' = m c'.
    #[inline(always)]
    pub fn rigid_centroidal(m: f64, com: &V3, ic: &Sym3, x: &Transform) -> ArticulatedInertia {
        let c1 = mv(&x.rotation, com) + x.translation;
        let mc = c1 * m;
        let mut c = ic.rotated(&x.rotation);
        c.xx += mc.y * c1.y + mc.z * c1.z;
        c.yy += mc.x * c1.x + mc.z * c1.z;
        c.zz += mc.x * c1.x + mc.y * c1.y;
        c.xy -= mc.x * c1.y;
        c.xz -= mc.x * c1.z;
        c.yz -= mc.y * c1.z;
        ArticulatedInertia {
            a: Sym3 {
                xx: m,
                yy: m,
                zz: m,
                ..Sym3::default()
            },
            b: M3::new(0.0, mc.z, -mc.y, -mc.z, 0.0, mc.x, mc.y, -mc.x, 0.0),
            c,
        }
    }

    #[inline(always)]
    #[cfg(test)]
    pub fn rigid(inertia: &Inertia, x: &Transform) -> ArticulatedInertia {
        let (r, t) = (&x.rotation, &x.translation);
        let m = inertia.mass();
        let hr = mv(r, &inertia.first_moment());
        let mut c = Sym3::from_matrix(&inertia.origin_inertia()).rotated(r);
        let diag = 2.0 * hr.dot(t) + m * t.norm_squared();
        let mt = t * m;
        c.xx += diag - 2.0 * t.x * hr.x - mt.x * t.x;
        c.yy += diag - 2.0 * t.y * hr.y - mt.y * t.y;
        c.zz += diag - 2.0 * t.z * hr.z - mt.z * t.z;
        c.xy -= t.x * hr.y + hr.x * t.y + mt.x * t.y;
        c.xz -= t.x * hr.z + hr.x * t.z + mt.x * t.z;
        c.yz -= t.y * hr.z + hr.y * t.z + mt.y * t.z;
        let h = hr + mt;
        ArticulatedInertia {
            a: Sym3 {
                xx: m,
                yy: m,
                zz: m,
                ..Sym3::default()
            },
            b: M3::new(0.0, h.z, -h.y, -h.z, 0.0, h.x, h.y, -h.x, 0.0),
            c,
        }
    }

    /// `I v` while `self` is still a rigid body's inertia (from [`ArticulatedInertia::rigid`]):
    /// A = m 1 and B = −[h], so `f = m v − h × ω`, `n = C ω + h × v`.
    #[inline(always)]
    pub fn apply_rigid(&self, v: &Motion) -> Force {
        let m = self.a.xx;
        let b = &self.b;
        let h = V3::new(b.m23, b.m31, b.m12);
        Force {
            linear: v.linear * m - cross(&h, &v.angular),
            angular: self.c.mul(&v.angular) + cross(&h, &v.linear),
        }
    }

    #[inline(always)]
    pub fn apply(&self, m: &Motion) -> Force {
        Force {
            linear: self.a.mul(&m.linear) + mv(&self.b, &m.angular),
            angular: mtv(&self.b, &m.linear) + self.c.mul(&m.angular),
        }
    }

    #[inline(always)]
    pub fn add_assign(&mut self, o: &ArticulatedInertia) {
        self.a.add_assign(&o.a);
        self.b += o.b;
        self.c.add_assign(&o.c);
    }

    /// `self −= u uᵀ / d` for the force-like column u, given 1/d.
    #[inline(always)]
    pub fn sub_rank_one(&mut self, u: &Force, inv_d: f64) {
        self.a.sub_outer(&u.linear, inv_d);
        let (l, w) = (u.linear * inv_d, &u.angular);
        let b = &mut self.b;
        b.m11 -= l.x * w.x;
        b.m12 -= l.x * w.y;
        b.m13 -= l.x * w.z;
        b.m21 -= l.y * w.x;
        b.m22 -= l.y * w.y;
        b.m23 -= l.y * w.z;
        b.m31 -= l.z * w.x;
        b.m32 -= l.z * w.y;
        b.m33 -= l.z * w.z;
        self.c.sub_outer(&u.angular, inv_d);
    }

    /// Solve `self · a = b` by LDLᵀ on the lower triangle; `None` when a pivot is not
    /// positive (a singular or non-finite inertia).
    #[inline(always)]
    pub fn solve(&self, b: &Force) -> Option<Motion> {
        // The factors and the substitution in one place (the ABA's path): as fast as it was
        // before the factors could be kept.
        let mut f = self.lower();
        let inv_d = ldlt6_factor(&mut f)?;
        let mut x = [
            b.linear.x,
            b.linear.y,
            b.linear.z,
            b.angular.x,
            b.angular.y,
            b.angular.z,
        ];
        ldlt6_substitute(&f, &inv_d, &mut x);
        Some(Motion::new(
            V3::new(x[0], x[1], x[2]),
            V3::new(x[3], x[4], x[5]),
        ))
    }

    /// The LDLᵀ factors of the lower triangle, to solve for several right-hand sides; `None`
    /// when a pivot is not positive.
    #[inline(always)]
    pub fn factor(&self) -> Option<Ldlt6> {
        let mut m = self.lower();
        let inv_d = ldlt6_factor(&mut m)?;
        Some(Ldlt6 { l: m, inv_d })
    }

    /// The lower triangle as rows: [A; Bᵀ | C].
    #[inline(always)]
    fn lower(&self) -> [[f64; 6]; 6] {
        let (a, bb, c) = (&self.a, &self.b, &self.c);
        [
            [a.xx, 0.0, 0.0, 0.0, 0.0, 0.0],
            [a.xy, a.yy, 0.0, 0.0, 0.0, 0.0],
            [a.xz, a.yz, a.zz, 0.0, 0.0, 0.0],
            [bb.m11, bb.m21, bb.m31, c.xx, 0.0, 0.0],
            [bb.m12, bb.m22, bb.m32, c.xy, c.yy, 0.0],
            [bb.m13, bb.m23, bb.m33, c.xz, c.yz, c.zz],
        ]
    }

    #[cfg(test)]
    pub fn matrix(&self) -> nalgebra::Matrix6<f64> {
        let mut m = nalgebra::Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.a.matrix());
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&self.b);
        m.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&self.b.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.c.matrix());
        m
    }
}

/// The factors of a symmetric 6 × 6 matrix: unit lower triangle L (below the diagonal of `l`)
/// and 1/D.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Ldlt6 {
    l: [[f64; 6]; 6],
    inv_d: [f64; 6],
}

impl Ldlt6 {
    /// `x` with L D Lᵀ x = b.
    #[inline(always)]
    pub fn solve(&self, b: &Force) -> Motion {
        let mut x = [
            b.linear.x,
            b.linear.y,
            b.linear.z,
            b.angular.x,
            b.angular.y,
            b.angular.z,
        ];
        ldlt6_substitute(&self.l, &self.inv_d, &mut x);
        Motion::new(V3::new(x[0], x[1], x[2]), V3::new(x[3], x[4], x[5]))
    }
}

/// LDLᵀ of the lower triangle of `m` in place; 1/D, or `None` when a pivot is not positive.
/// Written with indices: the rows and columns of a factorisation are the clearest names.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn ldlt6_factor(m: &mut [[f64; 6]; 6]) -> Option<[f64; 6]> {
    let mut inv_d = [0.0; 6];
    for j in 0..6 {
        let mut w = [0.0; 6];
        let mut d = m[j][j];
        for k in 0..j {
            w[k] = m[j][k] * m[k][k];
            d -= m[j][k] * w[k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        m[j][j] = d;
        inv_d[j] = 1.0 / d;
        for i in j + 1..6 {
            let mut s = m[i][j];
            for k in 0..j {
                s -= m[i][k] * w[k];
            }
            m[i][j] = s * inv_d[j];
        }
    }
    Some(inv_d)
}

/// `x ← (L D Lᵀ)⁻¹ x` from the factors of [`ldlt6_factor`].
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn ldlt6_substitute(m: &[[f64; 6]; 6], inv_d: &[f64; 6], x: &mut [f64; 6]) {
    for i in 0..6 {
        for k in 0..i {
            x[i] -= m[i][k] * x[k];
        }
    }
    for i in 0..6 {
        x[i] *= inv_d[i];
    }
    for i in (0..6).rev() {
        for k in i + 1..6 {
            x[i] -= m[k][i] * x[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rigid_inertia_in_another_frame_is_the_transformed_inertia() {
        let ic = M3::new(0.4, 0.05, -0.02, 0.05, 0.3, 0.01, -0.02, 0.01, 0.5);
        let i = Inertia::new(2.5, V3::new(0.1, -0.2, 0.3), ic);
        let x = Transform::from_xyz_rpy([0.3, -1.2, 0.7], [0.4, -0.9, 2.1]);
        let art = ArticulatedInertia::rigid(&i, &x);
        assert!((art.matrix() - i.transformed(&x).matrix()).norm() < 1e-13);
        let ics = Sym3::from_matrix(&i.inertia_com());
        let cen = ArticulatedInertia::rigid_centroidal(i.mass(), &i.com(), &ics, &x);
        assert!((cen.matrix() - art.matrix()).norm() < 1e-13);
        let local = ArticulatedInertia::rigid_local(&i);
        assert!((local.matrix() - i.matrix()).norm() < 1e-15);
        let m = Motion::new(V3::new(0.3, -0.1, 0.4), V3::new(0.2, 0.9, -0.5));
        assert!((art.apply_rigid(&m) - art.apply(&m)).to_vector().norm() < 1e-14);
        let s = Sym3::from_matrix(&ic);
        let r = x.rotation;
        assert!((s.rotated(&r).matrix() - r * ic * r.transpose()).norm() < 1e-15);
    }

    #[test]
    fn rank_one_update_and_apply_match_the_matrix_form() {
        let i = Inertia::new(1.5, V3::new(0.2, 0.1, -0.1), M3::identity() * 0.2);
        let mut art = ArticulatedInertia::rigid(&i, &Transform::IDENTITY);
        let u = Force::new(V3::new(0.1, 0.2, 0.3), V3::new(-0.2, 0.1, 0.05));
        let before = art.matrix();
        art.sub_rank_one(&u, 0.5);
        let uv = u.to_vector();
        assert!((art.matrix() - (before - uv * uv.transpose() * 0.5)).norm() < 1e-15);
        let m = Motion::new(V3::new(0.3, -0.1, 0.4), V3::new(0.2, 0.9, -0.5));
        let f = art.apply(&m).to_vector();
        assert!((f - art.matrix() * m.to_vector()).norm() < 1e-15);
        // solve inverts apply; a singular inertia has no solution.
        let back = art.solve(&art.apply(&m)).unwrap();
        assert!((back - m).to_vector().norm() < 1e-12);
        assert!(ArticulatedInertia::default().solve(&u).is_none());
    }
}
