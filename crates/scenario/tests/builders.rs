//! Each section of a scenario built on its own, as a library user would: the section's domain
//! value carries the paper's numbers by default, and a bad value is refused at its own key.

use spacearm_scenario::{
    PlantSpec, ReleaseSpec, Resources, SensorSpec, SimulationSpec, TrajectorySpec,
};
use spacearm_sim::SimError;

fn section<T: serde::de::DeserializeOwned>(text: &str) -> T {
    toml::from_str(text).unwrap()
}

fn key_of(e: SimError) -> String {
    match e {
        SimError::Invalid { key, .. } => key,
        other => panic!("expected a keyed error, got {other}"),
    }
}

#[test]
fn the_plant_section_alone_builds_table_4_on_the_ground() {
    let (plant, resolved) = section::<PlantSpec>("base = \"fixed\"\n").build().unwrap();
    // Table 4: two links of 1 m each on the ground; g = 9.8 written out.
    let arm = plant.model.arm();
    assert_eq!(plant.model.n_joints(), 2);
    let lengths: Vec<f64> = arm.links.iter().map(|l| l.a + l.b).collect();
    assert_eq!(lengths, [1.0, 1.0]);
    assert_eq!(resolved.g, Some(9.8));
    assert_eq!(
        plant.model.mount(),
        spacearm_planar::Mount::Fixed { g: 9.8 }
    );
    // A payload changes the simulated arm by its mass and leaves the designed one alone.
    let (p, _) = section::<PlantSpec>("base = \"fixed\"\n[perturbation]\npayload_mass = 5.0\n")
        .build()
        .unwrap();
    let added = p.simulated.total_mass() - p.model.total_mass();
    assert!((added - 5.0).abs() < 1e-12, "{added}");
    // Gravity on a free base is refused at plant.g.
    let e = section::<PlantSpec>("base = \"free\"\ng = 9.8\n")
        .build()
        .unwrap_err();
    assert_eq!(key_of(e), "plant.g");
}

#[test]
fn the_trajectory_section_alone_is_the_circle_of_eq_9() {
    let path = section::<TrajectorySpec>("kind = \"circle\"\n")
        .build(&Resources::default())
        .unwrap();
    // Centre (0.85, 0), radius 0.28, one lap in 10 s counter-clockwise from (1.13, 0).
    for t in [0.0, 1.3, 2.5, 7.1, 10.0] {
        let p = path.sample(t);
        let r = ((p.p.x - 0.85).powi(2) + p.p.y.powi(2)).sqrt();
        assert!((r - 0.28).abs() < 1e-15, "t = {t}: r = {r}");
        let speed = p.v.norm();
        assert!((speed - 0.28 * std::f64::consts::TAU / 10.0).abs() < 1e-15);
    }
    assert!(
        (path.sample(2.5).p.y - 0.28).abs() < 1e-15,
        "a quarter lap up"
    );
    let e = section::<TrajectorySpec>("kind = \"circle\"\nperiod = 0.0\n")
        .build(&Resources::default())
        .unwrap_err();
    assert_eq!(key_of(e), "trajectory.period");
}

#[test]
fn the_simulation_release_and_sensor_sections_alone() {
    let grid = section::<SimulationSpec>("").grid().unwrap();
    // 10 s at 0.01 s: 1000 periods, 1001 samples.
    assert_eq!((grid.duration, grid.dt, grid.steps), (10.0, 0.01, 1000));
    let e = section::<SimulationSpec>("duration = 10.0\ndt = 0.03\n")
        .grid()
        .unwrap_err();
    assert_eq!(key_of(e), "simulation.duration");
    let release: ReleaseSpec = section("at = 5.0\n");
    assert_eq!(release.sample(&grid).unwrap(), 500);
    let e = section::<ReleaseSpec>("at = 12.0\n")
        .sample(&grid)
        .unwrap_err();
    assert_eq!(key_of(e), "release.at");
    assert!(
        section::<SensorSpec>("").build().unwrap().is_none(),
        "no noise unless asked"
    );
}
