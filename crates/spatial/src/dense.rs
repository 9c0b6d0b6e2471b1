//! The dense kernel of the ABA derivatives, on column-major nv × nv buffers made once: the
//! products −A·B₁, −A·B₂ with one A (−M⁻¹ times ∂τ/∂q and ∂τ/∂v). Matrices this small
//! (nv ≈ 6–30) spend more on loop overhead than on arithmetic, so the loops run over pre-cut
//! contiguous slices and keep blocks of four rows of two outputs in registers.

use nalgebra::DMatrix;

/// `out₁ = −A B₁` and `out₂ = −A B₂` for n × n column-major matrices, A symmetric. Column j of
/// both outputs in one pass over A, in blocks of eight and four rows kept in registers; a
/// zero column of B₁ (a free-flyer's base position, or its attitude in orbit) costs nothing.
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
        let r = if x1.iter().all(|&x| x == 0.0) {
            o1.fill(0.0);
            let r = rows::<8, 1>(a, n, 0, [x2, x2], [o2, &mut []]);
            rows::<4, 1>(a, n, r, [x2, x2], [o2, &mut []])
        } else {
            let r = rows::<8, 2>(a, n, 0, [x1, x2], [o1, o2]);
            rows::<4, 2>(a, n, r, [x1, x2], [o1, o2])
        };
        // The last rows (fewer than four): A is symmetric, so row i is column i, and its
        // products with x are contiguous dot products.
        for i in r..n {
            let ai = &a[i * n..(i + 1) * n];
            let [d1, d2] = dots(ai, [x1, x2]);
            o1[i] = -d1;
            o2[i] = -d2;
        }
    }
}

/// `[a · x₀, a · x₁]`, two lanes each (even and odd entries).
#[inline(always)]
fn dots(a: &[f64], x: [&[f64]; 2]) -> [f64; 2] {
    let mut s = [[0.0f64; 2]; 2];
    let pairs = a
        .chunks_exact(2)
        .zip(x[0].chunks_exact(2))
        .zip(x[1].chunks_exact(2));
    for ((p, q0), q1) in pairs {
        s[0][0] += p[0] * q0[0];
        s[0][1] += p[1] * q0[1];
        s[1][0] += p[0] * q1[0];
        s[1][1] += p[1] * q1[1];
    }
    let mut out = [s[0][0] + s[0][1], s[1][0] + s[1][1]];
    if a.len() % 2 == 1 {
        let k = a.len() - 1;
        out[0] += a[k] * x[0][k];
        out[1] += a[k] * x[1][k];
    }
    out
}

/// Rows r.. of `o_c = −A x_c` (the first C of the pair) in blocks of R while they fit; the
/// first row not done.
#[inline(always)]
fn rows<const R: usize, const C: usize>(
    a: &[f64],
    n: usize,
    mut r: usize,
    x: [&[f64]; 2],
    o: [&mut [f64]; 2],
) -> usize {
    let [o0, o1] = o;
    while r + R <= n {
        let mut s = [[0.0f64; R]; C];
        for ((ac, &y0), &y1) in a.chunks_exact(n).zip(x[0]).zip(x[1]) {
            let block: &[f64; R] = ac[r..r + R].try_into().expect("R rows");
            let y = [y0, y1];
            for c in 0..C {
                for t in 0..R {
                    s[c][t] += block[t] * y[c];
                }
            }
        }
        for t in 0..R {
            o0[r + t] = -s[0][t];
            if C == 2 {
                o1[r + t] = -s[C - 1][t];
            }
        }
        r += R;
    }
    r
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
