//! Inverse dynamics (RNEA), the bias and gravity vectors, the mass matrix (CRBA), energies and
//! momenta. Gravity enters as an upward acceleration g of the world (Featherstone's trick), so
//! one pass serves every case.

use nalgebra::{DMatrix, DVector};

use crate::algebra::{Force, Motion, V3};
use crate::data::Data;
use crate::error::SpatialError;
use crate::joint;
use crate::kinematics::base_twist;
use crate::model::{Model, Motion1, WORLD};

/// The world's fictitious acceleration that stands for gravity g along −z.
#[inline(always)]
pub(crate) fn world_acceleration(g: f64) -> Motion {
    Motion::new(V3::new(0.0, 0.0, g), V3::zeros())
}

impl Model {
    /// Inverse dynamics τ = M(q) a + h(q, v) into `d.tau` (nv values; on a free-flyer the first
    /// six are the wrench on the base, `[f; n]` in the base frame).
    #[doc(alias = "rnea")]
    pub fn inverse_dynamics<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<&'d DVector<f64>, SpatialError> {
        self.check_q(q)?;
        self.check_vec("v", v, self.nv)?;
        self.check_vec("a", a, self.nv)?;
        self.rnea_unchecked(d, q, Some(v), Some(a), self.gravity());
        Ok(&d.tau)
    }

    /// Bias h(q, v) = C(q, v) v + G(q): RNEA with zero acceleration, into `d.tau`.
    #[doc(alias = "nonlinear_effects")]
    pub fn bias<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        v: &[f64],
    ) -> Result<&'d DVector<f64>, SpatialError> {
        self.check_q(q)?;
        self.check_vec("v", v, self.nv)?;
        self.rnea_unchecked(d, q, Some(v), None, self.gravity());
        Ok(&d.tau)
    }

    /// G(q) per unit of gravity, ∂G/∂g (in v coordinates), into `d.tau`: gravity torques are
    /// linear in g, so g times this is G(q) under any gravity g along −z, whatever the model's
    /// own (what a controller's ground model computes).
    pub fn gravity_regressor<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d DVector<f64>, SpatialError> {
        self.check_q(q)?;
        self.rnea_unchecked(d, q, None, None, 1.0);
        Ok(&d.tau)
    }

    /// Gravity vector G(q) = ∂V/∂q (in v coordinates), into `d.tau`.
    pub fn gravity_vector<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d DVector<f64>, SpatialError> {
        self.check_q(q)?;
        self.rnea_unchecked(d, q, None, None, self.gravity());
        Ok(&d.tau)
    }

    /// RNEA with optional velocity and acceleration (absent = zero) under gravity `g`.
    pub(crate) fn rnea_unchecked(
        &self,
        d: &mut Data,
        q: &[f64],
        v: Option<&[f64]>,
        a: Option<&[f64]>,
        g: f64,
    ) {
        match v {
            Some(v) => self.rnea_forward::<true>(d, q, v, a, g),
            None => self.rnea_forward::<false>(d, q, &[], a, g),
        }
        for (i, h) in self.hot.iter().enumerate().rev() {
            let f = d.f[i];
            match h.motion {
                Motion1::FreeFlyer => {
                    let t = f.to_vector();
                    d.tau.rows_mut(h.iv, 6).copy_from(&t);
                }
                m => d.tau[h.iv] = joint::project(&m, &f),
            }
            if h.parent != WORLD {
                let fp = d.li_m_i[i].act_force(&f);
                d.f[h.parent] += fp;
            }
        }
    }

    /// The outward pass: placements, twists and accelerations in the joint frames, and each
    /// body's force. A 1-DOF joint's motion is one coordinate of its frame (its axis is z), so
    /// S q̇ and the bias v × S q̇ are written out (`joint::add_rate`, `joint::bias`); without
    /// velocities (`MOVING` false: gravity alone, or zero rates) every velocity term vanishes.
    /// Both give the general products' numbers: the terms dropped are exact zeros.
    fn rnea_forward<const MOVING: bool>(
        &self,
        d: &mut Data,
        q: &[f64],
        v: &[f64],
        a: Option<&[f64]>,
        g: f64,
    ) {
        let aw = world_acceleration(g);
        for (i, h) in self.hot.iter().enumerate() {
            let x = joint::placement(h, q);
            d.li_m_i[i] = x;
            let (vp, ap) = if h.parent == WORLD {
                (Motion::ZERO, aw)
            } else {
                (d.v[h.parent], d.a[h.parent])
            };
            let (vi, ai) = match h.motion {
                Motion1::FreeFlyer => {
                    let vb = if MOVING {
                        base_twist(v, h.iv)
                    } else {
                        Motion::ZERO
                    };
                    let ab = a.map_or(Motion::ZERO, |a| base_twist(a, h.iv));
                    (vb, x.act_inv_motion(&ap) + ab)
                }
                m => {
                    let mut ai = x.act_inv_motion(&ap);
                    if let Some(a) = a {
                        joint::add_rate(&m, &mut ai, a[h.iv]);
                    }
                    if MOVING {
                        let mut vi = x.act_inv_motion(&vp);
                        let qd = v[h.iv];
                        joint::add_rate(&m, &mut vi, qd);
                        joint::add_bias(&m, &mut ai, &vi, qd);
                        (vi, ai)
                    } else {
                        (Motion::ZERO, ai)
                    }
                }
            };
            d.v[i] = vi;
            d.a[i] = ai;
            let inertia = &h.inertia;
            d.f[i] = if MOVING {
                inertia.apply(&ai) + vi.cross_force(&inertia.apply(&vi))
            } else {
                inertia.apply(&ai)
            };
        }
    }

    /// Mass matrix M(q) by the composite rigid-body algorithm, into `d.mass_matrix` (symmetric,
    /// both triangles written).
    #[doc(alias = "crba")]
    pub fn mass_matrix<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d DMatrix<f64>, SpatialError> {
        self.check_q(q)?;
        self.crba_unchecked(d, q);
        Ok(&d.mass_matrix)
    }

    pub(crate) fn crba_unchecked(&self, d: &mut Data, q: &[f64]) {
        for (i, h) in self.hot.iter().enumerate() {
            d.li_m_i[i] = joint::placement(h, q);
            d.ycrb[i] = h.inertia;
        }
        let m = &mut d.mass_matrix;
        for (i, h) in self.hot.iter().enumerate().rev() {
            let yc = d.ycrb[i];
            match h.motion {
                Motion1::FreeFlyer => {
                    // The base is the root: its block is its composite inertia.
                    m.view_mut((h.iv, h.iv), (6, 6)).copy_from(&yc.matrix());
                }
                mo => {
                    let mut f = yc.apply(&joint::unit(&mo));
                    m[(h.iv, h.iv)] = joint::project(&mo, &f);
                    let mut j = i;
                    while self.hot[j].parent != WORLD {
                        f = d.li_m_i[j].act_force(&f);
                        j = self.hot[j].parent;
                        let hj = &self.hot[j];
                        write_column_block(m, hj.motion, hj.iv, h.iv, &f);
                    }
                }
            }
            if h.parent != WORLD {
                let moved = yc.transformed(&d.li_m_i[i]);
                d.ycrb[h.parent] += moved;
            }
        }
    }

    /// Kinetic energy ½ Σ vᵢᵀ Iᵢ vᵢ from the body twists (not from M).
    pub fn kinetic_energy(&self, d: &mut Data, q: &[f64], v: &[f64]) -> Result<f64, SpatialError> {
        self.check_q(q)?;
        self.check_vec("v", v, self.nv)?;
        self.velocities(d, q, v);
        Ok(self
            .hot
            .iter()
            .zip(&d.v)
            .map(|(h, vi)| h.inertia.kinetic_energy(vi))
            // From +0: with no moving body the energy is 0, not Rust's empty sum -0.
            .fold(0.0, |a, e| a + e))
    }

    /// Potential energy Σ m g z_c, zero at z = 0 (zero without gravity).
    pub fn potential_energy(&self, d: &mut Data, q: &[f64]) -> Result<f64, SpatialError> {
        let c = self.center_of_mass(d, q)?;
        Ok(self.total_mass * self.gravity() * c.z)
    }

    /// Spatial momentum of the whole system about the world origin, world axes: `linear` is
    /// Σ m v_c, `angular` is Σ (c × m v_c + I_c ω).
    pub fn momentum(&self, d: &mut Data, q: &[f64], v: &[f64]) -> Result<Force, SpatialError> {
        self.check_q(q)?;
        self.check_vec("v", v, self.nv)?;
        self.velocities(d, q, v);
        let mut total = Force::ZERO;
        for ((h, vi), o) in self.hot.iter().zip(&d.v).zip(&d.o_m_i) {
            total += o.act_force(&h.inertia.apply(vi));
        }
        Ok(total)
    }
}

/// `M[rows of joint j, column c] = S_jᵀ f` and the symmetric entries.
#[inline(always)]
fn write_column_block(m: &mut DMatrix<f64>, motion: Motion1, row: usize, col: usize, f: &Force) {
    match motion {
        Motion1::FreeFlyer => {
            let t = f.to_vector();
            for k in 0..6 {
                m[(row + k, col)] = t[k];
                m[(col, row + k)] = t[k];
            }
        }
        mo => {
            let x = joint::project(&mo, f);
            m[(row, col)] = x;
            m[(col, row)] = x;
        }
    }
}
