//! The dense kernel of the ABA derivatives, on column-major nv × nv buffers made once: the
//! products −A·B₁, −A·B₂ with one A (−M⁻¹ times ∂τ/∂q and ∂τ/∂v). Matrices this small
//! (nv ≈ 6–30) spend more on loop overhead than on arithmetic, so the loops run over pre-cut
//! contiguous slices and keep blocks of four rows of two outputs in registers.

use nalgebra::DMatrix;

/// `out₁ = −A B₁` and `out₂ = −A B₂` for n × n column-major matrices, A symmetric. Column j of
/// both outputs in one pass over A, four rows at a time; a zero column of B₁ (a free-flyer's base
/// position, or its attitude in orbit) costs nothing.
pub(crate) fn neg_products(
    a: &DMatrix<f64>,
    b1: &DMatrix<f64>,
    b2: &DMatrix<f64>,
    out1: &mut DMatrix<f64>,
    out2: &mut DMatrix<f64>,
) {
    let n = a.nrows();
    let a = a.as_slice();
    let columns = b1
        .as_slice()
        .chunks_exact(n)
        .zip(b2.as_slice().chunks_exact(n))
        .zip(
            out1.as_mut_slice()
                .chunks_exact_mut(n)
                .zip(out2.as_mut_slice().chunks_exact_mut(n)),
        );
    for ((x1, x2), (o1, o2)) in columns {
        if x1.iter().all(|&x| x == 0.0) {
            o1.fill(0.0);
            neg_product_column(a, n, x2, o2);
            continue;
        }
        let mut r = 0;
        while r + 4 <= n {
            let (mut s1, mut s2) = ([0.0f64; 4], [0.0f64; 4]);
            for ((ac, &y1), &y2) in a.chunks_exact(n).zip(x1).zip(x2) {
                let a4: &[f64; 4] = ac[r..r + 4].try_into().expect("four rows");
                for t in 0..4 {
                    s1[t] += a4[t] * y1;
                    s2[t] += a4[t] * y2;
                }
            }
            for t in 0..4 {
                o1[r + t] = -s1[t];
                o2[r + t] = -s2[t];
            }
            r += 4;
        }
        // The last rows: A is symmetric, so row i is column i, a contiguous dot product.
        for i in r..n {
            let ai = &a[i * n..(i + 1) * n];
            o1[i] = -dot(ai, x1);
            o2[i] = -dot(ai, x2);
        }
    }
}

/// `o = −A x` for one column, as [`neg_products`].
fn neg_product_column(a: &[f64], n: usize, x: &[f64], o: &mut [f64]) {
    let mut r = 0;
    while r + 4 <= n {
        let mut s = [0.0f64; 4];
        for (ac, &y) in a.chunks_exact(n).zip(x) {
            let a4: &[f64; 4] = ac[r..r + 4].try_into().expect("four rows");
            for t in 0..4 {
                s[t] += a4[t] * y;
            }
        }
        for t in 0..4 {
            o[r + t] = -s[t];
        }
        r += 4;
    }
    for i in r..n {
        o[i] = -dot(&a[i * n..(i + 1) * n], x);
    }
}

/// `a · b` in two lanes (even and odd entries), then their sum.
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut lanes = [0.0f64; 2];
    let (ca, cb) = (a.chunks_exact(2), b.chunks_exact(2));
    let tail = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y);
    for (x, y) in ca.zip(cb) {
        lanes[0] += x[0] * y[0];
        lanes[1] += x[1] * y[1];
    }
    lanes[0] + lanes[1] + tail.sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_products_match_nalgebra() {
        for n in [1, 2, 3, 4, 5, 7, 8, 13, 21] {
            let r = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
            let a = &r * r.transpose() + DMatrix::identity(n, n) * 0.5;
            let mut b1 = r.clone();
            b1.column_mut(0).fill(0.0);
            let (mut p1, mut p2) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
            neg_products(&a, &b1, &r, &mut p1, &mut p2);
            assert!((p1 + &a * &b1).amax() < 1e-13 * a.amax(), "n = {n}");
            assert!((p2 + &a * &r).amax() < 1e-13 * a.amax(), "n = {n}");
        }
    }
}
