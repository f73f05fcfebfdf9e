//! Gauss–Legendre quadrature, single and composite: the integrals of the actions
//! (Lagran), the Lagrangian of (vxx) and of the φ-form of (fbtop), and the quadrature for
//! `f₂` in the proof of Theorem 3.
//!
//! The nodes are the roots of the Legendre polynomial `P_n`, found by Newton's method from
//! the Tricomi-type initial guesses `cos(π(i − 1/4)/(n + 1/2))` with `P_n`, `P_n'` from the
//! three-term recurrence; the weights are `2 / ((1 − t²) P_n'(t)²)`. For `n ≤ 64` the nodes
//! are accurate to a few ulps and the rule integrates polynomials of degree `2n − 1` to
//! rounding (tested).

/// An `n`-point Gauss–Legendre rule on [−1, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

/// Legendre `P_n(t)` and `P_n'(t)` by the recurrence `(k+1)P_{k+1} = (2k+1)tP_k − kP_{k−1}`.
fn legendre(n: usize, t: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, t);
    for k in 1..n {
        let k = k as f64;
        let p2 = ((2.0 * k + 1.0) * t * p1 - k * p0) / (k + 1.0);
        p0 = p1;
        p1 = p2;
    }
    let n = n as f64;
    // P_n' = n (t P_n − P_{n−1}) / (t² − 1), valid inside (−1, 1) where the nodes lie
    (p1, n * (t * p1 - p0) / (t * t - 1.0))
}

impl GaussLegendre {
    /// The rule with `n` nodes, `1 ≤ n ≤ 64` (clamped to that range).
    pub fn new(n: usize) -> Self {
        let n = n.clamp(1, 64);
        if n == 1 {
            return GaussLegendre {
                nodes: vec![0.0],
                weights: vec![2.0],
            };
        }
        let mut nodes = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n);
        for i in 1..=n {
            let mut t = (std::f64::consts::PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, dp) = legendre(n, t);
                let dt = p / dp;
                t -= dt;
                if dt.abs() <= 1e-16 * t.abs().max(1e-3) {
                    break;
                }
            }
            let (_, dp) = legendre(n, t);
            nodes.push(t);
            weights.push(2.0 / ((1.0 - t * t) * dp * dp));
        }
        // increasing order
        nodes.reverse();
        weights.reverse();
        GaussLegendre { nodes, weights }
    }

    /// The nodes on [−1, 1], increasing.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// The weights, matching [`GaussLegendre::nodes`].
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The nodes and weights of the composite rule on `[a, b]` cut into `panels` equal
    /// panels (at least one), as `(x, w)` pairs in increasing `x`.
    pub fn composite(&self, a: f64, b: f64, panels: usize) -> Vec<(f64, f64)> {
        let panels = panels.max(1);
        let h = (b - a) / panels as f64;
        let mut out = Vec::with_capacity(panels * self.nodes.len());
        for p in 0..panels {
            let mid = a + h * (p as f64 + 0.5);
            for (t, w) in self.nodes.iter().zip(&self.weights) {
                out.push((mid + 0.5 * h * t, 0.5 * h * w));
            }
        }
        out
    }

    /// `∫_a^b f` by the composite rule with `panels` panels.
    pub fn integrate(&self, a: f64, b: f64, panels: usize, mut f: impl FnMut(f64) -> f64) -> f64 {
        self.composite(a, b, panels)
            .into_iter()
            .map(|(x, w)| w * f(x))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Degree 2n − 1 exactly (monomials on [−1, 1] against 2/(k+1) for even k), weights sum
    /// to 2, nodes symmetric.
    #[test]
    fn exact_for_polynomials_of_degree_2n_minus_1() {
        for n in [1, 2, 3, 5, 8, 16, 33, 64] {
            let g = GaussLegendre::new(n);
            let wsum: f64 = g.weights().iter().sum();
            assert!((wsum - 2.0).abs() < 1e-14, "n = {n}: Σw = {wsum}");
            for (a, b) in g.nodes().iter().zip(g.nodes().iter().rev()) {
                assert!((a + b).abs() < 1e-15, "n = {n}: asymmetric nodes");
            }
            for k in 0..(2 * n) {
                let q: f64 = g
                    .nodes()
                    .iter()
                    .zip(g.weights())
                    .map(|(t, w)| w * t.powi(k as i32))
                    .sum();
                let exact = if k % 2 == 0 {
                    2.0 / (k as f64 + 1.0)
                } else {
                    0.0
                };
                // terms of size ≤ 2, summed n times: a few ulps of 2 times n
                assert!(
                    (q - exact).abs() < 4e-16 * n as f64 + 1e-15,
                    "n = {n} k = {k}"
                );
            }
        }
    }

    /// Composite rule: ∫_0^π sin = 2 and ∫_0^1 eˣ = e − 1, to rounding with 8 nodes and a
    /// few panels (the error of the 8-point rule is ~ h¹⁶ f⁽¹⁶⁾ / 10¹⁵).
    #[test]
    fn composite_integrals() {
        let g = GaussLegendre::new(8);
        let s = g.integrate(0.0, std::f64::consts::PI, 4, f64::sin);
        assert!((s - 2.0).abs() < 1e-15, "{s}");
        let e = g.integrate(0.0, 1.0, 3, f64::exp);
        assert!((e - (1f64.exp() - 1.0)).abs() < 1e-15, "{e}");
    }
}
