//! Forward kinematics of joints and frames, frame Jacobians (Pinocchio's LOCAL_WORLD_ALIGNED),
//! frame velocities, the centre of mass, and the generalized Jacobian of a free-flyer.

use nalgebra::{DMatrix, Matrix6, Vector6};

use crate::algebra::{Motion, Transform, V3};
use crate::data::Data;
use crate::error::SpatialError;
use crate::joint;
use crate::model::{Model, Motion1, WORLD};

impl Model {
    /// Length and finiteness of an argument.
    pub(crate) fn check_vec(
        &self,
        what: &'static str,
        x: &[f64],
        expected: usize,
    ) -> Result<(), SpatialError> {
        if x.len() != expected {
            return Err(SpatialError::Dimension {
                what,
                expected,
                got: x.len(),
            });
        }
        match x.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(SpatialError::NotFinite {
                what,
                index,
                value: x[index],
            }),
            None => Ok(()),
        }
    }

    /// A configuration: nq finite values, a non-zero base quaternion on a free-flyer.
    pub(crate) fn check_q(&self, q: &[f64]) -> Result<(), SpatialError> {
        self.check_vec("q", q, self.nq)?;
        if self.base.is_free() {
            let quaternion = [q[3], q[4], q[5], q[6]];
            let n2: f64 = quaternion.iter().map(|x| x * x).sum();
            if !(n2 > 1e-18 && n2.is_finite()) {
                return Err(SpatialError::ZeroQuaternion { quaternion });
            }
        }
        Ok(())
    }

    /// Joint placements, parent-relative and in the world.
    pub(crate) fn placements(&self, d: &mut Data, q: &[f64]) {
        for (i, h) in self.hot.iter().enumerate() {
            let x = joint::placement(h, q);
            d.li_m_i[i] = x;
            d.o_m_i[i] = if h.parent == WORLD {
                x
            } else {
                d.o_m_i[h.parent] * x
            };
        }
    }

    /// Placements and body twists (body frames).
    pub(crate) fn velocities(&self, d: &mut Data, q: &[f64], v: &[f64]) {
        for (i, h) in self.hot.iter().enumerate() {
            let x = joint::placement(h, q);
            d.li_m_i[i] = x;
            let (o, vp) = if h.parent == WORLD {
                (x, Motion::ZERO)
            } else {
                (d.o_m_i[h.parent] * x, d.v[h.parent])
            };
            d.o_m_i[i] = o;
            d.v[i] = match h.motion {
                Motion1::FreeFlyer => base_twist(v, h.iv),
                m => x.act_inv_motion(&vp) + joint::motion(&m, v[h.iv]),
            };
        }
    }

    /// World placements of every joint frame (the frame of the link it moves) at `q`.
    pub fn forward_kinematics<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d [Transform], SpatialError> {
        self.check_q(q)?;
        self.placements(d, q);
        for ((out, o), a) in d.o_m_joint.iter_mut().zip(&d.o_m_i).zip(&self.align) {
            *out = Transform::new(o.rotation * a.transpose(), o.translation);
        }
        Ok(&d.o_m_joint)
    }

    /// World placements of every frame (every link) at `q`.
    pub fn frame_placements<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d [Transform], SpatialError> {
        self.check_q(q)?;
        self.placements(d, q);
        self.update_frames(d);
        Ok(&d.o_m_f)
    }

    fn update_frames(&self, d: &mut Data) {
        for ((f, x), out) in self
            .frames
            .iter()
            .zip(&self.frame_in_joint)
            .zip(d.o_m_f.iter_mut())
        {
            *out = match f.parent {
                Some(j) => d.o_m_i[j] * *x,
                None => *x,
            };
        }
    }

    /// World placement of one frame at `q`.
    pub fn frame_placement(
        &self,
        d: &mut Data,
        q: &[f64],
        frame: usize,
    ) -> Result<Transform, SpatialError> {
        let f = self.check_frame(frame)?;
        self.check_q(q)?;
        self.placements(d, q);
        let x = self.frame_in_joint[frame];
        Ok(match f.parent {
            Some(j) => d.o_m_i[j] * x,
            None => x,
        })
    }

    /// Twist of a frame in LOCAL_WORLD_ALIGNED form: the velocity of the frame's origin and its
    /// angular velocity, both in world axes.
    pub fn frame_velocity(
        &self,
        d: &mut Data,
        q: &[f64],
        v: &[f64],
        frame: usize,
    ) -> Result<Motion, SpatialError> {
        let f = self.check_frame(frame)?;
        self.check_q(q)?;
        self.check_vec("v", v, self.nv)?;
        self.velocities(d, q, v);
        let Some(j) = f.parent else {
            return Ok(Motion::ZERO);
        };
        let o = d.o_m_i[j];
        let w = o.rotation * d.v[j].angular;
        let offset = self.frame_in_joint[frame].translation;
        let lin = o.rotation * (d.v[j].linear + d.v[j].angular.cross(&offset));
        Ok(Motion::new(lin, w))
    }

    /// Jacobian of a frame, 6 × nv, Pinocchio's LOCAL_WORLD_ALIGNED: rows 0–2 map v to the
    /// velocity of the frame's origin, rows 3–5 to its angular velocity, both in world axes. On
    /// a free-flyer the first six columns act on the base twist in the base frame.
    pub fn frame_jacobian<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        frame: usize,
    ) -> Result<&'d DMatrix<f64>, SpatialError> {
        let f = self.check_frame(frame)?;
        self.check_q(q)?;
        self.placements(d, q);
        let (parent, placement) = (f.parent, self.frame_in_joint[frame]);
        self.fill_jacobian(d, parent, &placement);
        Ok(&d.jacobian)
    }

    /// Columns of every joint between the world and joint `parent`, at the frame's origin.
    fn fill_jacobian(&self, d: &mut Data, parent: Option<usize>, placement: &Transform) {
        d.jacobian.fill(0.0);
        let Some(mut j) = parent else {
            return;
        };
        let p = (d.o_m_i[j] * *placement).translation;
        loop {
            let h = &self.hot[j];
            let o = d.o_m_i[j];
            let r = p - o.translation;
            match h.motion {
                Motion1::FreeFlyer => {
                    for k in 0..6 {
                        let mut e = Motion::ZERO;
                        if k < 3 {
                            e.linear[k] = 1.0;
                        } else {
                            e.angular[k - 3] = 1.0;
                        }
                        let col = point_twist(&o, &e, &r);
                        set_column(&mut d.jacobian, h.iv + k, &col);
                    }
                }
                m => {
                    let col = point_twist(&o, &joint::unit(&m), &r);
                    set_column(&mut d.jacobian, h.iv, &col);
                }
            }
            if h.parent == WORLD {
                return;
            }
            j = h.parent;
        }
    }

    /// Generalized Jacobian J* = J_m − J_b H_b⁻¹ H_bm (6 × n) of a frame on a free-flyer: its
    /// LOCAL_WORLD_ALIGNED twist per joint rate when the total momentum is zero and the base
    /// reacts freely (Umetani–Yoshida). On a fixed base it is the frame Jacobian.
    pub fn generalized_jacobian<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
        frame: usize,
    ) -> Result<&'d DMatrix<f64>, SpatialError> {
        self.frame_jacobian(d, q, frame)?;
        let b = self.base_dofs();
        let n = self.n_actuated();
        if b == 0 {
            d.generalized_jacobian.copy_from(&d.jacobian);
            return Ok(&d.generalized_jacobian);
        }
        self.crba_unchecked(d, q);
        let hb: Matrix6<f64> = d.mass_matrix.fixed_view::<6, 6>(0, 0).into_owned();
        let chol = hb.cholesky().ok_or(SpatialError::NotPositiveDefinite {
            what: "base inertia H_b",
            pivot: 0,
            value: hb[(0, 0)],
        })?;
        let jb: Matrix6<f64> = d.jacobian.fixed_view::<6, 6>(0, 0).into_owned();
        for c in 0..n {
            let hbm: Vector6<f64> = d.mass_matrix.fixed_view::<6, 1>(0, b + c).into_owned();
            let reaction = chol.solve(&hbm);
            let col = d.jacobian.fixed_view::<6, 1>(0, b + c) - jb * reaction;
            d.generalized_jacobian
                .fixed_view_mut::<6, 1>(0, c)
                .copy_from(&col);
        }
        Ok(&d.generalized_jacobian)
    }

    /// Centre of mass of every moving body, world frame (the origin for a massless system).
    pub fn center_of_mass(&self, d: &mut Data, q: &[f64]) -> Result<V3, SpatialError> {
        self.check_q(q)?;
        self.placements(d, q);
        let mut s = V3::zeros();
        for (h, o) in self.hot.iter().zip(&d.o_m_i) {
            s += o.rotation * h.inertia.first_moment() + o.translation * h.inertia.mass();
        }
        Ok(if self.total_mass > 0.0 {
            s / self.total_mass
        } else {
            s
        })
    }
}

/// The free-flyer's twist `[v ω]` from v starting at `iv`.
#[inline(always)]
pub(crate) fn base_twist(v: &[f64], iv: usize) -> Motion {
    Motion::new(
        V3::new(v[iv], v[iv + 1], v[iv + 2]),
        V3::new(v[iv + 3], v[iv + 4], v[iv + 5]),
    )
}

/// A body-frame motion `m` of the frame placed at `o`, as the velocity of the point `o.t + r`
/// and the angular velocity, world axes.
#[inline(always)]
fn point_twist(o: &Transform, m: &Motion, r: &V3) -> Motion {
    let w = o.rotation * m.angular;
    Motion::new(o.rotation * m.linear + w.cross(r), w)
}

fn set_column(j: &mut DMatrix<f64>, c: usize, m: &Motion) {
    for k in 0..3 {
        j[(k, c)] = m.linear[k];
        j[(k + 3, c)] = m.angular[k];
    }
}
