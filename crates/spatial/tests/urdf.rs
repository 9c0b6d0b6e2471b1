//! URDF import: what is read (inertial frames, axes, limits, fixed links merged and kept as
//! frames), and every refusal with the file, line and element it names; mutated files never make
//! the reader or the model panic.

use proptest::prelude::*;
use spacearm_spatial::{Base, JointKind, Model, SpatialError, V3, parse_urdf};

const FILE: &str = "t.urdf";

/// A valid two-link robot; tests edit it with `replace`.
const GOOD: &str = r#"<?xml version="1.0"?>
<robot name="t">
  <link name="base">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual><geometry><mesh filename="whatever.stl"/></geometry></visual>
  </link>
</robot>
"#;

/// 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} not in the text"));
    text[..at].lines().count() + usize::from(text[..at].ends_with('\n'))
}

fn load(text: &str) -> Result<Model, SpatialError> {
    Model::from_urdf(text, FILE, Base::Fixed { g: 9.81 })
}

/// The error of `text`, checked to name `t.urdf:<line of needle>` and `element`.
fn refused(text: &str, needle: &str, element: &str) -> SpatialError {
    let err = load(text).expect_err("should be refused");
    let msg = err.to_string();
    let line = line_of(text, needle);
    assert!(
        msg.starts_with(&format!("{FILE}:{line}:")),
        "expected line {line}: {msg}"
    );
    assert!(msg.contains(element), "expected {element}: {msg}");
    err
}

#[test]
fn a_valid_file_gives_joints_frames_limits_and_inertias() {
    let model = load(GOOD).unwrap();
    assert_eq!((model.nq(), model.nv(), model.n_actuated()), (1, 1, 1));
    let j = &model.joints()[0];
    assert_eq!(j.name, "j1");
    assert_eq!(j.line, line_of(GOOD, "<joint name=\"j1\""));
    let l = j.limits.unwrap();
    assert_eq!(
        (l.lower, l.upper, l.effort, l.velocity),
        (-1.0, 1.0, 10.0, 1.0)
    );
    assert_eq!(j.placement.translation, V3::new(0.0, 0.0, 0.5));
    // The fixed root is the world: only the arm's mass moves.
    assert_eq!(model.total_mass(), 2.0);
    let names: Vec<_> = model.frames().iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["base", "arm"]);
    assert_eq!(model.frame_id("arm").unwrap(), model.end_effector());
    let err = model.frame_id("nothing").unwrap_err();
    assert_eq!(err.to_string(), "no frame named \"nothing\"");
}

#[test]
fn axes_default_to_x_and_are_normalised() {
    let no_axis = GOOD.replace("    <axis xyz=\"0 0 1\"/>\n", "");
    let m = load(&no_axis).unwrap();
    assert_eq!(m.joints()[0].kind, JointKind::Revolute { axis: V3::x() });
    let long_axis = GOOD.replace("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 3 4\"/>");
    let m = load(&long_axis).unwrap();
    assert_eq!(
        m.joints()[0].kind,
        JointKind::Revolute {
            axis: V3::new(0.0, 0.6, 0.8)
        }
    );
}

#[test]
fn the_inertial_frame_rotates_the_tensor_into_the_link() {
    // A rod along its inertial z (small axial moment), turned onto the link's x by pitch π/2:
    // in the link frame the small moment is about x.
    let rod = GOOD.replace(
        "<origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"2\"/>\n      <inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/>",
        "<origin xyz=\"0.1 0 0\" rpy=\"0 1.5707963267948966 0\"/>\n      <mass value=\"2\"/>\n      <inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.002\"/>",
    );
    let m = load(&rod).unwrap();
    let i = m.body_inertia(0).unwrap();
    let ic = i.inertia_com();
    assert!(
        (ic[(0, 0)] - 0.002).abs() < 1e-15 && (ic[(2, 2)] - 0.1).abs() < 1e-15,
        "{ic}"
    );
    assert!((i.com() - V3::new(0.1, 0.0, 0.0)).norm() < 1e-15);
}

#[test]
fn fixed_links_merge_into_their_body_and_stay_frames() {
    let text = std::fs::read_to_string(format!(
        "{}/models/industrial6.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let model = Model::from_urdf(&text, "industrial6.urdf", Base::Fixed { g: 9.81 }).unwrap();
    assert_eq!(model.n_actuated(), 6);
    // The flange (0.3 kg) carries the tool (0.5 kg) merged through the fixed tool joint.
    let flange = model.body_inertia(5).unwrap();
    assert!((flange.mass() - 0.8).abs() < 1e-15);
    // Centres: flange at x = 0.015; the tool's 0.05 m behind the tool point at x = 0.13 along
    // the tool's z, which the pitch π/2 of the tool joint turns onto the flange's x.
    let com = (0.3 * 0.015 + 0.5 * (0.13 - 0.05)) / 0.8;
    assert!(
        (flange.com() - V3::new(com, 0.0, 0.0)).norm() < 1e-9,
        "{}",
        flange.com()
    );
    let tool = model.frame_id("tool").unwrap();
    assert_eq!(model.end_effector(), tool);
    assert_eq!(model.frames()[tool].parent, Some(5));
    // The pedestal is fixed to the world: its 15 kg count nowhere.
    assert!((model.total_mass() - (6.0 + 8.0 + 5.0 + 1.5 + 1.0 + 0.3 + 0.5)).abs() < 1e-12);
    let sc = std::fs::read_to_string(format!(
        "{}/models/spacecraft7.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let free = Model::from_urdf(&sc, "spacecraft7.urdf", Base::ORBIT).unwrap();
    // Bus and both panels are one body on the free-flyer.
    assert!((free.body_inertia(0).unwrap().mass() - 430.0).abs() < 1e-12);
    assert_eq!((free.nq(), free.nv()), (14, 13));
    assert_eq!(free.frames()[free.end_effector()].name, "tool");
    assert!(matches!(
        free.joints()[1].kind,
        JointKind::Continuous { .. }
    ));
    assert_eq!(free.joints()[1].limits.unwrap().lower, f64::NEG_INFINITY);
}

#[test]
fn a_missing_mass_names_the_inertial() {
    let text = GOOD.replace("      <mass value=\"2\"/>\n", "");
    let e = refused(
        &text,
        "<inertial>\n      <origin xyz=\"0.1",
        "link \"arm\" <inertial>",
    );
    assert!(
        matches!(e, SpatialError::Missing { ref what, .. } if what == "<mass>"),
        "{e:?}"
    );
}

#[test]
fn unknown_links_two_parents_cycles_and_several_roots() {
    let text = GOOD.replace("<parent link=\"base\"/>", "<parent link=\"nowhere\"/>");
    let e = refused(&text, "<joint name=\"j1\"", "joint \"j1\"");
    assert!(
        e.to_string()
            .contains("parent link \"nowhere\" is not defined"),
        "{e}"
    );
    let text = GOOD.replace("<child link=\"arm\"/>", "<child link=\"nowhere\"/>");
    let e = refused(&text, "<joint name=\"j1\"", "joint \"j1\"");
    assert!(matches!(e, SpatialError::UnknownLink { role: "child", .. }));

    let second = "  <joint name=\"j2\" type=\"fixed\"><parent link=\"base\"/><child link=\"arm\"/></joint>\n</robot>";
    let text = GOOD.replace("</robot>", second);
    let e = refused(&text, "<joint name=\"j2\"", "joint \"j2\"");
    assert!(
        matches!(e, SpatialError::TwoParents { ref first_joint, .. } if first_joint == "j1"),
        "{e:?}"
    );

    // arm → base closes the loop: no link is left without a parent.
    let back = "  <joint name=\"j2\" type=\"fixed\"><parent link=\"arm\"/><child link=\"base\"/></joint>\n</robot>";
    let e = load(&GOOD.replace("</robot>", back)).unwrap_err();
    assert!(matches!(e, SpatialError::Cycle { .. }), "{e:?}");
    assert!(e.to_string().starts_with("t.urdf:"), "{e}");
    // A loop beside a proper root: its links are never reached from the root.
    let ring = "  <link name=\"a\"/><link name=\"b\"/>\n  <joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n  <joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n</robot>";
    let text = GOOD.replace("</robot>", ring);
    let e = load(&text).unwrap_err();
    assert!(matches!(e, SpatialError::Cycle { .. }), "{e:?}");
    let line = e.to_string();
    assert!(
        line.starts_with(&format!("t.urdf:{}:", line_of(&text, "<joint name=\"ab\"")))
            || line.starts_with(&format!("t.urdf:{}:", line_of(&text, "<joint name=\"ba\""))),
        "{line}"
    );

    let text = GOOD.replace("</robot>", "  <link name=\"loose\"/>\n</robot>");
    let e = refused(&text, "<link name=\"loose\"", "link \"loose\"");
    assert!(
        matches!(e, SpatialError::SeveralRoots { ref first, ref second, .. } if first == "base" && second == "loose")
    );
}

#[test]
fn non_physical_inertias_are_refused() {
    let arm = "<mass value=\"2\"/>\n      <inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/>";
    let at = "<inertial>\n      <origin xyz=\"0.1";
    let with = |mass: &str, inertia: &str| {
        GOOD.replace(
            arm,
            &format!("<mass value=\"{mass}\"/>\n      <inertia {inertia}/>"),
        )
    };
    let diag = |x: f64, y: f64, z: f64| {
        format!("ixx=\"{x}\" ixy=\"0\" ixz=\"0\" iyy=\"{y}\" iyz=\"0\" izz=\"{z}\"")
    };
    let e = refused(
        &with("-2", &diag(0.1, 0.1, 0.1)),
        at,
        "link \"arm\" <inertial>",
    );
    assert!(matches!(e, SpatialError::NegativeMass { mass, .. } if mass == -2.0));
    let e = refused(
        &with("2", &diag(0.1, 0.1, -0.01)),
        at,
        "not positive definite",
    );
    assert!(matches!(e, SpatialError::NonPhysicalInertia { .. }));
    // Products of inertia too large for the moments: an eigenvalue below zero.
    let e = refused(
        &with(
            "2",
            "ixx=\"0.1\" ixy=\"0.2\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"",
        ),
        at,
        "not positive definite",
    );
    assert!(matches!(e, SpatialError::NonPhysicalInertia { moments, .. } if moments[0] < 0.0));
    let e = refused(&with("2", &diag(0.1, 0.1, 0.5)), at, "triangle inequality");
    assert!(
        matches!(e, SpatialError::NonPhysicalInertia { moments, .. } if moments == [0.1, 0.1, 0.5])
    );
    refused(
        &with("2", &diag(0.0, 0.0, 0.0)),
        at,
        "not positive definite",
    );
    refused(
        &with("0", &diag(0.1, 0.1, 0.1)),
        at,
        "rotational inertia without mass",
    );
    // A flat plate sits on the triangle inequality's boundary and is accepted.
    assert!(load(&with("2", &diag(0.1, 0.2, 0.3))).is_ok());
}

#[test]
fn numbers_must_parse_be_finite_and_bounded() {
    let at = "<origin xyz=\"0 ";
    let e = refused(
        &GOOD.replace("xyz=\"0 0 0.5\"", "xyz=\"0 nan 0.5\""),
        at,
        "joint \"j1\" <origin>",
    );
    assert!(matches!(e, SpatialError::OutOfRange { quantity: "xyz", value, .. } if value.is_nan()));
    let e = refused(
        &GOOD.replace("xyz=\"0 0 0.5\"", "xyz=\"0 0 inf\""),
        at,
        "joint \"j1\" <origin>",
    );
    assert!(matches!(e, SpatialError::OutOfRange { .. }));
    let e = refused(
        &GOOD.replace("xyz=\"0 0 0.5\"", "xyz=\"0 0\""),
        at,
        "joint \"j1\" <origin>",
    );
    assert!(matches!(
        e,
        SpatialError::BadNumber {
            attribute: "xyz",
            expected: "three numbers",
            ..
        }
    ));
    let e = refused(
        &GOOD.replace("xyz=\"0 0 0.5\"", "xyz=\"0 0 0.5 1\""),
        at,
        "xyz=\"0 0 0.5 1\"",
    );
    assert!(matches!(e, SpatialError::BadNumber { .. }));
    let e = refused(
        &GOOD.replace("<mass value=\"2\"/>", "<mass value=\"two\"/>"),
        "<mass value=\"two\"",
        "link \"arm\" <inertial> <mass>",
    );
    assert!(matches!(e, SpatialError::BadNumber { ref text, .. } if text == "two"));
    let e = refused(
        &GOOD.replace("xyz=\"0 0 0.5\"", "xyz=\"0 0 1e5\""),
        "<joint name=\"j1\"",
        "joint \"j1\"",
    );
    assert!(matches!(
        e,
        SpatialError::OutOfRange {
            quantity: "origin xyz",
            ..
        }
    ));
    let e = refused(
        &GOOD.replace("<mass value=\"2\"/>", "<mass value=\"1e12\"/>"),
        "<inertial>\n      <origin xyz=\"0.1",
        "link \"arm\"",
    );
    assert!(matches!(
        e,
        SpatialError::OutOfRange {
            quantity: "mass",
            ..
        }
    ));
}

#[test]
fn joint_axes_types_and_limits() {
    let at = "<joint name=\"j1\"";
    let e = refused(
        &GOOD.replace("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>"),
        at,
        "joint \"j1\"",
    );
    assert!(matches!(
        e,
        SpatialError::ZeroAxis {
            axis: [0.0, 0.0, 0.0],
            ..
        }
    ));
    for (kind, hint) in [
        ("planar", ""),
        ("floating", "Base::FreeFlyer"),
        ("ball", "expected revolute"),
    ] {
        let e = refused(
            &GOOD.replace("type=\"revolute\"", &format!("type=\"{kind}\"")),
            at,
            "joint \"j1\"",
        );
        assert!(matches!(e, SpatialError::UnsupportedJoint { .. }), "{e:?}");
        assert!(e.to_string().contains(hint), "{e}");
    }
    let mimic = GOOD.replace(
        "<axis xyz=\"0 0 1\"/>",
        "<axis xyz=\"0 0 1\"/>\n    <mimic joint=\"j0\"/>",
    );
    let e = refused(&mimic, "<mimic", "joint \"j1\" <mimic>");
    assert!(matches!(e, SpatialError::UnsupportedJoint { ref kind, .. } if kind == "mimic"));
    let no_limit = GOOD.replace(
        "    <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/>\n",
        "",
    );
    let e = refused(&no_limit, at, "joint \"j1\"");
    assert!(matches!(e, SpatialError::Missing { ref what, .. } if what == "<limit>"));
    // A continuous joint needs none, and its lower and upper are unbounded.
    let continuous = no_limit.replace("type=\"revolute\"", "type=\"continuous\"");
    assert_eq!(load(&continuous).unwrap().joints()[0].limits, None);
    let e = refused(
        &GOOD.replace("lower=\"-1\" upper=\"1\"", "lower=\"1\" upper=\"-1\""),
        at,
        "joint \"j1\"",
    );
    assert!(matches!(
        e,
        SpatialError::OutOfRange {
            quantity: "limit lower",
            ..
        }
    ));
    let e = refused(
        &GOOD.replace("effort=\"10\"", "effort=\"-10\""),
        at,
        "joint \"j1\"",
    );
    assert!(matches!(
        e,
        SpatialError::OutOfRange {
            quantity: "limit effort",
            ..
        }
    ));
    let e = refused(
        &GOOD.replace(" effort=\"10\"", ""),
        "<limit",
        "joint \"j1\" <limit>",
    );
    assert!(matches!(e, SpatialError::Missing { ref what, .. } if what == "attribute effort"));
}

#[test]
fn duplicates_and_names() {
    let e = refused(
        &GOOD.replace("<link name=\"arm\">", "<link name=\"base\">"),
        "<link name=\"base\">\n    <inertial>\n      <origin",
        "link \"base\"",
    );
    assert!(
        matches!(e, SpatialError::Duplicate { first_line: 3, .. }),
        "{e:?}"
    );
    let second = "  <joint name=\"j1\" type=\"fixed\"><parent link=\"arm\"/><child link=\"tip\"/></joint>\n  <link name=\"tip\"/>\n</robot>";
    let text = GOOD.replace("</robot>", second);
    let e = refused(&text, "<joint name=\"j1\" type=\"fixed\"", "joint \"j1\"");
    assert!(matches!(e, SpatialError::Duplicate { .. }));
    let two = GOOD.replace(
        "</inertial>\n    <visual>",
        "</inertial>\n    <inertial><mass value=\"1\"/></inertial>\n    <visual>",
    );
    let e = refused(&two, "<inertial><mass", "link \"arm\" <inertial>");
    assert!(matches!(e, SpatialError::Duplicate { .. }));
    let long = "x".repeat(300);
    let e = refused(
        &GOOD.replace("<link name=\"arm\">", &format!("<link name=\"{long}\">")),
        "<link name=\"xxx",
        "<link>",
    );
    assert!(matches!(
        e,
        SpatialError::OutOfRange {
            quantity: "name length",
            ..
        }
    ));
    let e = refused(
        &GOOD.replace("<link name=\"arm\">", "<link>"),
        "<link>",
        "<link>",
    );
    assert!(matches!(e, SpatialError::Missing { ref what, .. } if what == "attribute name"));
}

#[test]
fn malformed_xml_and_foreign_roots() {
    let e = load(&GOOD.replace("</joint>", "</joinx>")).unwrap_err();
    assert!(matches!(e, SpatialError::Xml { line: 15, .. }), "{e:?}");
    assert!(e.to_string().starts_with("t.urdf:15:"), "{e}");
    let dtd = GOOD.replace(
        "<robot name=\"t\">",
        "<!DOCTYPE robot [<!ENTITY a \"aaaa\">]>\n<robot name=\"t\">",
    );
    assert!(matches!(load(&dtd).unwrap_err(), SpatialError::Xml { .. }));
    let e = load("<model name=\"x\"/>").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("t.urdf:1: <model>: missing a <robot> root element"),
        "{e}"
    );
    let e = load("<robot name=\"x\"/>").unwrap_err();
    assert!(matches!(e, SpatialError::NoLinks { .. }));
}

#[test]
fn sizes_are_bounded_before_anything_is_built() {
    let mut text = String::from("<robot name=\"big\">\n");
    for i in 0..1001 {
        text.push_str(&format!("<link name=\"l{i}\"/>\n"));
    }
    text.push_str("</robot>\n");
    let e = load(&text).unwrap_err();
    assert!(
        matches!(
            e,
            SpatialError::TooLarge {
                what: "links",
                count: 1001,
                max: 1000,
                ..
            }
        ),
        "{e:?}"
    );
    let huge = format!("<robot name=\"x\"><!--{}--></robot>", " ".repeat(17 << 20));
    let e = load(&huge).unwrap_err();
    assert!(
        matches!(e, SpatialError::TooLarge { what: "bytes", .. }),
        "{e:?}"
    );
}

#[test]
fn a_joint_moving_no_mass_is_refused() {
    // The arm without an inertial: joint j1 moves nothing and M is singular.
    let start = GOOD
        .find("    <inertial>\n      <origin xyz=\"0.1")
        .unwrap();
    let end = GOOD[start..].find("</inertial>\n").unwrap() + start + "</inertial>\n".len();
    let text = format!("{}{}", &GOOD[..start], &GOOD[end..]);
    let e = refused(&text, "<joint name=\"j1\"", "joint \"j1\"");
    assert!(
        matches!(e, SpatialError::MassMatrixSingular { .. }),
        "{e:?}"
    );
}

#[test]
fn evaluation_errors_name_the_argument() {
    let m = load(GOOD).unwrap();
    let mut d = m.data();
    let e = m
        .forward_dynamics(&mut d, &[0.0, 1.0], &[0.0], &[0.0])
        .unwrap_err();
    assert_eq!(e.to_string(), "q has 2 values, expected 1");
    let e = m
        .inverse_dynamics(&mut d, &[0.0], &[f64::NAN], &[0.0])
        .unwrap_err();
    assert!(matches!(
        e,
        SpatialError::NotFinite {
            what: "v",
            index: 0,
            ..
        }
    ));
    assert!(matches!(
        m.frame_jacobian(&mut d, &[0.0], 7),
        Err(SpatialError::FrameIndex { index: 7, count: 2 })
    ));
    let free = Model::from_urdf(GOOD, FILE, Base::ORBIT).unwrap();
    let mut d = free.data();
    let e = free.mass_matrix(&mut d, &[0.0; 8]).unwrap_err();
    assert!(matches!(e, SpatialError::ZeroQuaternion { .. }));
    assert!(matches!(
        Model::from_urdf(GOOD, FILE, Base::Fixed { g: -1.0 }),
        Err(SpatialError::InvalidGravity { .. })
    ));
    // The ODE refuses states and derivative buffers of the wrong size instead of slicing them.
    use spacearm_integrate::OdeSystem;
    let mut ode = spacearm_spatial::TreeOde::new(&m);
    let (x, mut short) = (vec![0.0; 2], vec![0.0; 1]);
    let e = ode.derivative(0.0, &x, &mut short).unwrap_err();
    assert!(matches!(
        e,
        SpatialError::Dimension {
            what: "derivative",
            expected: 2,
            got: 1
        }
    ));
    let e = ode
        .derivative(0.0, &vec![0.0; 3], &mut vec![0.0; 3])
        .unwrap_err();
    assert!(matches!(
        e,
        SpatialError::Dimension {
            what: "state [q; v]",
            ..
        }
    ));
}

/// Byte-level mutations of the shipped files: the reader and the model either accept the text
/// or refuse it with a message that names the file; evaluating what they accept never panics.
fn mutate(text: &str, ops: &[(u8, usize, usize, usize)]) -> String {
    const TOKENS: [&str; 14] = [
        "<",
        ">",
        "\"",
        "/",
        "nan",
        "-1e308",
        "1e309",
        "0",
        " ",
        "<link name=\"x\"/>",
        "<joint ",
        "&amp;",
        "<!DOCTYPE x>",
        "-",
    ];
    let mut bytes = text.as_bytes().to_vec();
    for &(op, a, b, t) in ops {
        let n = bytes.len().max(1);
        let (a, b) = (a % n, b % n);
        let lo = a.min(b);
        let hi = a.max(b).min(lo + 40);
        match op % 4 {
            0 => {
                bytes.drain(lo..hi.min(bytes.len()));
            }
            1 => {
                let tok = TOKENS[t % TOKENS.len()].as_bytes();
                bytes.splice(lo..lo, tok.iter().copied());
            }
            2 => {
                let piece: Vec<u8> = bytes[lo..hi.min(bytes.len())].to_vec();
                bytes.splice(hi.min(bytes.len())..hi.min(bytes.len()), piece);
            }
            _ => {
                if lo < bytes.len() && bytes[lo].is_ascii_digit() {
                    bytes[lo] = b"0123456789"[t % 10];
                } else if lo < bytes.len() {
                    bytes[lo] = b"<>\"/ x-.e9"[t % 10];
                }
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn mutated_files_never_panic(
        which in 0..3usize,
        free in any::<bool>(),
        ops in prop::collection::vec((any::<u8>(), any::<usize>(), any::<usize>(), any::<usize>()), 1..6),
    ) {
        let name = ["paper_arm", "industrial6", "spacecraft7"][which];
        let text = std::fs::read_to_string(format!("{}/models/{name}.urdf", env!("CARGO_MANIFEST_DIR"))).unwrap();
        let mutated = mutate(&text, &ops);
        let base = if free { Base::ORBIT } else { Base::Fixed { g: 9.81 } };
        let _ = parse_urdf(&mutated, "fuzz.urdf");
        match Model::from_urdf(&mutated, "fuzz.urdf", base) {
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.starts_with("fuzz.urdf"), "{msg}");
                prop_assert!(!msg.contains('\n'), "{msg}");
            }
            Ok(m) => {
                let mut d = m.data();
                let q = m.neutral();
                let v = vec![0.3; m.nv()];
                let tau = vec![1.0; m.n_actuated()];
                let _ = m.forward_dynamics(&mut d, &q, &v, &tau);
                let _ = m.mass_matrix(&mut d, &q);
                let _ = m.generalized_jacobian(&mut d, &q, m.end_effector());
            }
        }
    }
}
