//! The one error type of the model crate.

use thiserror::Error;

/// Everything that can go wrong when building or evaluating a model.
///
/// Variants carry the offending value so that a caller (the CLI, a scenario loader) can say which
/// key or argument was wrong without parsing a message.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A link parameter is out of its domain (`index` is 0-based, `field` is `a`, `b`, `mass`, `inertia`).
    #[error("link {index} {field} = {value:?}: expected {expected}")]
    InvalidLink {
        index: usize,
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// A free-floating arm needs its base body.
    #[error("no base body: a free-floating base needs one (mass, inertia, b)")]
    MissingBase,
    /// A base-body parameter is out of its domain (`field` is `mass`, `inertia`, `b`).
    #[error("base {field} = {value:?}: expected {expected}")]
    InvalidBase {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// Gravity must lie in [0, [`crate::MAX_GRAVITY`]] (it always points along −y).
    #[error(
        "gravity g = {value:?}: expected 0 <= g <= {max} m/s² (gravity points along -y)",
        max = crate::MAX_GRAVITY
    )]
    InvalidGravity { value: f64 },
    /// A chain needs at least one link.
    #[error("a chain needs at least one link")]
    NoLinks,
    /// A vector argument has the wrong length.
    #[error("{what} has {got} values, expected {expected}")]
    Dimension {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    /// A state value is NaN or infinite.
    #[error("{what}[{index}] = {value:?} is not finite")]
    NotFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    /// The mass matrix could not be factorised (a non-finite state, or a degenerate model).
    #[error("mass matrix is not positive definite (pivot {pivot} = {value:?})")]
    NotPositiveDefinite { pivot: usize, value: f64 },
    /// An inverse-kinematics target outside the workspace.
    #[error(
        "target ({x:?}, {y:?}) is unreachable: its distance {distance:?} from joint 1 is outside the reachable annulus [{r_min:?}, {r_max:?}]"
    )]
    Unreachable {
        x: f64,
        y: f64,
        distance: f64,
        r_min: f64,
        r_max: f64,
    },
    /// The closed-form inverse kinematics exists for two links only.
    #[error("closed-form inverse kinematics needs exactly 2 links, the model has {links}")]
    IkNeedsTwoLinks { links: usize },
    /// The Jacobian is singular (arm stretched or folded) and cannot be inverted.
    #[error(
        "Jacobian is singular (determinant {determinant:?}): the arm is stretched out or folded"
    )]
    SingularJacobian { determinant: f64 },
}
