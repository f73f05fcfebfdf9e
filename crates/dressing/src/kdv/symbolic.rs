//! The matrix potential-KdV hierarchy (vt) generated symbolically by the recursion operator R
//! of section 8, in the free algebra of noncommutative differential polynomials in V.
//!
//! A *word* `V_{k₁} V_{k₂} ⋯ V_{k_m}` stands for the ordered product of the derivatives
//! `V_k = D^k V` of a d×d matrix function V (the empty word is the identity matrix); a
//! [`DiffPoly`] is a finite sum of words with exact rational coefficients. `D` acts by the
//! Leibniz rule. `D⁻¹` is exact: a polynomial of degree m ≥ 1 (letters per word) and weight w
//! (sum of the k's) can only be the derivative of a polynomial of degree m and weight w − 1,
//! `D` is injective there, so the antiderivative is found (or shown not to exist) by exact
//! Gaussian elimination over the rationals. "Neglecting the integration constants", as the
//! paper says, is then automatic: the antiderivative of a word sum of degree ≥ 1 has no
//! constant term.
//!
//! With `U = 2V_x` the recursion reads `−4Q_{k+1} = R(Q_k)`,
//!
//! ```text
//! R = D² − 4 ad⁺_{V_x} + 2 D⁻¹ ad⁺_{V_xx} + 4 (D⁻¹ ad_{V_x})²,
//! ```
//!
//! obtained by integrating the printed recursion for `Q_{k+1,x}` once (the paper's display of R
//! has `ad⁺_{V_x}` in the third term and `ad⁺` in the last; both are misprints, see the
//! project's errata and [`printed_recursion`]). From `Q₀ = I` it gives `Q_k` with leading term
//! `(−1/4)^{k−1} V_{2k−1}`; [`flow`] returns `Q_k` normalised to the leading coefficient 1,
//! which are the flows (vt): `V_{t₁} = V_x`, `V_{t₂} = V_xxx − 6V_x²`, `V_{t₃} = V_5x − 10{V_x,
//! V_xxx} − 10V_xx² + 40V_x³`.

use std::collections::BTreeMap;
use std::fmt;

/// An exact rational number `num/den` (den > 0, in lowest terms).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Rational {
    num: i128,
    den: i128,
}

fn gcd(a: i128, b: i128) -> i128 {
    let (mut a, mut b) = (a.abs(), b.abs());
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// `num/den` in lowest terms; `None` for `den = 0`.
    pub fn new(num: i128, den: i128) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        let g = gcd(num, den).max(1);
        let s = if den < 0 { -1 } else { 1 };
        Some(Rational {
            num: s * num / g,
            den: s * den / g,
        })
    }

    /// The integer n.
    pub fn int(n: i128) -> Rational {
        Rational { num: n, den: 1 }
    }

    /// Numerator.
    pub fn num(&self) -> i128 {
        self.num
    }

    /// Denominator (positive).
    pub fn den(&self) -> i128 {
        self.den
    }

    /// Whether the number is zero.
    pub fn is_zero(&self) -> bool {
        self.num == 0
    }

    /// The nearest f64.
    pub fn to_f64(&self) -> f64 {
        self.num as f64 / self.den as f64
    }

    /// The reciprocal (`None` for zero).
    pub fn recip(&self) -> Option<Rational> {
        Rational::new(self.den, self.num)
    }

    fn add(self, o: Rational) -> Rational {
        let g = gcd(self.den, o.den).max(1);
        Rational::new(
            self.num * (o.den / g) + o.num * (self.den / g),
            self.den / g * o.den,
        )
        .expect("nonzero denominator")
    }

    fn mul(self, o: Rational) -> Rational {
        let g1 = gcd(self.num, o.den).max(1);
        let g2 = gcd(o.num, self.den).max(1);
        Rational {
            num: (self.num / g1) * (o.num / g2),
            den: (self.den / g2) * (o.den / g1),
        }
    }

    fn neg(self) -> Rational {
        Rational {
            num: -self.num,
            den: self.den,
        }
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// A word `V_{k₁} ⋯ V_{k_m}`: the derivative orders of its letters, in order.
pub type Word = Vec<u8>;

/// A noncommutative differential polynomial in V: a finite sum of [`Word`]s with rational
/// coefficients (zero coefficients are never stored).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct DiffPoly {
    terms: BTreeMap<Word, Rational>,
}

/// Why a recursion step could not be carried out.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SymbolicError {
    /// `D⁻¹` was applied to a polynomial that is not a total derivative of a differential
    /// polynomial (the recursion would become nonlocal).
    #[error("{0} is not the derivative of a differential polynomial in V")]
    NotExact(String),
    /// A coefficient or a derivative order outgrew the exact arithmetic (orders above 250,
    /// coefficients above 2^126).
    #[error("the recursion outgrew the exact arithmetic at step {0}")]
    Overflow(usize),
}

impl DiffPoly {
    /// The zero polynomial.
    pub fn zero() -> Self {
        DiffPoly::default()
    }

    /// The identity matrix I (the empty word).
    pub fn identity() -> Self {
        DiffPoly::word(Vec::new(), Rational::ONE)
    }

    /// The letter `V_k = D^k V`.
    pub fn letter(k: u8) -> Self {
        DiffPoly::word(vec![k], Rational::ONE)
    }

    /// `c · w`.
    pub fn word(w: Word, c: Rational) -> Self {
        let mut p = DiffPoly::zero();
        p.add_term(w, c);
        p
    }

    fn add_term(&mut self, w: Word, c: Rational) {
        if c.is_zero() {
            return;
        }
        let v = self.coefficient(&w).add(c);
        if v.is_zero() {
            self.terms.remove(&w);
        } else {
            self.terms.insert(w, v);
        }
    }

    /// The terms (word, coefficient), in the order of the words.
    pub fn terms(&self) -> impl Iterator<Item = (&Word, &Rational)> {
        self.terms.iter()
    }

    /// The coefficient of a word (zero if absent).
    pub fn coefficient(&self, w: &[u8]) -> Rational {
        self.terms.get(w).copied().unwrap_or(Rational::ZERO)
    }

    /// Whether the polynomial is zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// `self + other`.
    pub fn plus(&self, other: &DiffPoly) -> DiffPoly {
        let mut out = self.clone();
        for (w, c) in &other.terms {
            out.add_term(w.clone(), *c);
        }
        out
    }

    /// `c · self`.
    pub fn scale(&self, c: Rational) -> DiffPoly {
        let mut out = DiffPoly::zero();
        for (w, v) in &self.terms {
            out.add_term(w.clone(), v.mul(c));
        }
        out
    }

    /// `self − other`.
    pub fn minus(&self, other: &DiffPoly) -> DiffPoly {
        self.plus(&other.scale(Rational::int(-1)))
    }

    /// The ordered product `self · other` (concatenation of words).
    pub fn times(&self, other: &DiffPoly) -> DiffPoly {
        let mut out = DiffPoly::zero();
        for (a, ca) in &self.terms {
            for (b, cb) in &other.terms {
                let mut w = a.clone();
                w.extend_from_slice(b);
                out.add_term(w, ca.mul(*cb));
            }
        }
        out
    }

    /// The commutator `[self, other]`.
    pub fn commutator(&self, other: &DiffPoly) -> DiffPoly {
        self.times(other).minus(&other.times(self))
    }

    /// The anticommutator `{self, other}`.
    pub fn anticommutator(&self, other: &DiffPoly) -> DiffPoly {
        self.times(other).plus(&other.times(self))
    }

    /// The total derivative D (Leibniz rule, `D V_k = V_{k+1}`, `D I = 0`).
    pub fn derivative(&self) -> DiffPoly {
        let mut out = DiffPoly::zero();
        for (w, c) in &self.terms {
            for i in 0..w.len() {
                let mut v = w.clone();
                v[i] = v[i].saturating_add(1);
                out.add_term(v, *c);
            }
        }
        out
    }

    /// The exact antiderivative without constant term: the unique P of the same degrees with
    /// `D P = self` ([`SymbolicError::NotExact`] when there is none, e.g. for `V_x²`, or for a
    /// nonzero constant).
    pub fn antiderivative(&self) -> Result<DiffPoly, SymbolicError> {
        // split by (degree, weight): D maps the words of degree m, weight w − 1 onto degree
        // m, weight w, so each part is solved on its own
        let mut parts: BTreeMap<(usize, usize), DiffPoly> = BTreeMap::new();
        for (w, c) in &self.terms {
            let weight: usize = w.iter().map(|&k| k as usize).sum();
            parts
                .entry((w.len(), weight))
                .or_default()
                .add_term(w.clone(), *c);
        }
        let mut out = DiffPoly::zero();
        for ((m, weight), part) in parts {
            if m == 0 || weight == 0 {
                return Err(SymbolicError::NotExact(part.to_string()));
            }
            let basis = words(m, weight - 1);
            let images: Vec<DiffPoly> = basis
                .iter()
                .map(|b| DiffPoly::word(b.clone(), Rational::ONE).derivative())
                .collect();
            let sol = solve_exact(&images, &part)
                .ok_or_else(|| SymbolicError::NotExact(part.to_string()))?;
            for (b, c) in basis.into_iter().zip(sol) {
                out.add_term(b, c);
            }
        }
        Ok(out)
    }

    /// The largest derivative order of a letter and the largest |numerator|, |denominator|
    /// (to keep the exact arithmetic in range).
    fn size(&self) -> (u8, i128) {
        self.terms.iter().fold((0, 0), |(k, c), (w, v)| {
            (
                k.max(w.iter().copied().max().unwrap_or(0)),
                c.max(v.num.abs()).max(v.den),
            )
        })
    }
}

impl fmt::Display for DiffPoly {
    /// Words as products of `V_k` (`I` for the empty word), e.g. `V_3 - 6 V_1 V_1`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return write!(f, "0");
        }
        // highest derivative first, as the flows are usually written
        let mut terms: Vec<(&Word, &Rational)> = self.terms.iter().collect();
        terms.sort_by(|a, b| {
            let ka = a.0.iter().copied().max().unwrap_or(0);
            let kb = b.0.iter().copied().max().unwrap_or(0);
            kb.cmp(&ka)
                .then(a.0.len().cmp(&b.0.len()))
                .then(a.0.cmp(b.0))
        });
        for (i, (w, c)) in terms.into_iter().enumerate() {
            let neg = c.num < 0;
            let mag = if neg { c.neg() } else { *c };
            match (i, neg) {
                (0, true) => write!(f, "-")?,
                (0, false) => {}
                (_, true) => write!(f, " - ")?,
                (_, false) => write!(f, " + ")?,
            }
            let word = if w.is_empty() {
                "I".to_string()
            } else {
                w.iter()
                    .map(|k| format!("V_{k}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            if mag == Rational::ONE {
                write!(f, "{word}")?;
            } else {
                write!(f, "{mag} {word}")?;
            }
        }
        Ok(())
    }
}

/// All words of `m` letters with orders summing to `weight` (compositions with zero parts).
fn words(m: usize, weight: usize) -> Vec<Word> {
    if m == 0 {
        return if weight == 0 {
            vec![Vec::new()]
        } else {
            Vec::new()
        };
    }
    let mut out = Vec::new();
    for first in 0..=weight {
        for mut rest in words(m - 1, weight - first) {
            rest.insert(0, first as u8);
            out.push(rest);
        }
    }
    out
}

/// Solve `Σ x_j images_j = target` exactly (Gaussian elimination over the rationals); `None`
/// when the system is inconsistent. The images are linearly independent (D is injective on
/// words of degree ≥ 1), so a solution is unique.
fn solve_exact(images: &[DiffPoly], target: &DiffPoly) -> Option<Vec<Rational>> {
    // rows: the words that occur; columns: the unknowns, then the right-hand side
    let mut rows: BTreeMap<Word, usize> = BTreeMap::new();
    for p in images.iter().chain(std::iter::once(target)) {
        for w in p.terms.keys() {
            let n = rows.len();
            rows.entry(w.clone()).or_insert(n);
        }
    }
    let n = images.len();
    let mut a = vec![vec![Rational::ZERO; n + 1]; rows.len()];
    for (j, p) in images.iter().enumerate() {
        for (w, c) in &p.terms {
            a[rows[w]][j] = *c;
        }
    }
    for (w, c) in &target.terms {
        a[rows[w]][n] = *c;
    }
    let mut pivots = Vec::new();
    let mut r = 0;
    for col in 0..n {
        let Some(p) = (r..a.len()).find(|&i| !a[i][col].is_zero()) else {
            continue;
        };
        a.swap(r, p);
        let inv = a[r][col].recip()?;
        for v in a[r].iter_mut() {
            *v = v.mul(inv);
        }
        for i in 0..a.len() {
            if i != r && !a[i][col].is_zero() {
                let f = a[i][col];
                let pivot_row = a[r].clone();
                for (x, p) in a[i].iter_mut().zip(&pivot_row) {
                    *x = x.add(p.mul(f).neg());
                }
            }
        }
        pivots.push(col);
        r += 1;
    }
    if a[r..].iter().any(|row| !row[n].is_zero()) {
        return None;
    }
    let mut x = vec![Rational::ZERO; n];
    for (i, &col) in pivots.iter().enumerate() {
        x[col] = a[i][n];
    }
    Some(x)
}

/// `R(Q) = Q'' − 4{V_x, Q} + 2D⁻¹{V_xx, Q} + 4D⁻¹[V_x, D⁻¹[V_x, Q]]`, the recursion operator
/// of section 8 with the two corrections of the module documentation.
pub fn recursion(q: &DiffPoly) -> Result<DiffPoly, SymbolicError> {
    let v1 = DiffPoly::letter(1);
    let v2 = DiffPoly::letter(2);
    // D⁻¹[V_x, Q] is a plain antiderivative; of the two outer D⁻¹ only the sum is exact
    let inner = v1.commutator(q).antiderivative()?;
    let outer = v2
        .anticommutator(q)
        .scale(Rational::int(2))
        .plus(&v1.commutator(&inner).scale(Rational::int(4)))
        .antiderivative()?;
    Ok(q.derivative()
        .derivative()
        .minus(&v1.anticommutator(q).scale(Rational::int(4)))
        .plus(&outer))
}

/// The recursion operator exactly as printed in section 8 of arXiv:2504.16701v2,
/// `D² − 4ad⁺_{V_x} + 2D⁻¹ad⁺_{V_x} + 4(D⁻¹ad⁺_{V_x})²`, kept to show that it does not
/// generate (vt) (its third term has the wrong weight: from `Q₀ = I` it already gives a
/// multiple of V itself instead of `V_x`).
pub fn printed_recursion(q: &DiffPoly) -> Result<DiffPoly, SymbolicError> {
    let v1 = DiffPoly::letter(1);
    let inner = v1.anticommutator(q).antiderivative()?;
    let outer = v1
        .anticommutator(q)
        .scale(Rational::int(2))
        .plus(&v1.anticommutator(&inner).scale(Rational::int(4)))
        .antiderivative()?;
    Ok(q.derivative()
        .derivative()
        .minus(&v1.anticommutator(q).scale(Rational::int(4)))
        .plus(&outer))
}

/// `Q₀ = I, …, Q_k` of the recursion `−4Q_{j+1} = R(Q_j)`.
pub fn sequence(k: usize) -> Result<Vec<DiffPoly>, SymbolicError> {
    let mut out = vec![DiffPoly::identity()];
    let quarter = Rational::new(-1, 4).expect("nonzero denominator");
    for j in 0..k {
        let (order, coef) = out[j].size();
        // the next step raises orders by 2 and coefficients by a bounded factor; stop well
        // before the exact arithmetic could overflow
        if order > 250 || coef > 1i128 << 80 {
            return Err(SymbolicError::Overflow(j));
        }
        let next = recursion(&out[j])?.scale(quarter);
        out.push(next);
    }
    Ok(out)
}

/// The flow `V_{t_k}` of (vt): `Q_k` of [`sequence`] normalised so that its linear term
/// `V_{2k−1}` has coefficient 1 (`V_{t₀} = I`).
pub fn flow(k: usize) -> Result<DiffPoly, SymbolicError> {
    let q = sequence(k)?.pop().expect("k + 1 terms");
    if k == 0 {
        return Ok(q);
    }
    let lead = q.coefficient(&[(2 * k - 1) as u8]);
    let inv = lead.recip().ok_or(SymbolicError::Overflow(k))?;
    Ok(q.scale(inv))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i128) -> Rational {
        Rational::int(n)
    }

    #[test]
    fn antiderivative_inverts_the_derivative() {
        // D⁻¹ D P = P for a few words of degree ≥ 1
        let p = DiffPoly::word(vec![1, 3], r(2))
            .plus(&DiffPoly::word(vec![2, 0, 1], r(-5)))
            .plus(&DiffPoly::letter(4));
        assert_eq!(p.derivative().antiderivative().unwrap(), p);
        // V_x² is not a total derivative, nor is a constant
        assert!(DiffPoly::word(vec![1, 1], r(1)).antiderivative().is_err());
        assert!(DiffPoly::identity().antiderivative().is_err());
    }

    #[test]
    fn words_are_counted() {
        // compositions of 3 into 2 parts with zeros: 4
        assert_eq!(words(2, 3).len(), 4);
        assert_eq!(words(3, 0), vec![vec![0, 0, 0]]);
    }
}
