//! Forward dynamics for chains of up to 8 bodies (base included) with every buffer on the
//! stack, for the integrator's hot loop: the recursions of `recursion.rs` over arrays of a
//! constant length, then one more step. On a free base the translation is eliminated first.
//! The translational block of M is m_tot·I, so with f the generalized force,
//!
//!   (M_aa − M_taᵀ M_ta / m_tot) θ̈ = f_a − M_taᵀ f_t / m_tot,   ẍ_t = (f_t − M_ta θ̈) / m_tot,
//!
//! and only the angular block (the inertia about the centre of mass) is factorised.

use crate::chain::{Body, Model};
use crate::data::V2;
use crate::error::ModelError;
use crate::recursion::{self, Sink};
use crate::solve::ldlt_solve;

/// The blocks of M and h the elimination needs: `M_aa` (lower triangle, `aa[row][col]`),
/// `M_ta` (one row per translation) and the bias on the angles. Borrowed, not owned: as three
/// separate arrays the compiler sees that the zeros of the upper triangle are never read and
/// drops them (in one struct it cleared the whole struct, about 9 % of the time at 5 bodies).
struct Blocks<'a, const NB: usize> {
    aa: &'a mut [[f64; NB]; NB],
    ta: &'a mut [[f64; NB]; 2],
    h: &'a mut [f64; NB],
}

impl<const NB: usize> Sink for Blocks<'_, NB> {
    const MASS: bool = true;
    const FORCE: bool = true;
    #[inline(always)]
    fn angular(&mut self, i: usize, j: usize, value: f64) {
        self.aa[j][i] = value;
    }
    #[inline(always)]
    fn coupling(&mut self, j: usize, value: V2) {
        self.ta[0][j] = value[0];
        self.ta[1][j] = value[1];
    }
    #[inline(always)]
    fn force(&mut self, j: usize, value: f64) {
        self.h[j] = value;
    }
}

/// q̈ into `out` (nq values). `bodies.len() == NB`.
pub(crate) fn forward_dynamics<const NB: usize>(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    out: &mut [f64],
) -> Result<(), ModelError> {
    let bodies: &[Body; NB] =
        model
            .bodies
            .as_slice()
            .try_into()
            .map_err(|_| ModelError::Dimension {
                what: "bodies",
                expected: NB,
                got: model.bodies.len(),
            })?;
    let t = model.trans_dofs();
    let (qa, qda) = (&q[t..t + NB], &qd[t..t + NB]);

    // Velocities are not needed: the compiler drops them.
    let (mut pivot, mut com, mut acc) = ([[0.0; 2]; NB], [[0.0; 2]; NB], [[0.0; 2]; NB]);
    recursion::outward(bodies, qa, Some((qda, [0.0, 0.0])), |j, frame| {
        pivot[j] = frame.pivot;
        com[j] = frame.com;
        acc[j] = frame.com_acc;
    });
    let (mut maa, mut mta, mut ha) = ([[0.0; NB]; NB], [[0.0; NB]; 2], [0.0; NB]);
    let mut blocks = Blocks {
        aa: &mut maa,
        ta: &mut mta,
        h: &mut ha,
    };
    let g = model.gravity();
    let totals = recursion::inward(bodies, &pivot, &com, Some(&acc), g, &mut blocks);

    // Generalized forces: torques drive the joints only (θ0 of a free base is unactuated).
    let first_joint = NB - model.n_joints();
    let mut rhs = [0.0; NB];
    for j in 0..NB {
        let drive = if j >= first_joint {
            tau[j - first_joint]
        } else {
            0.0
        };
        rhs[j] = drive - ha[j];
    }
    if t == 2 {
        let m = totals.mass;
        let ft = [-totals.force[0], -totals.force[1]];
        for i in 0..NB {
            for j in 0..=i {
                maa[i][j] -= (mta[0][i] * mta[0][j] + mta[1][i] * mta[1][j]) / m;
            }
            rhs[i] -= (mta[0][i] * ft[0] + mta[1][i] * ft[1]) / m;
        }
        ldlt_solve(&mut maa, &mut rhs)?;
        let (mut ax, mut ay) = (ft[0], ft[1]);
        for j in 0..NB {
            ax -= mta[0][j] * rhs[j];
            ay -= mta[1][j] * rhs[j];
        }
        out[0] = ax / m;
        out[1] = ay / m;
    } else {
        ldlt_solve(&mut maa, &mut rhs)?;
    }
    out[t..t + NB].copy_from_slice(&rhs);
    Ok(())
}
