//! What the URDF reader and the model's checks say when they refuse a file: one line whatever
//! the names hold, the line where a file cut short ends, the bound an axis exceeds, and what is
//! really wrong when the mass matrix is singular (a massless subtree, a link too light beside
//! the rest, a massless free-flyer root, joints that can stand in for each other).

use spacearm_spatial::{Base, Model, SpatialError, parse_urdf, printable};

/// Two links on a revolute joint, with `{ARM}` for the arm's mass and inertia and `{BASE}` for
/// the base link's inertial.
const TEMPLATE: &str = r#"<?xml version="1.0"?>
<robot name="t">
  <link name="base">{BASE}</link>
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
      {ARM}
    </inertial>
  </link>
</robot>
"#;

const BASE_INERTIAL: &str = r#"<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>"#;

fn arm(mass: &str, moment: &str) -> String {
    format!(
        r#"<mass value="{mass}"/><inertia ixx="{moment}" ixy="0" ixz="0" iyy="{moment}" iyz="0" izz="{moment}"/>"#
    )
}

fn robot(base: &str, arm: &str) -> String {
    TEMPLATE.replace("{BASE}", base).replace("{ARM}", arm)
}

fn good() -> String {
    robot(BASE_INERTIAL, &arm("2", "0.1"))
}

fn refused(text: &str, base: Base) -> String {
    let e = Model::from_urdf(text, "t.urdf", base).expect_err("should be refused");
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "two lines: {msg}");
    msg
}

#[test]
fn the_good_robot_loads_on_both_bases() {
    for base in [Base::Fixed { g: 9.81 }, Base::ORBIT] {
        Model::from_urdf(&good(), "t.urdf", base).unwrap();
    }
}

#[test]
fn printable_escapes_line_breaks_and_keeps_the_rest() {
    assert_eq!(printable("elbow"), "elbow");
    assert_eq!(printable("é \"x\" 1.5"), "é \"x\" 1.5");
    assert_eq!(printable("a\nb\tc\r\0"), "a\\nb\\tc\\r\\u{0}");
    assert_eq!(printable("a\u{2028}b"), "a\\u{2028}b");
    assert_eq!(printable(&"x".repeat(1000)).len(), 256);
}

/// Names holding a line break (written `&#10;` in XML: a raw one in an attribute is read as a
/// space) are echoed escaped, in every error that names them.
#[test]
fn names_with_control_characters_stay_on_one_line() {
    let fixed = Base::Fixed { g: 9.81 };
    let text = good();
    // A link name in a duplicate and in a non-physical inertia.
    let dup = text.replace("<link name=\"arm\">", "<link name=\"base&#10;x\">");
    let dup = dup.replace("</robot>", "<link name=\"base&#10;x\"/></robot>");
    let msg = refused(&dup, fixed);
    assert!(msg.contains("link \"base\\nx\""), "{msg}");
    let bad_inertia = robot(BASE_INERTIAL, &arm("2", "-1"))
        .replace("<link name=\"arm\">", "<link name=\"a&#10;rm\">")
        .replace("<child link=\"arm\"/>", "<child link=\"a&#10;rm\"/>");
    let msg = refused(&bad_inertia, fixed);
    assert!(msg.contains("link \"a\\nrm\" <inertial>"), "{msg}");
    // A joint name, a link a joint names that does not exist, a second root.
    let joint = text.replace("name=\"j1\"", "name=\"j&#13;&#10;1\"");
    let msg = refused(&joint.replace("effort=\"10\"", "effort=\"-1\""), fixed);
    assert!(msg.contains("joint \"j\\r\\n1\""), "{msg}");
    let unknown = text.replace("<child link=\"arm\"/>", "<child link=\"ar&#9;m\"/>");
    let msg = refused(&unknown, fixed);
    assert!(msg.contains("\"ar\\tm\" is not defined"), "{msg}");
    let roots = text.replace("</robot>", "<link name=\"r&#10;2\"/></robot>");
    let msg = refused(&roots, fixed);
    assert!(msg.contains("\"r\\n2\""), "{msg}");
    // An unsupported joint type and a number that does not parse echo the text.
    let msg = refused(&text.replace("revolute", "ball&#10;joint"), fixed);
    assert!(msg.contains("ball\\njoint"), "{msg}");
    let msg = refused(&text.replace("xyz=\"0 0 1\"", "xyz=\"0&#10;0 x\""), fixed);
    assert!(msg.contains("0\\n0 x"), "{msg}");
    // The file name, and a frame asked for by name.
    let e = Model::from_urdf(&dup, "two\nlines.urdf", fixed).unwrap_err();
    assert!(e.to_string().starts_with("two\\nlines.urdf:"), "{e}");
    let model = Model::from_urdf(&text, "t.urdf", fixed).unwrap();
    let e = model.frame_id("tool\nx").unwrap_err().to_string();
    assert_eq!(e, "no frame named \"tool\\nx\"");
    // A root tag that is not <robot>.
    let e = parse_urdf("<a&#10;b/>", "t.urdf").map(|_| ()).unwrap_err();
    assert!(!e.to_string().contains('\n'), "{e}");
}

/// A file cut short is reported where it ends, not at 1:1 (the XML parser gives no position
/// for what it finds at the end of the text).
#[test]
fn a_file_cut_short_is_reported_where_it_ends() {
    let shipped = include_str!("../models/industrial6.urdf");
    let lines: Vec<&str> = shipped.lines().collect();
    assert!(lines.len() > 60);
    let cut = lines[..55].join("\n") + "\n";
    let e = parse_urdf(&cut, "cut.urdf").map(|_| ()).unwrap_err();
    let col = lines[54].chars().count() + 1;
    assert!(
        e.to_string().starts_with(&format!("cut.urdf:55:{col}: ")),
        "{e}"
    );
    assert!(matches!(e, SpatialError::Xml { line: 55, .. }), "{e:?}");
    // Cut inside a tag: the parser's own position, still the line of the cut.
    let at = shipped.find("<joint").unwrap() + 3;
    let line = shipped[..at].lines().count();
    let e = parse_urdf(&shipped[..at], "cut.urdf")
        .map(|_| ())
        .unwrap_err();
    assert!(
        matches!(e, SpatialError::Xml { line: l, .. } if l == line),
        "{e:?}"
    );
    // An empty file has no root element: where it ends is 1:1, truly.
    let e = parse_urdf("", "empty.urdf").map(|_| ()).unwrap_err();
    assert!(e.to_string().starts_with("empty.urdf:1:1: "), "{e}");
    // A DTD is refused where it stands.
    let dtd = "<?xml version=\"1.0\"?>\n\n<!DOCTYPE robot>\n<robot name=\"x\"/>";
    let e = parse_urdf(dtd, "d.urdf").map(|_| ()).unwrap_err();
    assert!(e.to_string().starts_with("d.urdf:3:1: "), "{e}");
}

#[test]
fn an_axis_too_long_is_refused_with_its_bound() {
    let text = good().replace("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 1e5\"/>");
    let msg = refused(&text, Base::Fixed { g: 9.81 });
    assert!(
        msg.contains("100000.0") && msg.contains("up to 1e4"),
        "{msg}"
    );
    // Up to the bound, only the direction counts.
    let ok = good().replace("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 1e4\"/>");
    Model::from_urdf(&ok, "t.urdf", Base::Fixed { g: 9.81 }).unwrap();
}

#[test]
fn a_massless_subtree_is_called_so() {
    let text = robot(BASE_INERTIAL, "").replace(
        "    <inertial>\n      <origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/>\n      \n    </inertial>\n",
        "",
    );
    let msg = refused(&text, Base::Fixed { g: 9.81 });
    assert!(
        msg.contains("joint \"j1\"") && msg.contains("a massless subtree"),
        "{msg}"
    );
}

/// 1e-9 kg beside a 1 kg free-flying base, its centre of mass on the axis: the pivot is below
/// the relative bound, but the subtree is not massless.
#[test]
fn a_link_too_light_beside_the_rest_is_not_called_massless() {
    let text = robot(BASE_INERTIAL, &arm("1e-9", "1e-13"))
        .replace("<origin xyz=\"0.1 0 0\"", "<origin xyz=\"0 0 0\"");
    // On the free-flyer beside the base's 1 kg; bolted down, alone, it is all there is.
    Model::from_urdf(&text, "t.urdf", Base::Fixed { g: 9.81 }).unwrap();
    let msg = refused(&text, Base::ORBIT);
    assert!(!msg.contains("massless"), "{msg}");
    assert!(
        msg.contains("joint \"j1\"")
            && msg.contains("moves only 1e-13 kg·m²")
            && msg.contains("(1e-9 kg)")
            && msg.contains("less than 1e-12"),
        "{msg}"
    );
}

/// 11 kg on the joint of a free-flyer whose root link has no mass: the base turns instead of
/// the arm. On a fixed base the same robot is fine.
#[test]
fn a_massless_free_flyer_root_is_blamed_not_the_subtree() {
    let text = robot("", &arm("11", "0.5"));
    Model::from_urdf(&text, "t.urdf", Base::Fixed { g: 9.81 }).unwrap();
    let msg = refused(&text, Base::ORBIT);
    assert!(!msg.contains("massless subtree"), "{msg}");
    assert!(
        msg.contains("joint \"j1\"")
            && msg.contains("moves 11 kg")
            && msg.contains("root link \"base\" is massless"),
        "{msg}"
    );
    // Nothing at all: the free-flyer itself.
    let none = robot("", "").replace(
        "    <inertial>\n      <origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/>\n      \n    </inertial>\n",
        "",
    );
    let msg = refused(&none, Base::ORBIT);
    assert!(
        msg.contains("free-flyer root link \"base\"") && msg.contains("0 kg in all"),
        "{msg}"
    );
}

/// A joint whose axis lines up with an earlier one's across massless links: its subtree has
/// mass, but the joints before it can make the same motion.
#[test]
fn joints_that_stand_in_for_each_other_are_named() {
    let text = r#"<robot name="g">
  <link name="base"><inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="yaw" type="continuous"><parent link="base"/><child link="ring"/><axis xyz="0 0 1"/></joint>
  <link name="ring"/>
  <joint name="spin" type="continuous"><parent link="ring"/><child link="body"/><axis xyz="0 0 1"/></joint>
  <link name="body"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
</robot>"#;
    let msg = refused(text, Base::Fixed { g: 9.81 });
    assert!(!msg.contains("massless subtree"), "{msg}");
    assert!(
        msg.contains("joint \"spin\"")
            && msg.contains("moves 0.3 kg·m² about its axis (2 kg)")
            && msg.contains("joints before it"),
        "{msg}"
    );
}

/// A fixed-base tree with no moving joint is a model of its own: nv = 0, every quantity empty.
#[test]
fn a_tree_with_no_moving_joint_has_an_empty_configuration() {
    let text = r#"<robot name="statue">
  <link name="base"><inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="weld" type="fixed"><parent link="base"/><child link="tip"/><origin xyz="0 0 1"/></joint>
  <link name="tip"/>
</robot>"#;
    let model = Model::from_urdf(text, "s.urdf", Base::Fixed { g: 9.81 }).unwrap();
    assert_eq!((model.nq(), model.nv(), model.n_actuated()), (0, 0, 0));
    let mut d = model.data();
    assert_eq!(
        model.forward_dynamics(&mut d, &[], &[], &[]).unwrap().len(),
        0
    );
    assert_eq!(model.mass_matrix(&mut d, &[]).unwrap().len(), 0);
    // Nothing moves, so nothing has energy: +0, not an empty sum's -0.
    let ke = model.kinetic_energy(&mut d, &[], &[]).unwrap();
    let pe = model.potential_energy(&mut d, &[]).unwrap();
    assert!(ke == 0.0 && ke.is_sign_positive(), "{ke:?}");
    assert!(pe == 0.0 && pe.is_sign_positive(), "{pe:?}");
    let tip = model.frame_id("tip").unwrap();
    let x = model.frame_placement(&mut d, &[], tip).unwrap();
    assert_eq!(x.translation.z, 1.0);
}

/// Near a gimbal lock (the outer and inner axes of a three-axis gimbal in line, massless rings
/// between) the ABA's articulated inertia is not positive definite: an error of the
/// configuration, whatever the torques.
#[test]
fn the_aba_at_a_gimbal_lock_is_an_error() {
    let text = r#"<robot name="gimbal">
  <link name="base"><inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="yaw" type="continuous"><parent link="base"/><child link="ring1"/><axis xyz="0 0 1"/></joint>
  <link name="ring1"/>
  <joint name="pitch" type="continuous"><parent link="ring1"/><child link="ring2"/><axis xyz="0 1 0"/></joint>
  <link name="ring2"/>
  <joint name="roll" type="continuous"><parent link="ring2"/><child link="body"/><axis xyz="1 0 0"/></joint>
  <link name="body"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
</robot>"#;
    let model = Model::from_urdf(text, "g.urdf", Base::Fixed { g: 9.81 }).unwrap();
    let mut d = model.data();
    let lock = [0.0, std::f64::consts::FRAC_PI_2, 0.0];
    for tau in [[0.0; 3], [1.0, -2.0, 3.0]] {
        let e = model
            .forward_dynamics(&mut d, &lock, &[0.0; 3], &tau)
            .unwrap_err();
        assert!(
            matches!(e, SpatialError::NotPositiveDefinite { .. }),
            "{e:?}"
        );
    }
    model
        .forward_dynamics(&mut d, &[0.0, 0.5, 0.0], &[0.0; 3], &[1.0, -2.0, 3.0])
        .unwrap();
}
