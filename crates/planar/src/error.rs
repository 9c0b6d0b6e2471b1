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
        /// Which link, 0-based from joint 1.
        index: usize,
        /// The offending field.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What the field accepts, in words with its unit.
        expected: &'static str,
    },
    /// A free-floating arm needs its base body.
    #[error("no base body: a free-floating base needs one (mass, inertia, b)")]
    MissingBase,
    /// A base-body parameter is out of its domain (`field` is `mass`, `inertia`, `b`).
    #[error("base {field} = {value:?}: expected {expected}")]
    InvalidBase {
        /// The offending field.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What the field accepts, in words with its unit.
        expected: &'static str,
    },
    /// Gravity must lie in [0, [`crate::MAX_GRAVITY`]] (it always points along −y).
    #[error(
        "gravity g = {value:?}: expected 0 <= g <= {max} m/s² (gravity points along -y)",
        max = crate::MAX_GRAVITY
    )]
    InvalidGravity {
        /// The gravity given, m/s².
        value: f64,
    },
    /// A chain needs at least one link.
    #[error("a chain needs at least one link")]
    NoLinks,
    /// A vector argument has the wrong length.
    #[error("{what} has {got} values, expected {expected}")]
    Dimension {
        /// The argument (`"q"`, `"qd"`, `"tau"`, `"a"`, `"state [q; qd]"`, …).
        what: &'static str,
        /// The length the model needs (nq, or n for torques).
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A state value is NaN or infinite.
    #[error("{what}[{index}] = {value:?} is not finite")]
    NotFinite {
        /// The argument.
        what: &'static str,
        /// The first non-finite entry, 0-based.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The mass matrix could not be factorised (a non-finite state, or a degenerate model).
    #[error("mass matrix is not positive definite (pivot {pivot} = {value:?})")]
    NotPositiveDefinite {
        /// The pivot of the LDLᵀ factorisation that was not positive (0-based).
        pivot: usize,
        /// Its value.
        value: f64,
    },
    /// An inverse-kinematics target outside the workspace.
    #[error(
        "target ({x:?}, {y:?}) is unreachable: its distance {distance:?} from joint 1 is outside the reachable annulus [{r_min:?}, {r_max:?}]"
    )]
    Unreachable {
        /// The target's x, m, relative to joint 1.
        x: f64,
        /// The target's y, m, relative to joint 1.
        y: f64,
        /// Its distance from joint 1, m.
        distance: f64,
        /// The inner radius |l1 − l2| of the workspace, m.
        r_min: f64,
        /// The outer radius l1 + l2 of the workspace, m.
        r_max: f64,
    },
    /// The closed-form inverse kinematics exists for two links only.
    #[error("closed-form inverse kinematics needs exactly 2 links, the model has {links}")]
    IkNeedsTwoLinks {
        /// The model's number of links.
        links: usize,
    },
    /// The Jacobian is singular (arm stretched or folded) and cannot be inverted.
    #[error(
        "Jacobian is singular (determinant {determinant:?}): the arm is stretched out or folded"
    )]
    SingularJacobian {
        /// det J = l1 l2 sin q2, m².
        determinant: f64,
    },
}
