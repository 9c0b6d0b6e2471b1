//! The one error type of the crate: loading errors name the file, the line and the element;
//! evaluation errors name the argument and the offending value.

use std::fmt;

use thiserror::Error;

/// A name (or any piece of the input) as a message shows it: cut to
/// [`crate::limits::MAX_NAME`] characters, with control characters and Unicode's line and
/// paragraph separators escaped (`a\nb`), so that every message stays on one line. Every
/// name, file name or input text an error of this crate echoes goes through here, and so do
/// the names the CLI echoes.
pub fn printable(text: &str) -> String {
    text.chars()
        .take(crate::limits::MAX_NAME)
        .flat_map(|c| {
            let breaks = c.is_control() || matches!(c, '\u{2028}' | '\u{2029}');
            let escaped: Vec<char> = if breaks {
                c.escape_default().collect()
            } else {
                vec![c]
            };
            escaped
        })
        .collect()
}

/// `file:line:column`, or the file alone when the line is 0.
fn xml_place(file: &str, line: usize, column: usize) -> String {
    if line > 0 {
        format!("{file}:{line}:{column}")
    } else {
        file.to_string()
    }
}

/// Where in a robot description something is: the file (the name the caller passed), the
/// 1-based line (0 when the element was built in code), and the element, e.g. `joint "elbow"`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub file: String,
    pub line: usize,
    pub element: String,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(f, "{}:{}: {}", self.file, self.line, self.element)
        } else {
            write!(f, "{}: {}", self.file, self.element)
        }
    }
}

/// Everything that can go wrong when loading or evaluating a model.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SpatialError {
    /// The text is not well-formed XML (or has a DTD, which is refused); line and column are 0
    /// when the problem is nowhere in particular (a limit reached).
    #[error("{}: not well-formed XML: {message}", xml_place(file, *line, *column))]
    Xml {
        file: String,
        line: usize,
        column: usize,
        message: String,
    },
    /// The input is larger than this crate accepts (see [`crate::limits`]).
    #[error("{file}: {count} {what}, more than the {max} accepted")]
    TooLarge {
        file: String,
        what: &'static str,
        count: usize,
        max: usize,
    },
    /// A required attribute or child element is absent.
    #[error("{at}: missing {what}")]
    Missing { at: Location, what: String },
    /// A name or an element that must be unique appears twice.
    #[error("{at}: {what} already defined at line {first_line}")]
    Duplicate {
        at: Location,
        what: String,
        first_line: usize,
    },
    /// A number that does not parse (or the wrong count of them).
    #[error("{at}: attribute {attribute}=\"{text}\": expected {expected}")]
    BadNumber {
        at: Location,
        attribute: &'static str,
        text: String,
        expected: &'static str,
    },
    /// A number outside its domain (not finite, negative, too large, lower above upper...).
    #[error("{at}: {quantity} = {value:?}: expected {expected}")]
    OutOfRange {
        at: Location,
        quantity: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// A joint type this crate does not model (`floating`, `planar`, a `mimic` joint, or an
    /// unknown type). The free-flyer is chosen by the caller, not by the file.
    #[error("{at}: {kind} joints are not supported{hint}")]
    UnsupportedJoint {
        at: Location,
        kind: String,
        hint: &'static str,
    },
    /// A joint axis of zero length.
    #[error("{at}: axis {axis:?} has zero length")]
    ZeroAxis { at: Location, axis: [f64; 3] },
    /// A joint names a parent or child link that does not exist.
    #[error("{at}: {role} link \"{link}\" is not defined")]
    UnknownLink {
        at: Location,
        role: &'static str,
        link: String,
    },
    /// A link is the child of two joints.
    #[error(
        "{at}: link \"{link}\" already has a parent through joint \"{first_joint}\" (line {first_line})"
    )]
    TwoParents {
        at: Location,
        link: String,
        first_joint: String,
        first_line: usize,
    },
    /// The joints close a loop.
    #[error("{at}: joints form a cycle through link \"{link}\"")]
    Cycle { at: Location, link: String },
    /// More than one link has no parent.
    #[error("{at}: a second root: links \"{first}\" and \"{second}\" both have no parent")]
    SeveralRoots {
        at: Location,
        first: String,
        second: String,
    },
    /// The description has no link at all.
    #[error("{file}: no link")]
    NoLinks { file: String },
    /// A negative mass.
    #[error("{at}: mass {mass:?} is negative")]
    NegativeMass { at: Location, mass: f64 },
    /// An inertia no rigid body has: not symmetric positive definite, principal moments violating
    /// the triangle inequality, a mass without rotational inertia or the converse.
    #[error("{at}: non-physical inertia: {reason} (principal moments {moments:?} kg·m²)")]
    NonPhysicalInertia {
        at: Location,
        reason: &'static str,
        moments: [f64; 3],
    },
    /// A joint whose motion moves no inertia (or too little to tell from none, or none that
    /// the joints before it cannot move in its place), so the mass matrix is singular; `reason`
    /// says which.
    #[error("{at}: {reason}, so the mass matrix is singular")]
    MassMatrixSingular { at: Location, reason: String },
    /// Gravity out of [0, [`crate::limits::MAX_GRAVITY`]].
    #[error("gravity g = {value:?}: expected 0 <= g <= {max} m/s² (gravity points along -z)", max = crate::limits::MAX_GRAVITY)]
    InvalidGravity { value: f64 },
    /// A vector argument has the wrong length.
    #[error("{what} has {got} values, expected {expected}")]
    Dimension {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    /// An argument value is NaN or infinite.
    #[error("{what}[{index}] = {value:?} is not finite")]
    NotFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    /// The base quaternion of a free-flyer configuration is zero.
    #[error("the base quaternion {quaternion:?} has zero length")]
    ZeroQuaternion { quaternion: [f64; 4] },
    /// A matrix that must be symmetric positive definite is not (at a non-finite or extreme state).
    #[error("{what} is not positive definite (pivot {pivot} = {value:?})")]
    NotPositiveDefinite {
        what: &'static str,
        pivot: usize,
        value: f64,
    },
    /// No frame of that name.
    #[error("no frame named \"{name}\"")]
    UnknownFrame { name: String },
    /// A frame index out of range.
    #[error("frame index {index} out of range (the model has {count} frames)")]
    FrameIndex { index: usize, count: usize },
}
