//! Tracking measures shared by the closed-loop tests.

/// The end effector's distance from the desired point, world frame (3D for a spatial tree,
/// the plane for the planar arm), at every sample from `t0` on: its RMS and its last value.
pub fn world_error_after(rec: &spacearm_sim::Record, t0: f64) -> (f64, f64) {
    let e: Vec<f64> = (0..rec.t.len())
        .filter(|&k| rec.t[k] >= t0)
        .map(|k| {
            let dz = if rec.spatial() {
                rec.z_des[k] - rec.z[k]
            } else {
                0.0
            };
            (rec.x_des[k] - rec.x[k])
                .hypot(rec.y_des[k] - rec.y[k])
                .hypot(dz)
        })
        .collect();
    let rms = (e.iter().map(|v| v * v).sum::<f64>() / e.len() as f64).sqrt();
    (rms, *e.last().unwrap())
}
