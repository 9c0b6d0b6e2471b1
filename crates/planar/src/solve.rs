//! Small symmetric positive definite solves on the stack: the angular block of the mass matrix
//! (`fast.rs`, up to 8 × 8) and the base block of the generalized Jacobian (3 × 3).

use crate::error::ModelError;

/// Solve `A x = b` for symmetric positive definite `A` given by its lower triangle
/// (`m[row][col]`, row ≥ col; the upper triangle is not read), by an LDLᵀ factorisation: no
/// square roots and one division per pivot. `m` is overwritten by L and D, `b` by x.
///
/// Kept over nalgebra's `Cholesky` on `SMatrix<f64, N, N>` because it is faster here. Measured
/// with the same stack path around each (`examples/icount_dynamics`, fastest of 300 rounds on
/// a quiet moment of the shared machine; callgrind instructions in brackets), LDLᵀ vs Cholesky:
///
/// | case (bodies)        | LDLᵀ             | nalgebra Cholesky |
/// | -------------------- | ---------------- | ----------------- |
/// | fixed 2-link (2)     | 42.2 ns (727)    | 57.3 ns (716)     |
/// | free 5-coord (3)     | 84.5 ns (1241)   | 114.7 ns (1209)   |
/// | RK4 step, fixed (2)  | 157.9 ns (2577)  | 193.2 ns (2533)   |
/// | RK4 step, free (3)   | 351.7 ns (4635)  | 473.0 ns (4507)   |
/// | fixed 4-link (4)     | 97.4 ns (1494)   | 124.7 ns (1389)   |
/// | free 4-link (5)      | 168.8 ns (2412)  | 215.9 ns (2323)   |
/// | fixed 8-link (8)     | 258.3 ns (4818)  | 386.2 ns (4973)   |
/// | free 7-link (8)      | 317.9 ns (5360)  | 454.1 ns (5515)   |
///
/// Cholesky runs a few per cent fewer instructions up to 5 bodies but is 25–50 % slower: its
/// square root and its division of every column entry by the pivot sit on the critical path,
/// where LDLᵀ multiplies by one reciprocal. (It would also change the last bits of the paper's
/// results, and it cannot say which pivot failed.)
pub(crate) fn ldlt_solve<const N: usize>(
    m: &mut [[f64; N]; N],
    b: &mut [f64; N],
) -> Result<(), ModelError> {
    let mut inv_d = [0.0; N];
    for j in 0..N {
        // w_k = L_jk d_k, reused down column j.
        let mut w = [0.0; N];
        let mut d = m[j][j];
        for k in 0..j {
            w[k] = m[j][k] * m[k][k];
            d -= m[j][k] * w[k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(ModelError::NotPositiveDefinite { pivot: j, value: d });
        }
        m[j][j] = d;
        inv_d[j] = 1.0 / d;
        for row in &mut m[j + 1..] {
            let mut s = row[j];
            for k in 0..j {
                s -= row[k] * w[k];
            }
            row[j] = s * inv_d[j];
        }
    }
    for i in 0..N {
        for k in 0..i {
            b[i] -= m[i][k] * b[k];
        }
    }
    for i in 0..N {
        b[i] *= inv_d[i];
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            b[i] -= m[k][i] * b[k];
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A = BᵀB + n I (SPD) and b = A x for a known x, at every size the dynamics uses.
    fn check<const N: usize>() {
        let bm = |i: usize, j: usize| ((i * 7 + j * 3) % 5) as f64 - 2.0 + 0.1 * (i as f64);
        let mut a = [[0.0; N]; N];
        for (i, row) in a.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = (0..N).map(|k| bm(k, i) * bm(k, j)).sum::<f64>();
                if i == j {
                    *v += N as f64;
                }
            }
        }
        let x: [f64; N] = std::array::from_fn(|i| 1.0 + i as f64 * 0.5);
        let mut b: [f64; N] = std::array::from_fn(|i| (0..N).map(|j| a[i][j] * x[j]).sum());
        // Only the lower triangle is read: spoil the upper one.
        for (i, row) in a.iter_mut().enumerate() {
            for v in row.iter_mut().skip(i + 1) {
                *v = f64::NAN;
            }
        }
        ldlt_solve(&mut a, &mut b).unwrap();
        for i in 0..N {
            assert!((b[i] - x[i]).abs() < 1e-10, "N = {N}: {b:?}");
        }
    }

    #[test]
    fn ldlt_solves_spd_systems_and_refuses_indefinite_ones() {
        check::<1>();
        check::<2>();
        check::<3>();
        check::<5>();
        check::<8>();
        let mut not_pd = [[1.0, 0.0], [2.0, 1.0]];
        assert!(matches!(
            ldlt_solve(&mut not_pd, &mut [1.0, 1.0]),
            Err(ModelError::NotPositiveDefinite { pivot: 1, .. })
        ));
    }
}
