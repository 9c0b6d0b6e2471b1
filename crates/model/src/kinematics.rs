//! Kinematics: end effector (eq. 1 and 4), its Jacobian over all generalized coordinates, the
//! generalized Jacobian of a free-floating arm, and closed-form 2-link inverse kinematics.

use nalgebra::{DMatrix, Matrix2, Vector2};

use crate::chain::Model;
use crate::data::Data;
use crate::dynamics::cholesky_solve;
use crate::error::ModelError;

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
    /// End-effector position in the world frame.
    pub fn end_effector(&self, d: &mut Data, q: &[f64]) -> Result<Vector2<f64>, ModelError> {
        self.check_len("q", q, self.nq())?;
        self.pass(d, q, None);
        Ok(Vector2::new(d.root[0] + d.tip[0], d.root[1] + d.tip[1]))
    }

    /// Jacobian ∂(x, y)/∂q of the end effector over every generalized coordinate (2 × nq).
    pub fn jacobian(&self, d: &mut Data, q: &[f64]) -> Result<DMatrix<f64>, ModelError> {
        self.check_len("q", q, self.nq())?;
        self.pass(d, q, None);
        let t = self.trans_dofs();
        let mut j = DMatrix::zeros(2, self.nq());
        if t == 2 {
            j[(0, 0)] = 1.0;
            j[(1, 1)] = 1.0;
        }
        for (k, p) in d.pivot.iter().enumerate() {
            // ẑ × (tip − p)
            j[(0, t + k)] = -(d.tip[1] - p[1]);
            j[(1, t + k)] = d.tip[0] - p[0];
        }
        Ok(j)
    }

    /// Generalized Jacobian J* = J_m − J_b H_b⁻¹ H_bm (2 × n): end-effector velocity per joint
    /// rate when the arm's total momentum is zero and the base reacts freely (Umetani–Yoshida).
    /// On a fixed mount there is no base to react and J* is the ordinary 2 × n Jacobian.
    pub fn generalized_jacobian(
        &self,
        d: &mut Data,
        q: &[f64],
    ) -> Result<DMatrix<f64>, ModelError> {
        let jac = self.jacobian(d, q)?;
        if !self.mount().is_free() {
            return Ok(jac);
        }
        self.fill_mass_matrix(d);
        let n = self.n_joints();
        let hb = d.mass_matrix.view((0, 0), (3, 3));
        let mut factor = [0.0; 12];
        let mut jstar = jac.columns(3, n).into_owned();
        for c in 0..n {
            // Base reaction per unit rate of joint c: q̇_b = −H_b⁻¹ H_bm[:, c].
            let mut x = [
                d.mass_matrix[(0, 3 + c)],
                d.mass_matrix[(1, 3 + c)],
                d.mass_matrix[(2, 3 + c)],
            ];
            cholesky_solve(&hb, &mut factor, &mut x, 3)?;
            for r in 0..2 {
                jstar[(r, c)] -= jac[(r, 0)] * x[0] + jac[(r, 1)] * x[1] + jac[(r, 2)] * x[2];
            }
        }
        Ok(jstar)
    }

    /// Closed-form inverse kinematics of a 2-link arm, for a target given relative to joint 1
    /// in the frame where the base attitude is zero. Returns `[q1, q2]` on the chosen branch.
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

/// Jacobian of eq. (1) for a 2-link arm at joint angles `q`.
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

/// Joint rates q̇ = J⁻¹ ẋ for a 2-link arm; a singular J (stretched or folded arm) is an error.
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
