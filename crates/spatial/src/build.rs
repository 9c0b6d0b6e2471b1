//! From a [`RobotDescription`] to a [`Model`]: every check a description must pass, then the
//! compilation of the link tree into joints in topological order, with fixed joints merged.
//!
//! Checks, in order: gravity; sizes ([`crate::limits`]); unique link and joint names; every
//! joint's parent and child exist; no link with two parents; exactly one root; no cycle; every
//! inertial physical (mass ≥ 0; with positive mass a positive definite tensor whose principal
//! moments obey the triangle inequality; a massless link carries no rotational inertia);
//! origins finite and bounded; axes of moving joints non-zero (then normalised); limits ordered;
//! finally the mass matrix at the neutral configuration positive definite (no joint moving a
//! massless subtree).

use std::collections::HashMap;

use nalgebra::{DMatrix, SymmetricEigen};

use crate::algebra::{Inertia, M3, Transform, V3, axis_angle};
use crate::articulated::Sym3;
use crate::description::{Inertial, JointDescription, JointType, Limits, RobotDescription};
use crate::error::{Location, SpatialError, printable};
use crate::limits::{
    MAX_GRAVITY, MAX_INERTIA, MAX_JOINTS, MAX_LENGTH, MAX_LINKS, MAX_MASS, MAX_NAME,
};
use crate::model::{Base, Frame, Hot, Joint, JointKind, Model, Motion1, WORLD};

fn at(file: &str, line: usize, kind: &str, name: &str) -> Location {
    Location {
        file: file.to_string(),
        line,
        element: format!("{kind} \"{}\"", printable(name)),
    }
}

impl Model {
    /// Validate a description on a base (every check listed in this module's header) and
    /// compile it.
    pub fn new(description: &RobotDescription, base: Base) -> Result<Model, SpatialError> {
        build(description, base)
    }

    /// Read a URDF text and compile it on `base`; `file` names the source in errors.
    pub fn from_urdf(text: &str, file: &str, base: Base) -> Result<Model, SpatialError> {
        let description = crate::urdf::parse(text, file)?;
        build(&description, base)
    }
}

fn build(desc: &RobotDescription, base: Base) -> Result<Model, SpatialError> {
    let g = base.gravity();
    if !(0.0..=MAX_GRAVITY).contains(&g) {
        return Err(SpatialError::InvalidGravity { value: g });
    }
    check_sizes(desc)?;
    let links = index_links(desc)?;
    check_joint_names(desc)?;
    let tree = Tree::resolve(desc, &links)?;
    let order = tree.depth_first(desc)?;
    let inertias = desc
        .links
        .iter()
        .map(|l| link_inertia(&desc.file, &l.name, l.inertial.as_ref()))
        .collect::<Result<Vec<_>, _>>()?;
    let model = compile(desc, base, &tree, &order, &inertias)?;
    check_mass_matrix(&model)?;
    Ok(model)
}

fn check_sizes(desc: &RobotDescription) -> Result<(), SpatialError> {
    let too_large = |what, count, max| SpatialError::TooLarge {
        file: desc.file.clone(),
        what,
        count,
        max,
    };
    if desc.links.len() > MAX_LINKS {
        return Err(too_large("links", desc.links.len(), MAX_LINKS));
    }
    if desc.joints.len() > MAX_JOINTS {
        return Err(too_large("joints", desc.joints.len(), MAX_JOINTS));
    }
    if desc.links.is_empty() {
        return Err(SpatialError::NoLinks {
            file: desc.file.clone(),
        });
    }
    let long = desc
        .links
        .iter()
        .map(|l| (l.name.as_str(), l.line, "link"))
        .chain(
            desc.joints
                .iter()
                .map(|j| (j.name.as_str(), j.line, "joint")),
        )
        .find(|(name, _, _)| name.len() > MAX_NAME || name.is_empty());
    if let Some((name, line, kind)) = long {
        return Err(SpatialError::OutOfRange {
            at: at(&desc.file, line, kind, name),
            quantity: "name length",
            value: name.len() as f64,
            expected: "a name of 1 to 256 bytes",
        });
    }
    Ok(())
}

fn index_links(desc: &RobotDescription) -> Result<HashMap<&str, usize>, SpatialError> {
    let mut links: HashMap<&str, usize> = HashMap::with_capacity(desc.links.len());
    for (i, link) in desc.links.iter().enumerate() {
        if let Some(&first) = links.get(link.name.as_str()) {
            return Err(SpatialError::Duplicate {
                at: at(&desc.file, link.line, "link", &link.name),
                what: "a link of this name".to_string(),
                first_line: desc.links[first].line,
            });
        }
        links.insert(link.name.as_str(), i);
    }
    Ok(links)
}

fn check_joint_names(desc: &RobotDescription) -> Result<(), SpatialError> {
    let mut seen: HashMap<&str, usize> = HashMap::with_capacity(desc.joints.len());
    for joint in &desc.joints {
        if let Some(&first_line) = seen.get(joint.name.as_str()) {
            return Err(SpatialError::Duplicate {
                at: at(&desc.file, joint.line, "joint", &joint.name),
                what: "a joint of this name".to_string(),
                first_line,
            });
        }
        seen.insert(joint.name.as_str(), joint.line);
    }
    Ok(())
}

/// The link tree: for every link the joint that makes it a child, for every joint its links.
struct Tree {
    parent_joint: Vec<Option<usize>>,
    /// Per joint: (parent link, child link).
    ends: Vec<(usize, usize)>,
    /// Per link: the joints it is the parent of, in description order.
    children: Vec<Vec<usize>>,
    root: usize,
}

impl Tree {
    fn resolve(
        desc: &RobotDescription,
        links: &HashMap<&str, usize>,
    ) -> Result<Tree, SpatialError> {
        let file = &desc.file;
        let mut parent_joint: Vec<Option<usize>> = vec![None; desc.links.len()];
        let mut children = vec![Vec::new(); desc.links.len()];
        let mut ends = Vec::with_capacity(desc.joints.len());
        for (j, joint) in desc.joints.iter().enumerate() {
            let find = |role: &'static str, name: &str| {
                links
                    .get(name)
                    .copied()
                    .ok_or_else(|| SpatialError::UnknownLink {
                        at: at(file, joint.line, "joint", &joint.name),
                        role,
                        link: printable(name),
                    })
            };
            let parent = find("parent", &joint.parent)?;
            let child = find("child", &joint.child)?;
            if let Some(first) = parent_joint[child] {
                let first = &desc.joints[first];
                return Err(SpatialError::TwoParents {
                    at: at(file, joint.line, "joint", &joint.name),
                    link: printable(&joint.child),
                    first_joint: printable(&first.name),
                    first_line: first.line,
                });
            }
            parent_joint[child] = Some(j);
            children[parent].push(j);
            ends.push((parent, child));
        }
        let mut roots = (0..desc.links.len()).filter(|&l| parent_joint[l].is_none());
        let Some(root) = roots.next() else {
            // Every link has a parent: following parents from any link must loop.
            let joint = &desc.joints[0];
            return Err(SpatialError::Cycle {
                at: at(file, joint.line, "joint", &joint.name),
                link: printable(&joint.child),
            });
        };
        if let Some(second) = roots.next() {
            let link = &desc.links[second];
            return Err(SpatialError::SeveralRoots {
                at: at(file, link.line, "link", &link.name),
                first: printable(&desc.links[root].name),
                second: printable(&link.name),
            });
        }
        Ok(Tree {
            parent_joint,
            ends,
            children,
            root,
        })
    }

    /// Links depth first from the root, children in description order. A link never reached
    /// lies on a cycle (each link has at most one parent and only the root has none).
    fn depth_first(&self, desc: &RobotDescription) -> Result<Vec<usize>, SpatialError> {
        let n = self.parent_joint.len();
        let mut order = Vec::with_capacity(n);
        let mut seen = vec![false; n];
        let mut stack = vec![self.root];
        while let Some(link) = stack.pop() {
            seen[link] = true;
            order.push(link);
            stack.extend(self.children[link].iter().rev().map(|&j| self.ends[j].1));
        }
        if let Some(lost) = (0..n).find(|&l| !seen[l]) {
            let joint = &desc.joints[self.parent_joint[lost].unwrap_or(0)];
            return Err(SpatialError::Cycle {
                at: at(&desc.file, joint.line, "joint", &joint.name),
                link: printable(&desc.links[lost].name),
            });
        }
        Ok(order)
    }
}

fn finite_bounded(
    at: &Location,
    quantity: &'static str,
    values: &[f64],
    max: f64,
    expected: &'static str,
) -> Result<(), SpatialError> {
    match values.iter().find(|v| !(v.is_finite() && v.abs() <= max)) {
        Some(&value) => Err(SpatialError::OutOfRange {
            at: at.clone(),
            quantity,
            value,
            expected,
        }),
        None => Ok(()),
    }
}

/// The link's inertia in its own frame, after the physical checks; `None` when massless.
pub(crate) fn link_inertia(
    file: &str,
    link: &str,
    inertial: Option<&Inertial>,
) -> Result<Option<Inertia>, SpatialError> {
    let Some(inertial) = inertial else {
        return Ok(None);
    };
    let mut loc = at(file, inertial.line, "link", link);
    loc.element.push_str(" <inertial>");
    let m = inertial.mass;
    finite_bounded(&loc, "mass", &[m], MAX_MASS, "a finite mass up to 1e9 kg")?;
    if m < 0.0 {
        return Err(SpatialError::NegativeMass { at: loc, mass: m });
    }
    finite_bounded(
        &loc,
        "inertia",
        &inertial.inertia,
        MAX_INERTIA,
        "finite moments up to 1e12 kg·m²",
    )?;
    check_origin(&loc, &inertial.origin)?;
    let tensor = inertial.tensor();
    let moments = SymmetricEigen::new(tensor).eigenvalues;
    let mut sorted = [moments[0], moments[1], moments[2]];
    sorted.sort_by(f64::total_cmp);
    let bad = |reason| SpatialError::NonPhysicalInertia {
        at: loc.clone(),
        reason,
        moments: sorted,
    };
    if m == 0.0 {
        return if tensor.iter().all(|&v| v == 0.0) {
            Ok(None)
        } else {
            Err(bad("rotational inertia without mass"))
        };
    }
    if sorted[0] <= 0.0 {
        return Err(bad("not positive definite"));
    }
    // The largest moment may equal the sum of the others (a flat plate), not exceed it.
    if sorted[2] > (sorted[0] + sorted[1]) * (1.0 + 1e-9) {
        return Err(bad("the triangle inequality fails"));
    }
    let r = inertial.origin.rotation;
    Ok(Some(Inertia::new(
        m,
        inertial.origin.translation,
        r * tensor * r.transpose(),
    )))
}

fn check_origin(loc: &Location, origin: &Transform) -> Result<(), SpatialError> {
    let t = origin.translation;
    finite_bounded(
        loc,
        "origin xyz",
        t.as_slice(),
        MAX_LENGTH,
        "finite coordinates up to 1e4 m",
    )?;
    let r = origin.rotation;
    let error = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
    if !(error < 1e-9 && r.determinant() > 0.0) {
        return Err(SpatialError::OutOfRange {
            at: loc.clone(),
            quantity: "origin rotation error |RᵀR − I|",
            value: error,
            expected: "a rotation matrix",
        });
    }
    Ok(())
}

/// The unit axis of a moving joint, its limits checked.
fn joint_axis(file: &str, joint: &JointDescription) -> Result<V3, SpatialError> {
    let loc = at(file, joint.line, "joint", &joint.name);
    check_origin(&loc, &joint.origin)?;
    let a = joint.axis;
    finite_bounded(
        &loc,
        "axis",
        a.as_slice(),
        MAX_LENGTH,
        "finite components up to 1e4 in magnitude (only its direction counts)",
    )?;
    let n = a.norm();
    if n.is_nan() || n <= 1e-12 {
        return Err(SpatialError::ZeroAxis {
            at: loc,
            axis: [a.x, a.y, a.z],
        });
    }
    if let Some(l) = joint.limits {
        check_limits(&loc, &l, joint.kind != JointType::Continuous)?;
    }
    Ok(a / n)
}

/// Limits in order; a continuous joint's lower and upper may be infinite.
fn check_limits(loc: &Location, l: &Limits, bounded: bool) -> Result<(), SpatialError> {
    let max = crate::limits::MAX_LIMIT;
    let e = "finite limits up to 1e9";
    finite_bounded(loc, "limit", &[l.effort, l.velocity], max, e)?;
    if bounded {
        finite_bounded(loc, "limit", &[l.lower, l.upper], max, e)?;
    }
    let bad = |quantity, value, expected| SpatialError::OutOfRange {
        at: loc.clone(),
        quantity,
        value,
        expected,
    };
    if l.lower > l.upper {
        return Err(bad("limit lower", l.lower, "lower <= upper"));
    }
    if l.effort < 0.0 {
        return Err(bad("limit effort", l.effort, "effort >= 0"));
    }
    if l.velocity < 0.0 {
        return Err(bad("limit velocity", l.velocity, "velocity >= 0"));
    }
    Ok(())
}

/// Where each link ended up: the joint carrying it, its placement there, its depth.
#[derive(Clone, Copy)]
struct Placed {
    body: usize,
    placement: Transform,
    depth: usize,
}

fn compile(
    desc: &RobotDescription,
    base: Base,
    tree: &Tree,
    order: &[usize],
    inertias: &[Option<Inertia>],
) -> Result<Model, SpatialError> {
    let mut b = Compiler::new(desc, base);
    let mut placed = vec![
        Placed {
            body: WORLD,
            placement: Transform::IDENTITY,
            depth: 0
        };
        desc.links.len()
    ];
    for &link in order {
        let here = match tree.parent_joint[link] {
            None => b.root(link),
            Some(j) => {
                let parent = placed[tree.ends[j].0];
                b.child(j, &parent)?
            }
        };
        placed[link] = here;
        let l = &desc.links[link];
        b.frames.push(Frame {
            name: l.name.clone(),
            parent: (here.body != WORLD).then_some(here.body),
            placement: here.placement,
            depth: here.depth,
            line: l.line,
        });
        if let (Some(inertia), true) = (inertias[link], here.body != WORLD) {
            b.hot[here.body].inertia += inertia.transformed(&here.placement);
        }
    }
    Ok(b.finish())
}

/// The model under construction.
struct Compiler<'d> {
    desc: &'d RobotDescription,
    base: Base,
    joints: Vec<Joint>,
    hot: Vec<Hot>,
    frames: Vec<Frame>,
    nq: usize,
    nv: usize,
}

impl<'d> Compiler<'d> {
    fn new(desc: &'d RobotDescription, base: Base) -> Self {
        Compiler {
            desc,
            base,
            joints: Vec::with_capacity(desc.joints.len() + 1),
            hot: Vec::with_capacity(desc.joints.len() + 1),
            frames: Vec::with_capacity(desc.links.len()),
            nq: 0,
            nv: 0,
        }
    }

    fn push(&mut self, joint: Joint, motion: Motion1) -> usize {
        let k = self.joints.len();
        self.hot.push(Hot {
            parent: joint.parent.unwrap_or(WORLD),
            placement: joint.placement,
            motion,
            iq: self.nq,
            iv: self.nv,
            inertia: Inertia::ZERO,
            com: V3::zeros(),
            centroidal: Sym3::default(),
            support: (0, 0),
            subtree_nv: 0,
        });
        self.nq += joint.kind.nq();
        self.nv += joint.kind.nv();
        self.joints.push(joint);
        k
    }

    fn root(&mut self, link: usize) -> Placed {
        let mut placed = Placed {
            body: WORLD,
            placement: Transform::IDENTITY,
            depth: 0,
        };
        if self.base.is_free() {
            let joint = Joint {
                name: "root_joint".to_string(),
                kind: JointKind::FreeFlyer,
                parent: None,
                placement: Transform::IDENTITY,
                idx_q: 0,
                idx_v: 0,
                limits: None,
                line: self.desc.links[link].line,
            };
            placed.body = self.push(joint, Motion1::FreeFlyer);
        }
        placed
    }

    fn child(&mut self, j: usize, parent: &Placed) -> Result<Placed, SpatialError> {
        let jd = &self.desc.joints[j];
        let placement = parent.placement * jd.origin;
        let depth = parent.depth + 1;
        if jd.kind == JointType::Fixed {
            check_origin(&at(&self.desc.file, jd.line, "joint", &jd.name), &jd.origin)?;
            return Ok(Placed {
                body: parent.body,
                placement,
                depth,
            });
        }
        let axis = joint_axis(&self.desc.file, jd)?;
        let (kind, motion) = match jd.kind {
            JointType::Prismatic => (JointKind::Prismatic { axis }, Motion1::Prismatic),
            JointType::Continuous => (JointKind::Continuous { axis }, Motion1::Revolute),
            _ => (JointKind::Revolute { axis }, Motion1::Revolute),
        };
        let joint = Joint {
            name: jd.name.clone(),
            kind,
            parent: (parent.body != WORLD).then_some(parent.body),
            placement,
            idx_q: self.nq,
            idx_v: self.nv,
            limits: jd.limits,
            line: jd.line,
        };
        let body = self.push(joint, motion);
        Ok(Placed {
            body,
            placement: Transform::IDENTITY,
            depth,
        })
    }

    fn finish(self) -> Model {
        // From +0: an empty sum (no moving body) is 0, not Rust's -0.
        let total_mass = self
            .hot
            .iter()
            .map(|h| h.inertia.mass())
            .fold(0.0, |a, m| a + m);
        let mut end_effector = 0;
        for (i, f) in self.frames.iter().enumerate() {
            if f.depth > self.frames[end_effector].depth {
                end_effector = i;
            }
        }
        let mut model = Model {
            name: self.desc.name.clone(),
            file: self.desc.file.clone(),
            base: self.base,
            joints: self.joints,
            hot: self.hot,
            frames: self.frames,
            align: Vec::new(),
            inertias: Vec::new(),
            frame_in_joint: Vec::new(),
            nq: self.nq,
            nv: self.nv,
            total_mass,
            end_effector,
            support: Vec::new(),
        };
        align(&mut model);
        supports(&mut model);
        model
    }
}

/// Each joint's support (its own velocity coordinates, then its parent's, up to the root) and
/// the size of its subtree in velocity coordinates.
fn supports(model: &mut Model) {
    let mut cols = Vec::new();
    for i in 0..model.hot.len() {
        let start = cols.len();
        let mut j = i;
        loop {
            let h = &model.hot[j];
            cols.extend(h.iv..h.iv + h.nv());
            if h.parent == WORLD {
                break;
            }
            j = h.parent;
        }
        model.hot[i].support = (start, cols.len());
    }
    model.support = cols;
    for h in &mut model.hot {
        h.subtree_nv = h.nv();
    }
    for i in (0..model.hot.len()).rev() {
        let (own, parent) = (model.hot[i].subtree_nv, model.hot[i].parent);
        if parent != WORLD {
            model.hot[parent].subtree_nv += own;
        }
    }
}

/// A rotation A with A ẑ = `a` (unit): about ẑ × a by the angle between them.
pub(crate) fn z_to(a: &V3) -> M3 {
    let k = V3::z().cross(a);
    let s = k.norm();
    if s == 0.0 {
        return if a.z > 0.0 {
            M3::identity()
        } else {
            M3::from_diagonal(&V3::new(1.0, -1.0, -1.0))
        };
    }
    axis_angle(&(k / s), s.atan2(a.z))
}

/// Turn every 1-DOF joint frame so that its axis is z: joint k's aligned frame sits at its
/// link frame turned by A_k, so placements become A_pᵀ P A_k, inertias and frames are
/// re-expressed by A_kᵀ. The description's frames stay what the public API shows.
fn align(model: &mut Model) {
    model.align = model
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute { axis }
            | JointKind::Continuous { axis }
            | JointKind::Prismatic { axis } => z_to(&axis),
            JointKind::FreeFlyer => M3::identity(),
        })
        .collect();
    model.inertias = model.hot.iter().map(|h| h.inertia).collect();
    let turn = |r: M3| Transform::new(r, V3::zeros());
    for k in 0..model.hot.len() {
        let h = &mut model.hot[k];
        let ap = if h.parent == WORLD {
            M3::identity()
        } else {
            model.align[h.parent]
        };
        let a = model.align[k];
        h.placement = turn(ap.transpose()) * h.placement * turn(a);
        h.inertia = h.inertia.transformed(&turn(a.transpose()));
        h.com = h.inertia.com();
        h.centroidal = Sym3::from_matrix(&h.inertia.inertia_com());
    }
    model.frame_in_joint = model
        .frames
        .iter()
        .map(|f| match f.parent {
            Some(k) => turn(model.align[k].transpose()) * f.placement,
            None => f.placement,
        })
        .collect();
}

/// A pivot of M's LDLᵀ at most this fraction of M's largest diagonal entry counts as zero.
const SINGULAR_PIVOT: f64 = 1e-12;

/// M at the neutral configuration must be positive definite: a zero pivot names the first joint
/// that moves nothing (with every body's inertia positive definite M is then so everywhere),
/// and the error says why it does.
fn check_mass_matrix(model: &Model) -> Result<(), SpatialError> {
    if model.nv == 0 {
        return Ok(());
    }
    let mut data = model.data();
    let q = model.neutral();
    let m = model.mass_matrix(&mut data, &q)?.clone();
    let Err(pivot) = ldlt_pivots(m.clone()) else {
        return Ok(());
    };
    let k = model
        .joints
        .iter()
        .rposition(|j| j.idx_v <= pivot)
        .unwrap_or(0);
    let joint = &model.joints[k];
    let element = if joint.kind == JointKind::FreeFlyer {
        ("free-flyer root link", model.frames[0].name.as_str())
    } else {
        ("joint", joint.name.as_str())
    };
    Err(SpatialError::MassMatrixSingular {
        at: at(&model.file, joint.line, element.0, element.1),
        reason: singular_reason(model, &m, k, pivot),
    })
}

/// Why pivot `pivot` of the mass matrix `m`, joint `k`'s, is zero: the joint moves nothing, or
/// too little beside the rest, or something before it can move in its place.
fn singular_reason(model: &Model, m: &DMatrix<f64>, k: usize, pivot: usize) -> String {
    let joint = &model.joints[k];
    if joint.kind == JointKind::FreeFlyer {
        return format!(
            "the free-flyer's links carry {} kg in all: nothing resists the base's motion",
            sig(model.total_mass)
        );
    }
    // Joints are in topological order: a joint's subtree follows it.
    let mut below = vec![false; model.hot.len()];
    below[k] = true;
    for i in k + 1..model.hot.len() {
        let p = model.hot[i].parent;
        below[i] = p != WORLD && below[p];
    }
    let mass: f64 = (0..model.hot.len())
        .filter(|&i| below[i])
        .map(|i| model.hot[i].inertia.mass())
        .fold(0.0, |a, b| a + b);
    let own = m[(pivot, pivot)];
    let unit = match joint.kind {
        JointKind::Prismatic { .. } => "kg",
        _ => "kg·m²",
    };
    let scale = m.diagonal().iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    if mass == 0.0 && own == 0.0 {
        return "moves no inertia about its axis (a massless subtree)".to_string();
    }
    if own <= SINGULAR_PIVOT * scale {
        return format!(
            "moves only {} {unit} about its axis ({} kg), less than {SINGULAR_PIVOT:e} \
             of the largest diagonal entry of the mass matrix ({}): too little to tell \
             from none beside the rest",
            sig(own),
            sig(mass),
            sig(scale)
        );
    }
    // The joints' own mass matrix (the base held still) past this pivot: the base is the cause.
    let base = model.base_dofs();
    let n = model.nv - base;
    let held = || ldlt_pivots(m.view((base, base), (n, n)).clone_owned());
    if base > 0 && held().map_or_else(|p| p + base > pivot, |()| true) {
        let root = model.hot[0].inertia.mass();
        let carries = if root == 0.0 {
            "is massless".to_string()
        } else {
            format!("carries only {} kg", sig(root))
        };
        return format!(
            "moves {} kg, but the free-flyer base can move in its place with next to no \
             inertia of its own (the root link \"{}\" {carries})",
            sig(mass),
            printable(&model.frames[0].name)
        );
    }
    format!(
        "moves {} {unit} about its axis ({} kg), but the joints before it can make \
         the same motion moving only massless links (its axis in line with an earlier joint's \
         across massless links?)",
        sig(own),
        sig(mass)
    )
}

/// A number in a message, to four significant digits.
fn sig(x: f64) -> String {
    let r: f64 = format!("{x:.3e}").parse().unwrap_or(x);
    if r == 0.0 || (1e-3..1e6).contains(&r.abs()) {
        format!("{r}")
    } else {
        format!("{r:e}")
    }
}

/// LDLᵀ in place; the index of the first pivot that is not clearly positive on failure.
fn ldlt_pivots(mut m: DMatrix<f64>) -> Result<(), usize> {
    let n = m.nrows();
    let scale = m.diagonal().iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    for j in 0..n {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= m[(j, k)] * m[(j, k)] * m[(k, k)];
        }
        if !(d > SINGULAR_PIVOT * scale && d.is_finite()) {
            return Err(j);
        }
        m[(j, j)] = d;
        for i in j + 1..n {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= m[(i, k)] * m[(j, k)] * m[(k, k)];
            }
            m[(i, j)] = s / d;
        }
    }
    Ok(())
}
