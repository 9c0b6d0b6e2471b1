//! URDF to [`RobotDescription`]: links with their `<inertial>`, joints with origin, axis and
//! limits. Visual, collision, material, transmission and gazebo elements are ignored. Every error
//! names the file, the line and the element; sizes are bounded before anything per link is
//! allocated (see [`crate::limits`]). Tree and physics checks happen in [`crate::Model::new`].

use roxmltree::{Document, Node, ParsingOptions};

use crate::algebra::{Transform, V3};
use crate::description::{
    Inertial, JointDescription, JointType, Limits, LinkDescription, RobotDescription,
};
use crate::error::{Location, SpatialError, printable};
use crate::limits::{MAX_BYTES, MAX_JOINTS, MAX_LINKS, MAX_NAME, MAX_XML_NODES};

/// Parse a URDF text; `file` is the name errors carry.
pub fn parse(text: &str, file: &str) -> Result<RobotDescription, SpatialError> {
    let file = printable(file);
    if text.len() > MAX_BYTES {
        return Err(SpatialError::TooLarge {
            file,
            what: "bytes",
            count: text.len(),
            max: MAX_BYTES,
        });
    }
    let options = ParsingOptions {
        allow_dtd: false,
        nodes_limit: MAX_XML_NODES,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(text, options).map_err(|e| {
        let (line, column) = xml_error_at(text, &e);
        SpatialError::Xml {
            file: file.clone(),
            line,
            column,
            // The parser quotes the offending character, which may be a line break.
            message: printable(&e.to_string()),
        }
    })?;
    let reader = Reader {
        doc: &doc,
        file: &file,
    };
    reader.robot()
}

/// Where an XML error is, 1-based (0, 0 when nowhere in particular). The parser gives no
/// position (it says 1:1) for what it finds at the end of the text, such as a file cut short,
/// nor for a DTD or a limit.
fn xml_error_at(text: &str, e: &roxmltree::Error) -> (usize, usize) {
    use roxmltree::Error as E;
    let at = |offset: usize| {
        let before = &text[..offset];
        let line = before.matches('\n').count() + 1;
        let start = before.rfind('\n').map_or(0, |nl| nl + 1);
        (line, before[start..].chars().count() + 1)
    };
    match e {
        // Just past the last character that is not blank: a file cut at line 55 says 55.
        E::UnclosedRootNode | E::UnexpectedEndOfStream | E::NoRootNode => at(text.trim_end().len()),
        E::DtdDetected => text.find("<!DOCTYPE").map_or((0, 0), at),
        E::NodesLimitReached | E::AttributesLimitReached | E::NamespacesLimitReached => (0, 0),
        _ => {
            let pos = e.pos();
            (pos.row as usize, pos.col as usize)
        }
    }
}

/// The robot's name as kept, cut to [`MAX_NAME`] characters.
fn cut(name: &str) -> String {
    cut_to(name, MAX_NAME)
}

/// The first `n` characters of `text`.
fn cut_to(text: &str, n: usize) -> String {
    text.chars().take(n).collect()
}

struct Reader<'a, 'i> {
    doc: &'a Document<'i>,
    file: &'a str,
}

impl<'a, 'i> Reader<'a, 'i> {
    fn line(&self, node: Node) -> usize {
        self.doc.text_pos_at(node.range().start).row as usize
    }

    fn loc(&self, node: Node, element: String) -> Location {
        Location {
            file: self.file.to_string(),
            line: self.line(node),
            element,
        }
    }

    fn robot(&self) -> Result<RobotDescription, SpatialError> {
        let root = self.doc.root_element();
        if root.tag_name().name() != "robot" {
            return Err(SpatialError::Missing {
                at: self.loc(root, format!("<{}>", printable(root.tag_name().name()))),
                what: "a <robot> root element".to_string(),
            });
        }
        let count = |tag: &str| root.children().filter(|n| n.has_tag_name(tag)).count();
        for (tag, what, max) in [
            ("link", "links", MAX_LINKS),
            ("joint", "joints", MAX_JOINTS),
        ] {
            let n = count(tag);
            if n > max {
                return Err(SpatialError::TooLarge {
                    file: self.file.to_string(),
                    what,
                    count: n,
                    max,
                });
            }
        }
        let mut desc = RobotDescription::new(self.file, cut(root.attribute("name").unwrap_or("")));
        desc.links.reserve(count("link"));
        desc.joints.reserve(count("joint"));
        for node in root.children().filter(Node::is_element) {
            match node.tag_name().name() {
                "link" => desc.links.push(self.link(node)?),
                "joint" => desc.joints.push(self.joint(node)?),
                _ => {}
            }
        }
        Ok(desc)
    }

    /// The `name` attribute of a link or joint, bounded.
    fn name(&self, node: Node, kind: &str) -> Result<String, SpatialError> {
        let name = self.required(node, "name", format!("<{kind}>"))?;
        if name.is_empty() || name.len() > MAX_NAME {
            return Err(SpatialError::OutOfRange {
                at: self.loc(node, format!("<{kind}>")),
                quantity: "name length",
                value: name.len() as f64,
                expected: "a name of 1 to 256 bytes",
            });
        }
        Ok(name.to_string())
    }

    fn required(
        &self,
        node: Node<'a, 'i>,
        attr: &str,
        element: String,
    ) -> Result<&'a str, SpatialError> {
        node.attribute(attr).ok_or_else(|| SpatialError::Missing {
            at: self.loc(node, element),
            what: format!("attribute {attr}"),
        })
    }

    /// The only child element `tag` of `node`, if any; a second one is an error.
    fn child(
        &self,
        node: Node<'a, 'i>,
        tag: &str,
        element: &str,
    ) -> Result<Option<Node<'a, 'i>>, SpatialError> {
        let mut it = node.children().filter(|n| n.has_tag_name(tag));
        let first = it.next();
        if let (Some(first), Some(second)) = (first, it.next()) {
            return Err(SpatialError::Duplicate {
                at: self.loc(second, format!("{element} <{tag}>")),
                what: format!("<{tag}>"),
                first_line: self.line(first),
            });
        }
        Ok(first)
    }

    fn required_child(
        &self,
        node: Node<'a, 'i>,
        tag: &str,
        element: &str,
    ) -> Result<Node<'a, 'i>, SpatialError> {
        self.child(node, tag, element)?
            .ok_or_else(|| SpatialError::Missing {
                at: self.loc(node, element.to_string()),
                what: format!("<{tag}>"),
            })
    }

    /// Numbers of attribute `attr` (exactly `N` of them), or `default` when it is absent.
    fn numbers<const N: usize>(
        &self,
        node: Node,
        attr: &'static str,
        element: &str,
        default: Option<[f64; N]>,
    ) -> Result<[f64; N], SpatialError> {
        let Some(text) = node.attribute(attr) else {
            return default.ok_or_else(|| SpatialError::Missing {
                at: self.loc(node, element.to_string()),
                what: format!("attribute {attr}"),
            });
        };
        let bad = || SpatialError::BadNumber {
            at: self.loc(node, element.to_string()),
            attribute: attr,
            text: printable(&cut_to(text, 64)),
            expected: if N == 1 { "a number" } else { "three numbers" },
        };
        let mut out = [0.0; N];
        let mut parts = text.split_whitespace();
        for slot in &mut out {
            *slot = parts
                .next()
                .ok_or_else(bad)?
                .parse::<f64>()
                .map_err(|_| bad())?;
        }
        if parts.next().is_some() {
            return Err(bad());
        }
        if let Some(&value) = out.iter().find(|v| !v.is_finite()) {
            return Err(SpatialError::OutOfRange {
                at: self.loc(node, element.to_string()),
                quantity: attr,
                value,
                expected: "a finite number",
            });
        }
        Ok(out)
    }

    fn number(
        &self,
        node: Node,
        attr: &'static str,
        element: &str,
        default: Option<f64>,
    ) -> Result<f64, SpatialError> {
        Ok(self.numbers::<1>(node, attr, element, default.map(|d| [d]))?[0])
    }

    /// `<origin xyz rpy>` (identity when absent).
    fn origin(&self, node: Node<'a, 'i>, element: &str) -> Result<Transform, SpatialError> {
        let Some(o) = self.child(node, "origin", element)? else {
            return Ok(Transform::IDENTITY);
        };
        let element = format!("{element} <origin>");
        let xyz = self.numbers(o, "xyz", &element, Some([0.0; 3]))?;
        let rpy = self.numbers(o, "rpy", &element, Some([0.0; 3]))?;
        Ok(Transform::from_xyz_rpy(xyz, rpy))
    }

    fn link(&self, node: Node<'a, 'i>) -> Result<LinkDescription, SpatialError> {
        let name = self.name(node, "link")?;
        let element = format!("link \"{}\"", printable(&name));
        let inertial = match self.child(node, "inertial", &element)? {
            None => None,
            Some(i) => Some(self.inertial(i, &format!("{element} <inertial>"))?),
        };
        Ok(LinkDescription {
            name,
            inertial,
            line: self.line(node),
        })
    }

    fn inertial(&self, node: Node<'a, 'i>, element: &str) -> Result<Inertial, SpatialError> {
        let origin = self.origin(node, element)?;
        let mass = self.required_child(node, "mass", element)?;
        let mass = self.number(mass, "value", &format!("{element} <mass>"), None)?;
        let inertia = self.required_child(node, "inertia", element)?;
        let e = format!("{element} <inertia>");
        let mut values = [0.0; 6];
        for (slot, attr) in values
            .iter_mut()
            .zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
        {
            *slot = self.number(inertia, attr, &e, None)?;
        }
        Ok(Inertial {
            origin,
            mass,
            inertia: values,
            line: self.line(node),
        })
    }

    fn joint(&self, node: Node<'a, 'i>) -> Result<JointDescription, SpatialError> {
        let name = self.name(node, "joint")?;
        let element = format!("joint \"{}\"", printable(&name));
        let kind = self.joint_type(node, &element)?;
        let link_of = |tag: &str| -> Result<String, SpatialError> {
            let n = self.required_child(node, tag, &element)?;
            let link = self.required(n, "link", format!("{element} <{tag}>"))?;
            // As written: a name longer than any link's matches none.
            Ok(link.to_string())
        };
        let (parent, child) = (link_of("parent")?, link_of("child")?);
        let origin = self.origin(node, &element)?;
        let axis = match self.child(node, "axis", &element)? {
            Some(a) => self.numbers(
                a,
                "xyz",
                &format!("{element} <axis>"),
                Some([1.0, 0.0, 0.0]),
            )?,
            None => [1.0, 0.0, 0.0],
        };
        let limits = self.limits(node, kind, &element)?;
        Ok(JointDescription {
            name,
            kind,
            parent,
            child,
            origin,
            axis: V3::from(axis),
            limits,
            line: self.line(node),
        })
    }

    fn joint_type(&self, node: Node<'a, 'i>, element: &str) -> Result<JointType, SpatialError> {
        let t = self.required(node, "type", element.to_string())?;
        let unsupported = |kind: &str, hint| SpatialError::UnsupportedJoint {
            at: self.loc(node, element.to_string()),
            kind: printable(&cut_to(kind, 64)),
            hint,
        };
        let kind = match t {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => {
                return Err(unsupported(
                    t,
                    " (the free-flyer root is chosen by the caller, Base::FreeFlyer)",
                ));
            }
            "planar" => return Err(unsupported(t, "")),
            _ => {
                return Err(unsupported(
                    t,
                    " (expected revolute, continuous, prismatic or fixed)",
                ));
            }
        };
        if let Some(m) = node.children().find(|n| n.has_tag_name("mimic")) {
            return Err(SpatialError::UnsupportedJoint {
                at: self.loc(m, format!("{element} <mimic>")),
                kind: "mimic".to_string(),
                hint: " (every joint is driven on its own)",
            });
        }
        Ok(kind)
    }

    /// `<limit>`: required for revolute and prismatic joints (lower and upper default to 0),
    /// optional for continuous ones (unbounded, effort and velocity kept).
    fn limits(
        &self,
        node: Node<'a, 'i>,
        kind: JointType,
        element: &str,
    ) -> Result<Option<Limits>, SpatialError> {
        let limit = match kind {
            JointType::Fixed => return Ok(None),
            JointType::Continuous => match self.child(node, "limit", element)? {
                Some(l) => l,
                None => return Ok(None),
            },
            _ => self.required_child(node, "limit", element)?,
        };
        let e = format!("{element} <limit>");
        let bounded = kind != JointType::Continuous;
        let (lower, upper) = if bounded {
            (
                self.number(limit, "lower", &e, Some(0.0))?,
                self.number(limit, "upper", &e, Some(0.0))?,
            )
        } else {
            (f64::NEG_INFINITY, f64::INFINITY)
        };
        Ok(Some(Limits {
            lower,
            upper,
            effort: self.number(limit, "effort", &e, None)?,
            velocity: self.number(limit, "velocity", &e, None)?,
        }))
    }
}
