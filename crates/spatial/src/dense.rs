//! The two dense kernels of the dynamics derivatives, on column-major nv × nv buffers made once:
//! the inverse of a symmetric positive definite matrix (M⁻¹, by Cholesky) and the product
//! −A·B. Written on slices, columns contiguous, so that the inner loops are plain axpys the
//! compiler vectorises.

use nalgebra::DMatrix;

/// `out = A⁻¹` for A symmetric positive definite, by A = L Lᵀ and A⁻¹ = L⁻ᵀ L⁻¹. Only A's
/// lower triangle is read; `a` is overwritten by L⁻¹ (lower triangle). `Err(j)` when pivot j is
/// not positive (a singular or non-finite matrix), with the pivot's value.
pub(crate) fn invert_spd(a: &mut DMatrix<f64>, out: &mut DMatrix<f64>) -> Result<(), (usize, f64)> {
    let n = a.nrows();
    let l = a.as_mut_slice();
    cholesky_lower(l, n)?;
    invert_lower(l, n);
    // out = L⁻ᵀ L⁻¹: entry (i, j) is the dot product of columns i and j of L⁻¹, rows from
    // max(i, j) down (L⁻¹ is lower triangular).
    let o = out.as_mut_slice();
    for j in 0..n {
        let cj = &l[j * n..(j + 1) * n];
        for i in j..n {
            let ci = &l[i * n..(i + 1) * n];
            let s = dot(&ci[i..], &cj[i..]);
            o[i + j * n] = s;
            o[j + i * n] = s;
        }
    }
    Ok(())
}

/// Left-looking Cholesky in place on the lower triangle of the column-major n × n `l`.
fn cholesky_lower(l: &mut [f64], n: usize) -> Result<(), (usize, f64)> {
    for j in 0..n {
        // Column j below the diagonal minus the columns k < j scaled by L[j, k].
        for k in 0..j {
            let ljk = l[j + k * n];
            if ljk != 0.0 {
                let (left, right) = l.split_at_mut(j * n);
                axpy(&mut right[j..n], -ljk, &left[k * n + j..k * n + n]);
            }
        }
        let d = l[j + j * n];
        if !(d > 0.0 && d.is_finite()) {
            return Err((j, d));
        }
        let root = d.sqrt();
        let inv = 1.0 / root;
        l[j + j * n] = root;
        for x in &mut l[j * n + j + 1..(j + 1) * n] {
            *x *= inv;
        }
    }
    Ok(())
}

/// The lower-triangular `l` (column-major, n × n) replaced by its inverse, column by column from
/// the first: column j of L⁻¹ solves L x = e_j by forward substitution, which reads only the
/// columns after j (still L's own) and overwrites column j with x.
fn invert_lower(l: &mut [f64], n: usize) {
    for j in 0..n {
        let (head, tail) = l.split_at_mut((j + 1) * n);
        let col = &mut head[j * n..];
        let xj = 1.0 / col[j];
        col[j] = xj;
        for x in &mut col[j + 1..] {
            *x *= -xj;
        }
        // Rows k > j: x_k = r_k / L[k, k], then r below k loses L[.., k] x_k.
        for k in j + 1..n {
            let lk = &tail[(k - j - 1) * n..(k - j) * n];
            let xk = col[k] / lk[k];
            col[k] = xk;
            if xk != 0.0 {
                axpy(&mut col[k + 1..n], -xk, &lk[k + 1..n]);
            }
        }
    }
}

/// `out = −A B` for n × n column-major matrices; exact zeros of B are skipped (whole columns of
/// B vanish on a free-flyer in orbit).
pub(crate) fn neg_product(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    let (a, b) = (a.as_slice(), b.as_slice());
    for (oc, bc) in out
        .as_mut_slice()
        .chunks_exact_mut(n)
        .zip(b.chunks_exact(n))
    {
        oc.fill(0.0);
        for (ac, &bk) in a.chunks_exact(n).zip(bc) {
            if bk != 0.0 {
                axpy(oc, -bk, ac);
            }
        }
    }
}

/// `y += s x`.
#[inline(always)]
fn axpy(y: &mut [f64], s: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += s * xi;
    }
}

#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inverse_and_the_product_match_nalgebra() {
        for n in [1, 2, 5, 13] {
            let r = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
            let spd = &r * r.transpose() + DMatrix::identity(n, n) * 0.5;
            let mut a = spd.clone();
            let mut inv = DMatrix::zeros(n, n);
            invert_spd(&mut a, &mut inv).unwrap();
            let expected = spd.clone().cholesky().unwrap().inverse();
            assert!(
                (&inv - &expected).amax() < 1e-12 * expected.amax(),
                "n = {n}"
            );
            let mut p = DMatrix::zeros(n, n);
            neg_product(&inv, &r, &mut p);
            assert!((p + &expected * &r).amax() < 1e-12 * expected.amax());
        }
        let mut singular = DMatrix::from_element(3, 3, 1.0);
        let mut out = DMatrix::zeros(3, 3);
        assert_eq!(invert_spd(&mut singular, &mut out).unwrap_err().0, 1);
    }
}
