//! What the robot is ([`Arm`]), how it is mounted ([`Mount`]), and the validated, immutable
//! [`Model`] that joins the two.

use crate::error::ModelError;

/// One rigid link of a planar serial chain.
///
/// `a` runs from the link's inboard joint to its centroid, `b` from the centroid to the next joint,
/// so the joint-to-joint length is `a + b` (the paper's Table 4 convention).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Link {
    /// Inboard joint to centroid, m.
    pub a: f64,
    /// Centroid to outboard joint (or to the end effector for the last link), m.
    pub b: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Centroidal moment of inertia about the z axis, kg·m².
    pub inertia: f64,
}

impl Link {
    /// Joint-to-joint length `a + b`.
    pub fn length(&self) -> f64 {
        self.a + self.b
    }
}

/// The body a free-floating arm is mounted on (the spacecraft).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct BaseBody {
    /// Mass, kg.
    pub mass: f64,
    /// Centroidal moment of inertia about the z axis, kg·m².
    pub inertia: f64,
    /// Base centroid to joint 1, m, along the base's own +y axis.
    pub b: f64,
}

/// The robot itself: a base body and a serial chain of links. The same arm can be mounted on the
/// ground or float in orbit (see [`Mount`]); on a fixed mount the base body is not needed, and
/// ignored when given.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Arm {
    /// The base body (the spacecraft); needed on a free-floating mount, ignored on a fixed one.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub base: Option<BaseBody>,
    /// The links from joint 1 outwards; at least one.
    pub links: Vec<Link>,
}

impl Arm {
    /// The paper's Table 4: a 40 kg base and two 1 m links of 4 kg and 3 kg.
    pub fn paper_table4() -> Self {
        Arm {
            base: Some(BaseBody {
                mass: 40.0,
                inertia: 6.667,
                b: 0.5,
            }),
            links: vec![
                Link {
                    a: 0.5,
                    b: 0.5,
                    mass: 4.0,
                    inertia: 0.333,
                },
                Link {
                    a: 0.5,
                    b: 0.5,
                    mass: 3.0,
                    inertia: 0.25,
                },
            ],
        }
    }

    /// Joint-to-joint lengths of the links.
    pub fn lengths(&self) -> Vec<f64> {
        self.links.iter().map(Link::length).collect()
    }
}

/// Largest gravity a fixed mount accepts, m/s²: about 100 Earth gravities, four times the
/// Sun's surface gravity (274 m/s²) and forty times Jupiter's (24.8 m/s²). Beyond it no arm
/// holds itself up and the forces of the dynamics lose any meaning; at 1e300 they overflow.
pub const MAX_GRAVITY: f64 = 1000.0;

/// Where the arm is: bolted to the ground under gravity, or floating freely in orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mount {
    /// Joint 1 at the world origin; gravity `g` (m/s², 0 ≤ g ≤ [`MAX_GRAVITY`]) along −y.
    Fixed {
        /// Gravitational acceleration, m/s² (9.81 on Earth, 0 for a fixed arm without gravity).
        g: f64,
    },
    /// Base free in the plane with coordinates `[x0, y0, θ0]` ahead of the joints; no gravity,
    /// no external force, torques on the joints only.
    FreeFloating,
}

impl Mount {
    /// Gravity acting on the plant, m/s² along −y (zero in orbit).
    pub fn gravity(&self) -> f64 {
        match *self {
            Mount::Fixed { g } => g,
            Mount::FreeFloating => 0.0,
        }
    }

    /// Whether the base floats freely (three base coordinates ahead of the joints).
    pub fn is_free(&self) -> bool {
        matches!(self, Mount::FreeFloating)
    }
}

/// A rigid body of the chain as the dynamics sees it: it rotates about its inboard pivot, its
/// centroid lies `to_com` along its axis and the next pivot `to_next` along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Body {
    pub mass: f64,
    pub inertia: f64,
    pub to_com: f64,
    pub to_next: f64,
}

/// A validated arm on a mount. It never changes during a run; everything that does lives in
/// [`crate::Data`] and in the state vectors the caller owns.
///
/// Generalized coordinates: `[q1..qn]` on a fixed mount, `[x0, y0, θ0, q1..qn]` on a free one.
/// Angles are counter-clockwise from +y, so a link at angle φ points along `(−sin φ, cos φ)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    arm: Arm,
    mount: Mount,
    /// Bodies in chain order. On a free mount the base body comes first; its pivot is its own
    /// centroid (x0, y0), so every body, base included, rotates about its inboard pivot.
    pub(crate) bodies: Vec<Body>,
    total_mass: f64,
}

fn check(
    value: f64,
    ok: bool,
    expected: &'static str,
    make: impl Fn(f64, &'static str) -> ModelError,
) -> Result<(), ModelError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(make(value, expected))
    }
}

impl Model {
    /// Validate an arm on a mount: masses and inertias positive, `a`, `b` not negative, link
    /// lengths positive, gravity in [0, [`MAX_GRAVITY`]].
    ///
    /// # Errors
    ///
    /// [`ModelError::NoLinks`] for an empty chain; [`ModelError::InvalidLink`] (the first
    /// offending link and field; a zero length `a + b` is reported under `a` with the length as
    /// its value); [`ModelError::InvalidGravity`]; on a free mount [`ModelError::MissingBase`]
    /// or [`ModelError::InvalidBase`]. NaN and infinite values are refused as out of domain.
    pub fn new(arm: Arm, mount: Mount) -> Result<Self, ModelError> {
        if arm.links.is_empty() {
            return Err(ModelError::NoLinks);
        }
        for (index, link) in arm.links.iter().enumerate() {
            let bad = |field: &'static str| {
                move |value, expected| ModelError::InvalidLink {
                    index,
                    field,
                    value,
                    expected,
                }
            };
            check(
                link.mass,
                link.mass > 0.0,
                "a positive mass in kg",
                bad("mass"),
            )?;
            check(
                link.inertia,
                link.inertia > 0.0,
                "a positive centroidal inertia in kg·m²",
                bad("inertia"),
            )?;
            check(link.a, link.a >= 0.0, "a length >= 0 in m", bad("a"))?;
            check(link.b, link.b >= 0.0, "a length >= 0 in m", bad("b"))?;
            check(
                link.length(),
                link.length() > 0.0,
                "a + b > 0 (a positive link length)",
                bad("a"),
            )?;
        }
        if let Mount::Fixed { g } = mount
            && !(0.0..=MAX_GRAVITY).contains(&g)
        {
            return Err(ModelError::InvalidGravity { value: g });
        }
        let base = match (arm.base, mount.is_free()) {
            (Some(b), true) => b,
            (None, true) => return Err(ModelError::MissingBase),
            // Not part of the dynamics on a fixed mount.
            (_, false) => BaseBody {
                mass: 0.0,
                inertia: 0.0,
                b: 0.0,
            },
        };
        if mount.is_free() {
            let bad = |field: &'static str| {
                move |value, expected| ModelError::InvalidBase {
                    field,
                    value,
                    expected,
                }
            };
            check(
                base.mass,
                base.mass > 0.0,
                "a positive mass in kg",
                bad("mass"),
            )?;
            check(
                base.inertia,
                base.inertia > 0.0,
                "a positive centroidal inertia in kg·m²",
                bad("inertia"),
            )?;
            check(base.b, base.b >= 0.0, "a length >= 0 in m", bad("b"))?;
        }
        let mut bodies = Vec::with_capacity(arm.links.len() + 1);
        if mount.is_free() {
            bodies.push(Body {
                mass: base.mass,
                inertia: base.inertia,
                to_com: 0.0,
                to_next: base.b,
            });
        }
        bodies.extend(arm.links.iter().map(|l| Body {
            mass: l.mass,
            inertia: l.inertia,
            to_com: l.a,
            to_next: l.length(),
        }));
        let total_mass = bodies.iter().map(|b| b.mass).sum();
        Ok(Model {
            arm,
            mount,
            bodies,
            total_mass,
        })
    }

    /// The paper's Table 4 arm on the given mount.
    pub fn paper_table4(mount: Mount) -> Self {
        Model::new(Arm::paper_table4(), mount).expect("Table 4 is a valid arm")
    }

    /// The same arm on another mount (ground to orbit), validated again.
    ///
    /// # Errors
    ///
    /// As [`Model::new`]: typically [`ModelError::MissingBase`] when an arm without a base body
    /// is sent into orbit, or [`ModelError::InvalidGravity`].
    pub fn remount(&self, mount: Mount) -> Result<Self, ModelError> {
        Model::new(self.arm.clone(), mount)
    }

    /// The arm as given to [`Model::new`] (its base body included even on a fixed mount).
    pub fn arm(&self) -> &Arm {
        &self.arm
    }

    /// Base centroid to joint 1, m: the base body's `b` on a free-floating mount, 0 on the ground
    /// (joint 1 is the world origin).
    pub fn base_to_joint1(&self) -> f64 {
        match (self.mount, self.arm.base) {
            (Mount::FreeFloating, Some(b)) => b.b,
            _ => 0.0,
        }
    }

    /// How the arm is mounted.
    pub fn mount(&self) -> Mount {
        self.mount
    }

    /// Gravity acting on this plant, m/s² along −y (zero in orbit).
    pub fn gravity(&self) -> f64 {
        self.mount.gravity()
    }

    /// Number of actuated joints n.
    pub fn n_joints(&self) -> usize {
        self.arm.links.len()
    }

    /// Number of generalized coordinates: n, or n + 3 on a free-floating base.
    pub fn nq(&self) -> usize {
        self.n_joints() + self.base_dofs()
    }

    /// Number of unactuated base coordinates ahead of the joints: 0 or 3.
    pub fn base_dofs(&self) -> usize {
        if self.mount.is_free() { 3 } else { 0 }
    }

    /// Number of translational coordinates (x0, y0): 0 or 2.
    pub(crate) fn trans_dofs(&self) -> usize {
        if self.mount.is_free() { 2 } else { 0 }
    }

    /// Total mass of every body that moves (base included on a free mount), kg.
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// Outer radius of the workspace about joint 1: the sum of the link lengths, m.
    pub fn reach(&self) -> f64 {
        self.arm.links.iter().map(Link::length).sum()
    }

    /// Fresh scratch buffers sized for this model.
    pub fn data(&self) -> crate::Data {
        crate::Data::new(self)
    }

    pub(crate) fn check_len(
        &self,
        what: &'static str,
        v: &[f64],
        expected: usize,
    ) -> Result<(), ModelError> {
        if v.len() != expected {
            return Err(ModelError::Dimension {
                what,
                expected,
                got: v.len(),
            });
        }
        match v.iter().position(|x| !x.is_finite()) {
            Some(index) => Err(ModelError::NotFinite {
                what,
                index,
                value: v[index],
            }),
            None => Ok(()),
        }
    }
}
