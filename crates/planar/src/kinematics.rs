//! Kinematics: end effector (eq. 1 and 4), its Jacobian over all generalized coordinates, the
//! generalized Jacobian of a free-floating arm, and closed-form 2-link inverse kinematics.

use nalgebra::{DMatrix, Matrix2, Vector2};

use crate::chain::Model;
use crate::data::Data;
use crate::error::ModelError;
use crate::solve::ldlt_solve;

/// Which of the two 2-link inverse-kinematics solutions to take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Elbow {
    /// q2 ≥ 0.
    #[default]
    Positive,
    /// q2 ≤ 0.
    Negative,
}

#[cfg(feature = "serde")]
crate::keyword_serde!(Elbow {
    Positive = "positive",
    Negative = "negative"
});

impl Elbow {
    /// The keyword of the branch in scenario files: `"positive"` or `"negative"`.
    pub fn name(self) -> &'static str {
        match self {
            Elbow::Positive => "positive",
            Elbow::Negative => "negative",
        }
    }
}

impl std::str::FromStr for Elbow {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "positive" => Ok(Elbow::Positive),
            "negative" => Ok(Elbow::Negative),
            other => Err(format!(
                "elbow \"{other}\": expected \"positive\" (q2 >= 0) or \"negative\" (q2 <= 0)"
            )),
        }
    }
}

impl Model {
    /// End-effector position in the world frame, m (on a free base it includes the base's
    /// position and attitude).
    ///
    /// # Errors
    ///
    /// `q` of the wrong length or not finite.
    pub fn end_effector(&self, d: &mut Data, q: &[f64]) -> Result<Vector2<f64>, ModelError> {
        self.check_len("q", q, self.nq())?;
        self.pass(d, q, None);
        Ok(Vector2::new(d.root[0] + d.tip[0], d.root[1] + d.tip[1]))
    }

    /// Jacobian ∂(x, y)/∂q of the end effector over every generalized coordinate (2 × nq),
    /// into `d.jacobian`: columns in m/rad for angles, the identity for (x0, y0) on a free base.
    ///
    /// # Errors
    ///
    /// `q` of the wrong length or not finite.
    pub fn jacobian<'d>(&self, d: &'d mut Data, q: &[f64]) -> Result<&'d DMatrix<f64>, ModelError> {
        self.check_len("q", q, self.nq())?;
        self.pass(d, q, None);
        let t = self.trans_dofs();
        let j = &mut d.jacobian;
        if t == 2 {
            j.fixed_columns_mut::<2>(0).fill_with_identity();
        }
        for (k, p) in d.pivot.iter().enumerate() {
            // ẑ × (tip − p)
            j[(0, t + k)] = -(d.tip[1] - p[1]);
            j[(1, t + k)] = d.tip[0] - p[0];
        }
        Ok(&d.jacobian)
    }

    /// Generalized Jacobian J* = J_m − J_b H_b⁻¹ H_bm (2 × n), into `d.generalized_jacobian`:
    /// end-effector velocity per joint rate when the arm's total momentum is zero and the base
    /// reacts freely (Umetani–Yoshida). On a fixed mount there is no base to react and J* is the
    /// ordinary 2 × n Jacobian. Also leaves J in `d.jacobian` and M in `d.mass_matrix` (M only
    /// on a free mount).
    ///
    /// # Errors
    ///
    /// `q` of the wrong length or not finite; [`ModelError::NotPositiveDefinite`] if the base
    /// block of M cannot be factorised.
    pub fn generalized_jacobian<'d>(
        &self,
        d: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d DMatrix<f64>, ModelError> {
        self.jacobian(d, q)?;
        if !self.mount().is_free() {
            d.generalized_jacobian.copy_from(&d.jacobian);
            return Ok(&d.generalized_jacobian);
        }
        self.fill_mass_matrix(d);
        let (m, jac, jstar) = (&d.mass_matrix, &d.jacobian, &mut d.generalized_jacobian);
        jstar.copy_from(&jac.columns(3, self.n_joints()));
        // H_b, the base block of M, by its lower triangle.
        let hb: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|k| m[(i, k)]));
        for c in 0..self.n_joints() {
            // Base reaction per unit rate of joint c: q̇_b = −H_b⁻¹ H_bm[:, c].
            let mut x = [m[(0, 3 + c)], m[(1, 3 + c)], m[(2, 3 + c)]];
            let mut factor = hb;
            ldlt_solve(&mut factor, &mut x)?;
            for r in 0..2 {
                jstar[(r, c)] -= jac[(r, 0)] * x[0] + jac[(r, 1)] * x[1] + jac[(r, 2)] * x[2];
            }
        }
        Ok(&d.generalized_jacobian)
    }

    /// Closed-form inverse kinematics of a 2-link arm, for a target given relative to joint 1
    /// in the frame where the base attitude is zero. Returns `[q1, q2]` on the chosen branch,
    /// rad, q1 wrapped into (−π, π].
    ///
    /// # Errors
    ///
    /// [`ModelError::IkNeedsTwoLinks`] unless the arm has two links; otherwise as
    /// [`two_link_ik`].
    pub fn inverse_kinematics(
        &self,
        target: Vector2<f64>,
        elbow: Elbow,
    ) -> Result<[f64; 2], ModelError> {
        let links = &self.arm().links;
        if links.len() != 2 {
            return Err(ModelError::IkNeedsTwoLinks { links: links.len() });
        }
        two_link_ik(links[0].length(), links[1].length(), target, elbow)
    }
}

/// Closed-form 2-link inverse kinematics under eq. (1): x = −l1 sin q1 − l2 sin(q1+q2),
/// y = l1 cos q1 + l2 cos(q1+q2). Rotating the frame by −90° (X = y, Y = −x) turns this into the
/// textbook form X = l1 cos q1 + l2 cos(q1+q2), Y = l1 sin q1 + l2 sin(q1+q2).
///
/// `l1`, `l2` are the link lengths (m), `target` the point relative to joint 1 (m). Returns
/// `[q1, q2]` (rad) with q1 wrapped into (−π, π] and q2 in [0, π] or [−π, 0] by `elbow`.
///
/// # Errors
///
/// [`ModelError::Unreachable`] when the target is not finite or lies outside the annulus
/// |l1 − l2| ≤ r ≤ l1 + l2 by more than 1e-12·(l1 + l2) (points within that round-off are
/// moved onto the edge).
pub fn two_link_ik(
    l1: f64,
    l2: f64,
    target: Vector2<f64>,
    elbow: Elbow,
) -> Result<[f64; 2], ModelError> {
    let (x, y) = (target.x, target.y);
    let (xr, yr) = (y, -x);
    let r2 = xr * xr + yr * yr;
    let r = r2.sqrt();
    let (r_min, r_max) = ((l1 - l2).abs(), l1 + l2);
    // Allow round-off at the annulus edges; beyond that the point is unreachable.
    let tol = 1e-12 * r_max;
    if !(x.is_finite() && y.is_finite()) || r > r_max + tol || r < r_min - tol {
        return Err(ModelError::Unreachable {
            x,
            y,
            distance: r,
            r_min,
            r_max,
        });
    }
    let c2 = ((r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let s2_abs = (1.0 - c2 * c2).max(0.0).sqrt();
    let s2 = match elbow {
        Elbow::Positive => s2_abs,
        Elbow::Negative => -s2_abs,
    };
    let q2 = s2.atan2(c2);
    let q1 = yr.atan2(xr) - (l2 * s2).atan2(l1 + l2 * c2);
    Ok([wrap_angle(q1), q2])
}

/// Wrap an angle into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut w = a.rem_euclid(two_pi);
    if w > std::f64::consts::PI {
        w -= two_pi;
    }
    w
}

/// Jacobian ∂(x, y)/∂(q1, q2) of eq. (1) for a 2-link arm of link lengths `l1`, `l2` (m) at
/// joint angles `q` (rad), on a fixed base: rows x and y, m/rad.
pub fn two_link_jacobian(l1: f64, l2: f64, q: [f64; 2]) -> Matrix2<f64> {
    let (s1, c1) = q[0].sin_cos();
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    Matrix2::new(
        -l1 * c1 - l2 * c12,
        -l2 * c12,
        -l1 * s1 - l2 * s12,
        -l2 * s12,
    )
}

/// Joint rates q̇ = J⁻¹ ẋ (rad/s) for a 2-link arm of link lengths `l1`, `l2` (m) at joint
/// angles `q` (rad), for an end-effector velocity `xdot` (m/s).
///
/// # Errors
///
/// [`ModelError::SingularJacobian`] when |sin q2| ≤ 1e-9 (the arm stretched out or folded).
pub fn two_link_joint_rates(
    l1: f64,
    l2: f64,
    q: [f64; 2],
    xdot: Vector2<f64>,
) -> Result<Vector2<f64>, ModelError> {
    let j = two_link_jacobian(l1, l2, q);
    let det = j.determinant();
    // det = l1 l2 sin q2; relative to l1 l2 this is |sin q2|.
    if det.abs() <= 1e-9 * l1 * l2 {
        return Err(ModelError::SingularJacobian { determinant: det });
    }
    Ok(Vector2::new(
        j[(1, 1)] * xdot.x - j[(0, 1)] * xdot.y,
        -j[(1, 0)] * xdot.x + j[(0, 0)] * xdot.y,
    ) / det)
}
