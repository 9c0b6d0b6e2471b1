//! The plain data the derivative passes keep per body and per velocity coordinate (in [`Data`],
//! allocated once).
//!
//! [`Data`]: crate::Data

use crate::algebra::{Force, M3, Motion, V3, cross, mtv, mv};
use crate::articulated::{ArticulatedInertia, Sym3};

/// A body's share of the derivative passes, then (after the backward pass reaches it) its
/// subtree's: rigid inertia (mass, first moment, rotational inertia about the reference origin),
/// linear momentum and the 3 × 3 block B₂₂ of B (see the module header), and the force f.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct DerivBody {
    pub(crate) m: f64,
    pub(crate) p: V3,
    pub(crate) io: Sym3,
    pub(crate) hl: V3,
    pub(crate) b22: M3,
    pub(crate) f: Force,
}

impl DerivBody {
    /// Take the rigid inertia of `ia` (a rigid body's, as the ABA's forward pass makes it).
    #[inline(always)]
    pub(crate) fn set_inertia(&mut self, ia: &ArticulatedInertia) {
        self.m = ia.a.xx;
        self.p = V3::new(ia.b.m23, ia.b.m31, ia.b.m12);
        self.io = ia.c;
    }

    /// `Y x` (a momentum from a motion).
    #[inline(always)]
    pub(crate) fn inertia(&self, x: &Motion) -> Force {
        Force {
            linear: x.linear * self.m - cross(&self.p, &x.angular),
            angular: self.io.mul(&x.angular) + cross(&self.p, &x.linear),
        }
    }

    /// `B x`: only the angular part of x enters.
    #[inline(always)]
    pub(crate) fn b(&self, x: &Motion) -> Force {
        Force {
            linear: cross(&self.hl, &x.angular) * -2.0,
            angular: mv(&self.b22, &x.angular),
        }
    }

    /// The angular part of `Bᵀ s` (its linear part is zero).
    #[inline(always)]
    pub(crate) fn b_transpose(&self, s: &Motion) -> V3 {
        cross(&self.hl, &s.linear) * 2.0 + mtv(&self.b22, &s.angular)
    }

    /// The momentum slot (the force's, unused outside the RNEA derivatives).
    pub(crate) fn set_momentum(&mut self, h: Force) {
        self.f = h;
    }

    pub(crate) fn momentum(&self) -> Force {
        self.f
    }

    /// Add another body's inertia and momentum (the generalized Jacobian's derivative).
    pub(crate) fn add_rigid(&mut self, o: &DerivBody) {
        self.m += o.m;
        self.p += o.p;
        self.io.add_assign(&o.io);
        self.f += o.f;
    }

    #[inline(always)]
    pub(crate) fn add(&mut self, o: &DerivBody) {
        self.m += o.m;
        self.p += o.p;
        self.io.add_assign(&o.io);
        self.hl += o.hl;
        self.b22 += o.b22;
        self.f += o.f;
    }
}

/// One velocity coordinate k: its column S_k in the reference frame and dV_k, dA_k, dAv_k, and
/// the same packed for the backward pass's dot products: `q = [dA_k; ω(dV_k); 0]` and
/// `v = [dAv_k; ω(S_k); 0]` against a row `[Yc S_r; ω(Bcᵀ S_r); 0]`, and `s6 = S_k`.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct DerivColumn {
    pub(crate) s: Motion,
    pub(crate) dv: Motion,
    pub(crate) da: Motion,
    pub(crate) dav: Motion,
    pub(crate) q: [f64; 10],
    pub(crate) v: [f64; 10],
    pub(crate) s6: [f64; 6],
}

impl DerivColumn {
    #[inline(always)]
    pub(crate) fn new(s: Motion, dv: Motion, da: Motion, dav: Motion) -> DerivColumn {
        let pack = |m: &Motion, w: &V3| {
            let (l, a) = (&m.linear, &m.angular);
            [l.x, l.y, l.z, a.x, a.y, a.z, w.x, w.y, w.z, 0.0]
        };
        DerivColumn {
            s,
            dv,
            da,
            dav,
            q: pack(&da, &dv.angular),
            v: pack(&dav, &s.angular),
            s6: six(&s.linear, &s.angular),
        }
    }
}

/// A spatial vector's six numbers, linear part first.
#[inline(always)]
pub(crate) fn six(l: &V3, a: &V3) -> [f64; 6] {
    [l.x, l.y, l.z, a.x, a.y, a.z]
}
