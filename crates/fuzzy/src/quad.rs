//! Gauss–Legendre quadrature, nodes computed rather than tabulated.

/// An n-point Gauss–Legendre rule on [-1, 1]: exact for polynomials of degree <= 2n - 1.
#[derive(Debug, Clone)]
pub(crate) struct GaussLegendre {
    pub nodes: Vec<f64>,
    pub weights: Vec<f64>,
}

impl GaussLegendre {
    pub fn new(n: usize) -> Self {
        let mut nodes = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n);
        for i in 0..n {
            // Newton's method on P_n from the usual asymptotic first guess.
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let kf = k as f64;
                    let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            nodes.push(x);
            weights.push(2.0 / ((1.0 - x * x) * dp * dp));
        }
        Self { nodes, weights }
    }

    /// (∫ f, ∫ y f) over [a, b].
    #[inline]
    pub fn area_moment(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> (f64, f64) {
        let c = 0.5 * (a + b);
        let h = 0.5 * (b - a);
        let (mut s0, mut s1) = (0.0, 0.0);
        for (x, w) in self.nodes.iter().zip(&self.weights) {
            let y = c + h * x;
            let v = w * f(y);
            s0 += v;
            s1 += v * y;
        }
        (s0 * h, s1 * h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_of_degree_2n_minus_1_exactly() {
        let gl = GaussLegendre::new(10);
        for deg in 0..=19 {
            let (area, _) = gl.area_moment(0.0, 2.0, |y| y.powi(deg));
            let exact = 2f64.powi(deg + 1) / (deg as f64 + 1.0);
            assert!(
                (area - exact).abs() <= 1e-13 * exact,
                "degree {deg}: {area} vs {exact}"
            );
        }
        let w: f64 = gl.weights.iter().sum();
        assert!((w - 2.0).abs() < 1e-14);
    }
}
