//! The two recursions of a planar chain, written once and used by every path: the outward pass
//! (positions, velocities, velocity-product accelerations) and the inward pass (suffix sums for
//! the mass matrix, Newton–Euler for the generalized force).
//!
//! Neither owns storage. The outward pass hands each body's frame to a visitor; the inward pass
//! reads per-body slices and hands its results to a [`Sink`]. Both are `#[inline(always)]`, so a
//! caller with stack arrays of a constant length (`fast.rs`) gets loops the compiler unrolls,
//! and a caller with the `Vec`s of [`crate::Data`] (`dynamics.rs`, `aba.rs`) gets the same
//! arithmetic, operation for operation, at any length.
//!
//! Positions are relative to the root (world origin, or the base centroid), so that a base that
//! drifts far away costs no precision; velocities are absolute.

use crate::chain::Body;
use crate::data::V2;

#[inline(always)]
pub(crate) fn cross(a: V2, b: V2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[inline(always)]
pub(crate) fn dot(a: V2, b: V2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// One body as the outward pass finds it. Without rates the last four fields are zero.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    pub pivot: V2,
    pub com: V2,
    /// Absolute angular velocity.
    pub omega: f64,
    pub pivot_vel: V2,
    pub com_vel: V2,
    /// Velocity-product acceleration of the centroid (the part of c̈ not due to q̈).
    pub com_acc: V2,
}

/// Outward pass over `bodies` with one relative angle each (`angles`), and with `rates` (one
/// relative rate each, and the root's velocity) when velocities are wanted. Calls
/// `visit(j, frame)` for every body in chain order and returns the tip (the last body's outer
/// point), relative to the root.
#[inline(always)]
pub(crate) fn outward(
    bodies: &[Body],
    angles: &[f64],
    rates: Option<(&[f64], V2)>,
    mut visit: impl FnMut(usize, &Frame),
) -> V2 {
    let (mut phi, mut omega) = (0.0, 0.0);
    let mut p = [0.0, 0.0];
    let mut acc = [0.0, 0.0];
    let mut vel = rates.map_or([0.0, 0.0], |r| r.1);
    for j in 0..bodies.len() {
        let body = &bodies[j];
        phi += angles[j];
        let (s, c) = phi.sin_cos();
        let u = [-s, c];
        let mut frame = Frame {
            pivot: p,
            com: [p[0] + body.to_com * u[0], p[1] + body.to_com * u[1]],
            omega: 0.0,
            pivot_vel: [0.0, 0.0],
            com_vel: [0.0, 0.0],
            com_acc: [0.0, 0.0],
        };
        if let Some((rates, _)) = rates {
            omega += rates[j];
            // du/dt = ω ẑ×u = ω (−cos φ, −sin φ); d²u/dt² ⊃ −ω² u.
            let du = [-c * omega, -s * omega];
            let w2 = omega * omega;
            frame.omega = omega;
            frame.pivot_vel = vel;
            frame.com_vel = [vel[0] + body.to_com * du[0], vel[1] + body.to_com * du[1]];
            frame.com_acc = [
                acc[0] - body.to_com * w2 * u[0],
                acc[1] - body.to_com * w2 * u[1],
            ];
            vel = [vel[0] + body.to_next * du[0], vel[1] + body.to_next * du[1]];
            acc = [
                acc[0] - body.to_next * w2 * u[0],
                acc[1] - body.to_next * w2 * u[1],
            ];
        }
        visit(j, &frame);
        p = [p[0] + body.to_next * u[0], p[1] + body.to_next * u[1]];
    }
    p
}

/// Where the inward pass puts its results. Angular coordinate j turns body j and everything
/// outboard of it; on a free base the translation (x0, y0) comes ahead of them.
pub(crate) trait Sink {
    /// Whether the mass matrix is wanted (`angular` and `coupling` are called).
    const MASS: bool;
    /// Whether the generalized force is wanted (`force` is called).
    const FORCE: bool;
    /// `M[θi, θj]` for i ≤ j.
    #[inline(always)]
    fn angular(&mut self, _i: usize, _j: usize, _value: f64) {}
    /// `M[(x0, y0), θj]`, needed on a free base only.
    #[inline(always)]
    fn coupling(&mut self, _j: usize, _value: V2) {}
    /// Generalized force on θj.
    #[inline(always)]
    fn force(&mut self, _j: usize, _value: f64) {}
}

/// What the inward pass sums over the whole chain: the mass `M[x0, x0] = M[y0, y0]` and the
/// force on (x0, y0), the translational entries on a free base.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Totals {
    pub mass: f64,
    pub force: V2,
}

/// Inward pass over per-body `pivot`, `com` (and `com_acc`; none means q̇ = 0) from the outward
/// pass, under gravity `g` along −y.
///
/// For a point `c` outboard of pivot `p` the Jacobian column of an angle is `ẑ × (c − p)`, so
///
/// - `M[θi, θj] = Σ_{k ≥ max(i,j)} m_k (c_k − p_i)·(c_k − p_j) + I_k`, from the suffix sums
///   Σm, Σm c and Σ(m|c|² + I);
/// - `M[(x0, y0), θj] = Σ_{k ≥ j} m_k ẑ × (c_k − p_j)`;
/// - the generalized force of the body forces `m_k (a_k + g ŷ)` is `Σ_{k ≥ j} (c_k − p_j) × f_k`
///   on θj (a Newton–Euler backward pass), `Σ f_k` on (x0, y0).
#[inline(always)]
pub(crate) fn inward<S: Sink>(
    bodies: &[Body],
    pivot: &[V2],
    com: &[V2],
    com_acc: Option<&[V2]>,
    g: f64,
    sink: &mut S,
) -> Totals {
    let (mut s0, mut s1, mut s2) = (0.0, [0.0, 0.0], 0.0);
    let (mut f, mut torque) = ([0.0, 0.0], 0.0);
    for j in (0..bodies.len()).rev() {
        let b = &bodies[j];
        let (c, pj) = (com[j], pivot[j]);
        if S::MASS {
            s0 += b.mass;
            s1 = [s1[0] + b.mass * c[0], s1[1] + b.mass * c[1]];
            s2 += b.mass * dot(c, c) + b.inertia;
            // Index loops here and in `outward`: with `iter().enumerate()` the compiler kept
            // more on the stack, 13 % more instructions in the stack path at 5 bodies and
            // about 4 % more time.
            #[allow(clippy::needless_range_loop)]
            for i in 0..=j {
                let pi = pivot[i];
                sink.angular(
                    i,
                    j,
                    s2 - dot([pi[0] + pj[0], pi[1] + pj[1]], s1) + dot(pi, pj) * s0,
                );
            }
            sink.coupling(j, [-(s1[1] - pj[1] * s0), s1[0] - pj[0] * s0]);
        }
        if S::FORCE {
            let a = com_acc.map_or([0.0, 0.0], |a| a[j]);
            let fj = [b.mass * a[0], b.mass * (a[1] + g)];
            f = [f[0] + fj[0], f[1] + fj[1]];
            torque += cross(c, fj);
            sink.force(j, torque - cross(pj, f));
        }
    }
    Totals { mass: s0, force: f }
}
