//! `dressing::special` against mpmath reference values (tests/data/special/*.csv, written by
//! `make_reference.py` there at 40 and at 60 digits, checked to agree to 1e-30) and against
//! closed forms. Identities (proptest) are in `special_props.rs`.
//!
//! `cargo test --release -p dressing --test special -- --nocapture` prints the measured
//! maximum errors by region.

use std::collections::BTreeMap;

use dressing::special::{
    ellip_e, ellip_k, hermite_function, hermite_functions, hermite_functions_with_derivatives,
    jacobi, quarter_period, JacobiParam, PhiEq, SpecialError,
};
use num_complex::Complex64;

const EPS: f64 = f64::EPSILON; // 2^-52

fn data(name: &str) -> Vec<Vec<String>> {
    let path = format!("{}/tests/data/special/{}", env!("CARGO_MANIFEST_DIR"), name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

fn f(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("bad number {s:?}"))
}

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// Error in units in the last place of the reference: |c − r| / ulp(r), ulp(r) = 2^(⌊log₂|r|⌋−52)
/// (for r = 0 the spacing at the smallest normal double).
fn ulps(c: f64, r: f64) -> f64 {
    let a = r.abs().max(f64::MIN_POSITIVE);
    let ulp = 2f64.powi(a.log2().floor() as i32) * EPS;
    (c - r).abs() / ulp
}

// ---------------------------------------------------------------------------------------------
// Jacobi elliptic functions
// ---------------------------------------------------------------------------------------------

/// Tolerance in ulp for sn, cn, dn, am away from their zeros. Justification: after the
/// double-double reduction (error ≈ |u|·1e-32) the theta series (nome ≤ 0.0432), the
/// prefactors, the quotients, the quarter-period shift and the reciprocal/imaginary-modulus
/// transformations are all evaluated in double-double (≈ 1e-30 relative), so sn, cn, dn
/// carry one final rounding (≤ 0.5 ulp, plus ≤ 1 ulp of libm's tanh/cosh at m = 1); am adds
/// a libm atan2 and the rounding of jπ/2 + δ. Measured (printed by the tests): 0 ulp for
/// sn, cn, dn against the rounded reference, ≤ 1 ulp for am and at m = 1. The project's
/// goal is 4 ulp, and that is what we require.
const JACOBI_ULP: f64 = 4.0;

/// Near a zero of sn or cn (a double u next to jK) the value is |u − jK| times a derivative;
/// the relative error there is (error of jK)/|u − jK| with the double-double K good to ~1e-32,
/// so we bound the *absolute* error by 1e-30·max(1, |u|) whenever |value| < 1e-8.
fn jacobi_ok(got: f64, want: f64, u: f64) -> bool {
    ulps(got, want) <= JACOBI_ULP
        || (want.abs() < 1e-8 && (got - want).abs() <= 1e-30 * u.abs().max(1.0))
}

fn region(m: f64, u: f64) -> String {
    let mr = if m == 0.0 {
        "m = 0"
    } else if m == 1.0 {
        "m = 1"
    } else if m < 0.0 {
        "m < 0"
    } else if m > 1.0 {
        "m > 1"
    } else if m < 1e-6 {
        "0 < m < 1e-6"
    } else if m <= 0.5 {
        "1e-6 ≤ m ≤ 0.5"
    } else if 1.0 - m > 1e-4 {
        "0.5 < m < 1-1e-4"
    } else {
        "1-1e-4 ≤ m < 1"
    };
    let ur = if u.abs() <= 10.0 {
        "|u| ≤ 10"
    } else {
        "10 < |u| ≤ 100"
    };
    format!("{mr:>17}, {ur:>14}")
}

#[derive(Default, Clone, Copy)]
struct Stat {
    n: usize,
    max_ulp: f64,
    max_abs: f64,
}

/// Compare a whole Jacobi reference file; print the maxima by region; return the failures.
fn check_jacobi_file(file: &str) -> Vec<String> {
    let mut stats: BTreeMap<String, [Stat; 4]> = BTreeMap::new();
    let mut bad = Vec::new();
    for row in data(file) {
        let (m, u) = (f(&row[0]), f(&row[1]));
        let want = [f(&row[2]), f(&row[3]), f(&row[4]), f(&row[5])];
        let j = jacobi(u, m);
        let got = [j.sn, j.cn, j.dn, j.am];
        for i in 0..4 {
            let key = if want[i].abs() < 1e-8 && want[i] != 0.0 {
                format!("{:>17}, {:>14}", "within 1e-8 of 0", "any u")
            } else {
                region(m, u)
            };
            let s = &mut stats.entry(key).or_default()[i];
            s.n += 1;
            s.max_ulp = s.max_ulp.max(ulps(got[i], want[i]));
            s.max_abs = s.max_abs.max((got[i] - want[i]).abs());
            if !jacobi_ok(got[i], want[i], u) {
                bad.push(format!(
                    "m = {m:e}, u = {u}, {}: got {:e}, want {:e} ({:.1} ulp)",
                    ["sn", "cn", "dn", "am"][i],
                    got[i],
                    want[i],
                    ulps(got[i], want[i])
                ));
            }
        }
    }
    eprintln!("{file}: max error [ulp / absolute] by region");
    for (k, s) in &stats {
        eprintln!(
            "  {k} (n={:3})  sn {:4.1}/{:.1e}  cn {:4.1}/{:.1e}  dn {:4.1}/{:.1e}  am {:4.1}/{:.1e}",
            s[0].n,
            s[0].max_ulp,
            s[0].max_abs,
            s[1].max_ulp,
            s[1].max_abs,
            s[2].max_ulp,
            s[2].max_abs,
            s[3].max_ulp,
            s[3].max_abs
        );
    }
    bad
}

/// The grid of the brief: m ∈ {0, 1e-10, 0.1, 0.5, 0.9, 0.99, 1−1e-6, 1−1e-12, 1, 1.5, 4,
/// −0.5, −3}, u ∈ ±{0, 1e-8, …, 100}, plus the doubles nearest ±jK (zeros of sn or cn).
#[test]
fn jacobi_grid_against_mpmath() {
    let bad = check_jacobi_file("jacobi_grid.csv");
    assert!(
        bad.is_empty(),
        "{} failures:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

/// 400 seeded random pairs: u ~ U(−100, 100); m ~ U(0, 1), 1 − 10^−U(1, 15.5),
/// 10^−U(0.5, 15), U(1, 10), −U(0, 10) in turn.
#[test]
fn jacobi_random_against_mpmath() {
    let bad = check_jacobi_file("jacobi_random.csv");
    assert!(
        bad.is_empty(),
        "{} failures:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

/// The Cephes `ellpj` scheme — the "common code" the brief warns about — re-derived here only
/// to show that the m → 1, large-u reference points discriminate: for m ≥ 1 − 1e-9 it uses
/// the first-order expansion about m = 1 (A&S 16.15.1–3), whose error grows like
/// (1 − m)·cosh²u, otherwise the descending Landen / AGM recursion of A&S 16.4.
fn cephes_style_ellpj(u: f64, m: f64) -> (f64, f64, f64) {
    if m >= 1.0 - 1e-9 {
        let q = 0.25 * (1.0 - m);
        let (ch, sh, th) = (u.cosh(), u.sinh(), u.tanh());
        let sech = 1.0 / ch;
        let w = sh * ch;
        return (
            th + q * (w - u) * sech * sech,
            sech - q * (w - u) * th * sech,
            sech + q * (w + u) * th * sech,
        );
    }
    let mut a = [0.0f64; 10];
    let mut cc = [0.0f64; 10];
    a[0] = 1.0;
    let mut b = (1.0 - m).sqrt();
    cc[0] = m.sqrt();
    let mut twon = 1.0;
    let mut i = 0;
    while (cc[i] / a[i]).abs() > EPS && i < 8 {
        a[i + 1] = (a[i] + b) / 2.0;
        cc[i + 1] = (a[i] - b) / 2.0;
        b = (a[i] * b).sqrt();
        twon *= 2.0;
        i += 1;
    }
    let mut phi = twon * a[i] * u;
    let mut prev = phi;
    while i > 0 {
        let t = cc[i] * phi.sin() / a[i];
        prev = phi;
        phi = (t.asin() + phi) / 2.0;
        i -= 1;
    }
    let (s, co) = phi.sin_cos();
    (s, co, co / (phi - prev).cos())
}

#[test]
fn jacobi_m_near_one_large_u() {
    let mut landen_worst: f64 = 0.0;
    let mut n = 0;
    for row in data("jacobi_grid.csv") {
        let (m, u) = (f(&row[0]), f(&row[1]));
        if m != 1.0 - 1e-12 || (u != 30.0 && u != 60.0 && u != -60.0) {
            continue;
        }
        n += 1;
        let (sn, cn, dn) = (f(&row[2]), f(&row[3]), f(&row[4]));
        let j = jacobi(u, m);
        for (g, w) in [(j.sn, sn), (j.cn, cn), (j.dn, dn)] {
            assert!(
                ulps(g, w) <= JACOBI_ULP,
                "m = 1-1e-12, u = {u}: got {g:e}, want {w:e}"
            );
        }
        let (ls, lc, ld) = cephes_style_ellpj(u, m);
        for (g, w) in [(ls, sn), (lc, cn), (ld, dn)] {
            landen_worst = landen_worst.max((g - w).abs() / w.abs());
        }
    }
    assert_eq!(n, 3);
    eprintln!("A&S 16.4 / Cephes-style code at m = 1-1e-12, u = 30, ±60: worst relative error {landen_worst:.1e}");
    assert!(
        landen_worst > 1e-8,
        "the reference points should defeat the naive method"
    );
}

/// K and E from the `ellip` crate (documented ~4e-16 relative, i.e. ≤ 2 ulp), and the
/// module's own double-double AGM quarter period (one final rounding: ≤ 1 ulp).
#[test]
fn complete_integrals_against_mpmath() {
    let mut worst = [0.0f64; 3];
    for row in data("ellipke.csv") {
        let (m, k, e) = (f(&row[0]), f(&row[1]), f(&row[2]));
        let errs = [
            ulps(ellip_k(m), k),
            ulps(ellip_e(m), e),
            ulps(JacobiParam::new(m).quarter_period(), k),
        ];
        for i in 0..3 {
            worst[i] = worst[i].max(errs[i]);
        }
        assert!(errs[0] <= 4.0, "K({m}) via ellip: {} ulp", errs[0]);
        assert!(errs[1] <= 4.0, "E({m}) via ellip: {} ulp", errs[1]);
        assert!(errs[2] <= 1.0, "K({m}) via dd AGM: {} ulp", errs[2]);
        assert!(ulps(quarter_period(m), k) <= 4.0);
    }
    eprintln!(
        "max error: K (ellip) {:.1} ulp, E (ellip) {:.1} ulp, K (dd AGM) {:.1} ulp",
        worst[0], worst[1], worst[2]
    );
    assert_eq!(ellip_k(1.0), f64::INFINITY);
    assert_eq!(ellip_e(1.0), 1.0);
    assert!(ellip_k(1.5).is_nan() && ellip_e(2.0).is_nan() && ellip_k(f64::NAN).is_nan());
}

/// Quarter periods outside [0, 1): m > 1 (librations, erratum E5) and m < 0, against the
/// integral K(1/m)/√m resp. K(m) from the reference file and the functions' own periodicity.
#[test]
fn quarter_period_all_m() {
    for &m in &[1.5, 4.0, 37.0, -0.5, -3.0, -1e6] {
        let t = quarter_period(m);
        let own = JacobiParam::new(m).quarter_period();
        assert!((t - own).abs() <= 4.0 * EPS * t, "m = {m}: {t} vs {own}");
        // sn changes sign over 2T; dn (m < 1) or cn (m > 1) has period 2T.
        let u = 0.3;
        let a = jacobi(u, m);
        let b = jacobi(u + 2.0 * own, m);
        let tol = 1e-14 * (1.0 + m.abs());
        assert!(
            (a.sn + b.sn).abs() < tol,
            "m = {m}: sn(u+2T) = {} vs -sn(u) = {}",
            b.sn,
            -a.sn
        );
        if m > 1.0 {
            assert!((a.cn - b.cn).abs() < tol && (a.dn + b.dn).abs() < tol);
        } else {
            assert!((a.dn - b.dn).abs() < tol && (a.cn + b.cn).abs() < tol);
        }
    }
}

#[test]
fn jacobi_special_inputs() {
    for j in [
        jacobi(f64::NAN, 0.5),
        jacobi(1.0, f64::NAN),
        jacobi(f64::INFINITY, 0.5),
        jacobi(1.0, f64::NEG_INFINITY),
    ] {
        assert!(j.sn.is_nan() && j.cn.is_nan() && j.dn.is_nan() && j.am.is_nan());
    }
    // Extreme but finite inputs never panic and stay in range.
    for &(u, m) in &[
        (1e300, 0.5),
        (-1e20, 1.0 - 1e-15),
        (1e10, 1e300),
        (3.0, -1e300),
        (1e-300, 5e-324),
    ] {
        let j = jacobi(u, m);
        assert!(
            j.sn.is_finite() && j.cn.is_finite() && j.dn.is_finite() && j.am.is_finite(),
            "{u} {m}: {j:?}"
        );
        assert!(
            j.sn.abs() <= 1.0 + 1e-12 && j.cn.abs() <= 1.0 + 1e-12,
            "{u} {m}: {j:?}"
        );
    }
    let j = jacobi(0.0, 0.7);
    assert_eq!((j.sn, j.cn, j.dn, j.am), (0.0, 1.0, 1.0, 0.0));
}

// ---------------------------------------------------------------------------------------------
// Hermite functions
// ---------------------------------------------------------------------------------------------

/// ψₙ(x) for n ≤ 500, |x| ≤ 40. The double-double recurrence (error growth ~n·1e-32) and
/// double-double Gaussian leave only the final rounding: ≤ 1 ulp (measured: 0). Subnormal
/// references (ψ₀(40) ≈ e^{−800} underflows) are checked absolutely.
#[test]
fn hermite_against_mpmath() {
    let mut worst: f64 = 0.0;
    let rows = data("hermite.csv");
    assert!(rows.len() > 150);
    for row in rows {
        let (n, x, want) = (row[0].parse::<usize>().unwrap(), f(&row[1]), f(&row[2]));
        let got = hermite_function(n, x);
        if want.abs() >= f64::MIN_POSITIVE {
            let e = ulps(got, want);
            worst = worst.max(e);
            assert!(e <= 1.0, "psi_{n}({x}) = {got:e}, want {want:e} ({e} ulp)");
        } else {
            assert!(
                (got - want).abs() <= 1e-320,
                "psi_{n}({x}) = {got:e}, want {want:e}"
            );
        }
    }
    eprintln!("Hermite functions: max error {worst:.1} ulp");
}

/// Orthonormality ∫ψₙψₘ = δₙₘ (n, m ≤ 120) by the trapezoid rule on [−40, 40], step 0.05:
/// for these entire, Gaussian-decaying integrands the rule is exact to rounding (its error is
/// ~e^{−π²/h²·…}), so the 1e-13 tolerance only absorbs the ~4000-term summation.
#[test]
#[allow(clippy::needless_range_loop)]
fn hermite_orthonormal() {
    let nmax = 120;
    let h = 0.05;
    let npts = (80.0 / h) as usize;
    let mut gram = vec![vec![0.0; nmax + 1]; nmax + 1];
    let mut psi = vec![0.0; nmax + 1];
    for i in 0..=npts {
        let x = -40.0 + i as f64 * h;
        hermite_functions(x, &mut psi);
        for a in 0..=nmax {
            for b in a..=nmax {
                gram[a][b] += h * psi[a] * psi[b];
            }
        }
    }
    for a in 0..=nmax {
        for b in a..=nmax {
            let want = if a == b { 1.0 } else { 0.0 };
            assert!(
                (gram[a][b] - want).abs() < 1e-13,
                "<psi_{a}, psi_{b}> = {}",
                gram[a][b]
            );
        }
    }
}

/// Derivatives: ψₙ' against the other form −xψₙ + √(2n)ψₙ₋₁ (no cancellation for |x| ≤ 3)
/// and against a fourth-order central difference (step 1e-3: truncation ~1e-13·|ψ⁽⁵⁾|).
#[test]
fn hermite_derivatives() {
    let n = 60;
    for &x in &[-3.0, -0.7, 0.0, 0.4, 2.9, 9.5] {
        let mut psi = vec![0.0; n + 1];
        let mut dpsi = vec![0.0; n + 1];
        hermite_functions_with_derivatives(x, &mut psi, &mut dpsi);
        let hstep = 1e-3;
        let at = |y: f64| {
            let mut v = vec![0.0; n + 1];
            hermite_functions(y, &mut v);
            v
        };
        let (p2, p1, m1, m2) = (
            at(x + 2.0 * hstep),
            at(x + hstep),
            at(x - hstep),
            at(x - 2.0 * hstep),
        );
        for k in 0..=n {
            let fd = (-p2[k] + 8.0 * p1[k] - 8.0 * m1[k] + m2[k]) / (12.0 * hstep);
            assert!(
                (dpsi[k] - fd).abs() < 1e-8 * (1.0 + k as f64),
                "psi'_{k}({x}) = {}, fd {fd}",
                dpsi[k]
            );
            if x.abs() <= 3.0 && k > 0 {
                let other = -x * psi[k] + (2.0 * k as f64).sqrt() * psi[k - 1];
                assert!(
                    (dpsi[k] - other).abs() < 1e-14 * (1.0 + k as f64),
                    "psi'_{k}({x})"
                );
            }
        }
    }
    let mut v = vec![0.0; 3];
    hermite_functions(f64::NAN, &mut v);
    assert!(v.iter().all(|z| z.is_nan()));
    hermite_functions(f64::INFINITY, &mut v);
    assert!(v.iter().all(|&z| z == 0.0));
    hermite_functions(1.0, &mut []);
}

// ---------------------------------------------------------------------------------------------
// (phieq)
// ---------------------------------------------------------------------------------------------

/// The even/odd solutions e, o of (phieq) and their derivatives, at the figure's k = 0.5,
/// γ = 0.05 (|x| ≤ 300, both sides of the matching point x_m ≈ 30.1) and at (1.3, 0.7),
/// (2, 0.1), (0, 0.3). The method is double-double throughout (Taylor stepping below x_m,
/// asymptotic series truncated at 2⁻⁶⁰ above), so each complex value should be the rounded
/// exact one: we allow |Δz| ≤ 2ε|z| + 2⁻⁶⁰·max|basis| (measured: ≤ 5e-18 normwise). A γ < 0
/// copy checks the conjugation φ(x; −γ) = conj φ(x; γ) against the same data.
#[test]
fn phieq_against_mpmath() {
    let mut eqs: BTreeMap<(u64, u64), (PhiEq, PhiEq)> = BTreeMap::new();
    let mut worst: f64 = 0.0;
    let rows = data("phieq.csv");
    assert!(rows.len() > 50);
    for row in rows {
        let (k, g, x) = (f(&row[0]), f(&row[1]), f(&row[2]));
        let v: Vec<f64> = row[3..11].iter().map(|s| f(s)).collect();
        let want = [c(v[0], v[1]), c(v[2], v[3]), c(v[4], v[5]), c(v[6], v[7])];
        let (eq, eq_neg) = eqs
            .entry((k.to_bits(), g.to_bits()))
            .or_insert_with(|| (PhiEq::new(k, g).unwrap(), PhiEq::new(k, -g).unwrap()));
        let scale = want.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let b = eq.basis(x);
        let bn = eq_neg.basis(x);
        for (got, got_neg, w) in [
            (b.e, bn.e, want[0]),
            (b.de, bn.de, want[1]),
            (b.o, bn.o, want[2]),
            (b.d_o, bn.d_o, want[3]),
        ] {
            let err = (got - w).norm();
            worst = worst.max(err / scale);
            let tol = 2.0 * EPS * w.norm() + 8.7e-19 * scale;
            assert!(
                err <= tol,
                "k = {k}, γ = {g}, x = {x}: got {got}, want {w} (err {err:e})"
            );
            assert!(
                (got_neg - w.conj()).norm() <= tol,
                "γ < 0 conjugation at x = {x}"
            );
        }
        // The general solution is the combination, e.g. the figure's data (i, 0), (0, i).
        let (p, dp) = eq.solution(c(0.3, -1.0), c(2.0, 0.5), x);
        let pw = c(0.3, -1.0) * want[0] + c(2.0, 0.5) * want[2];
        let dpw = c(0.3, -1.0) * want[1] + c(2.0, 0.5) * want[3];
        assert!((p - pw).norm() <= 8.0 * EPS * scale && (dp - dpw).norm() <= 8.0 * EPS * scale);
    }
    eprintln!("(phieq): max normwise relative error {worst:.1e}");
}

/// erratum E12 at the figure's k = 0.5, γ = 0.05: |e| → 35.9, |o| → 71.8, from the
/// matched asymptotic amplitudes and from the values at large x; the closed forms
/// lim|e| = e^{πc/2}√cosh(πc), lim|o| = e^{πc/2}√(sinh(πc)/c)/(2√γ), c = k²/(4γ) (DLMF 13.7.2
/// with |Γ(½+iy)|² = π/cosh πy, |Γ(1+iy)|² = πy/sinh πy, DLMF 5.4.3–4) to 1e-14; and one
/// solution at each end decays like 1/|x|, the other does not.
#[test]
fn phieq_errata_12_limits() {
    let (k, g) = (0.5, 0.05);
    let eq = PhiEq::new(k, g).unwrap();
    let cc = k * k / (4.0 * g);
    let pc = std::f64::consts::PI * cc;
    let lim_e = (pc / 2.0).exp() * pc.cosh().sqrt();
    let lim_o = (pc / 2.0).exp() * (pc.sinh() / cc).sqrt() / (2.0 * g.sqrt());
    let ae = eq.asymptotics(c(1.0, 0.0), c(0.0, 0.0)).unwrap();
    let ao = eq.asymptotics(c(0.0, 0.0), c(1.0, 0.0)).unwrap();
    eprintln!(
        "lim|e| = {} (closed form {lim_e}), lim|o| = {} (closed form {lim_o})",
        ae.a_plus.norm(),
        ao.a_plus.norm()
    );
    assert!((ae.a_plus.norm() - lim_e).abs() < 1e-14 * lim_e);
    assert!((ao.a_plus.norm() - lim_o).abs() < 1e-14 * lim_o);
    assert!(
        (lim_e - 35.9).abs() < 0.05 && (lim_o - 71.8).abs() < 0.05,
        "erratum E12 numbers"
    );
    // Parity: the same moduli at −∞.
    assert!((ae.a_minus.norm() - lim_e).abs() < 1e-14 * lim_e);
    assert!((ao.a_minus.norm() - lim_o).abs() < 1e-14 * lim_o);
    // |φ(x)| = |a| + O(1/x): at x = 1e4 within 2|b|/x.
    for (data, a) in [
        ((c(1.0, 0.0), c(0.0, 0.0)), ae),
        ((c(0.0, 0.0), c(1.0, 0.0)), ao),
    ] {
        for &x in &[1e4, -1e4] {
            let (p, dp) = eq.solution(data.0, data.1, x);
            let (aa, bb) = if x > 0.0 {
                (a.a_plus, a.b_plus)
            } else {
                (a.a_minus, a.b_minus)
            };
            assert!(
                (p.norm() - aa.norm()).abs() <= 2.0 * bb.norm() / x.abs() + 1e-12,
                "|φ({x})| = {}",
                p.norm()
            );
            // |φ'| → 2γ|b|.
            let nu = k * k / (2.0 * g);
            let bound = 2.0 * (aa.norm() * nu + bb.norm()) / x.abs();
            assert!(
                (dp.norm() - 2.0 * g * bb.norm()).abs() <= bound,
                "|φ'({x})| = {}",
                dp.norm()
            );
        }
    }
    // The decaying solutions: |x φ(x)| → |b₊| at +∞ while |φ| → |a₋| ≠ 0 at −∞.
    for plus in [true, false] {
        let (p0, dp0) = eq.decaying_data(plus).unwrap();
        let a = eq.asymptotics(p0, dp0).unwrap();
        let (a_here, b_here, a_there) = if plus {
            (a.a_plus, a.b_plus, a.a_minus)
        } else {
            (a.a_minus, a.b_minus, a.a_plus)
        };
        assert!(
            a_here.norm() < 1e-13 * a_there.norm(),
            "a at the decaying end = {}",
            a_here.norm()
        );
        let s = if plus { 1.0 } else { -1.0 };
        let mut prev = f64::INFINITY;
        for &x in &[100.0, 1e3, 1e4, 1e5] {
            let (p, _) = eq.solution(p0, dp0, s * x);
            let xp = x * p.norm();
            assert!(
                (xp - b_here.norm()).abs()
                    <= 50.0 * b_here.norm() / (x * x) + 2.0 * x * a_here.norm(),
                "x|φ| = {xp} at {}",
                s * x
            );
            assert!(p.norm() < prev);
            prev = p.norm();
            let (q, _) = eq.solution(p0, dp0, -s * x);
            assert!(
                (q.norm() - a_there.norm()).abs() < 0.05 * a_there.norm(),
                "other end does not decay"
            );
        }
    }
}

/// erratum E11: I = r'² + w² − 4k²r² is conserved along solutions (checked at 400 points
/// of [−60, 60] for the figure's data and two others), and equals −(k²|φ|² − |φ'|²)²/k².
/// Both sides are O(|φ|⁴): the tolerance 1e-13·(|φ|² + |φ'|²/k²)² allows the ~1e-16
/// relative errors of φ, φ' times the cancellation in I.
#[test]
fn phieq_errata_11_invariant() {
    use dressing::special::rw_quantities;
    for &(k, g) in &[(0.5, 0.05), (1.3, 0.7), (2.0, -0.1)] {
        let eq = PhiEq::new(k, g).unwrap();
        for (p0, dp0) in [
            (c(1.0, 0.0), c(0.0, 0.0)),
            (c(0.0, 0.0), c(1.0, 0.0)),
            (c(0.0, 1.0), c(0.7, -0.2)),
        ] {
            let i0 = rw_quantities(k, p0, dp0).invariant;
            for j in 0..=400 {
                let x = -60.0 + 0.3 * j as f64;
                let (p, dp) = eq.solution(p0, dp0, x);
                let q = rw_quantities(k, p, dp);
                let size = (p.norm_sqr() + dp.norm_sqr() / (k * k)).powi(2);
                assert!(
                    (q.invariant - i0).abs() <= 1e-13 * size,
                    "k={k} γ={g} x={x}: I = {} vs {i0}",
                    q.invariant
                );
                let closed = -(k * k * p.norm_sqr() - dp.norm_sqr()).powi(2) / (k * k);
                assert!((q.invariant - closed).abs() <= 1e-13 * size);
            }
        }
    }
}

/// The ODE itself: the derivative returned is the derivative of the value (fourth-order
/// central difference, step 1e-3), and φ'' from a difference of φ' satisfies (phieq);
/// across the matching point the two methods join continuously.
#[test]
fn phieq_residual_and_continuity() {
    for &(k, g) in &[(0.5, 0.05), (3.0, 0.05), (0.5, 100.0)] {
        let eq = PhiEq::new(k, g).unwrap();
        let xm = eq.matching_point().unwrap();
        for &x in &[
            0.0,
            0.37,
            5.0,
            xm * 0.999,
            xm,
            xm * 1.001,
            2.0 * xm,
            -1.5 * xm,
        ] {
            let h = 1e-3 / (1.0 + g * x.abs());
            let at = |y: f64| eq.solution(c(1.0, 0.3), c(-0.4, 1.0), y);
            let (p, dp) = at(x);
            let (p2, d2) = at(x + 2.0 * h);
            let (p1, d1) = at(x + h);
            let (m1, e1) = at(x - h);
            let (m2, e2) = at(x - 2.0 * h);
            let fd = (-p2 + 8.0 * p1 - 8.0 * m1 + m2) / (12.0 * h);
            let fdd = (-d2 + 8.0 * d1 - 8.0 * e1 + e2) / (12.0 * h);
            let scale = 1.0 + p.norm() + dp.norm();
            assert!(
                (fd - dp).norm() < 1e-8 * scale,
                "k={k} γ={g} x={x}: φ' {dp} vs fd {fd}"
            );
            let resid = fdd - Complex64::i() * 2.0 * g * x * dp - k * k * p;
            assert!(
                resid.norm() < 1e-7 * scale * (1.0 + g * x.abs()),
                "k={k} γ={g} x={x}: residual {resid}"
            );
        }
        // Continuity at x_m to rounding: the (asymptotic) value just above x_m against the
        // (Taylor) value at x_m plus the derivative term.
        let below = eq.basis(xm);
        let xa = xm * (1.0 + 4.0 * EPS);
        let above = eq.basis(xa);
        let s = below.e.norm() + below.o.norm() + below.de.norm() + below.d_o.norm();
        let dx = xa - xm;
        let jump = (below.e + below.de * dx - above.e).norm()
            + (below.o + below.d_o * dx - above.o).norm();
        assert!(jump < 1e-14 * s, "k={k} γ={g}: jump {jump:e} at x_m");
    }
}

#[test]
fn phieq_gamma_zero_and_errors() {
    let eq = PhiEq::new(0.5, 0.0).unwrap();
    let b = eq.basis(2.0);
    assert!(
        (b.e.re - 1.0f64.cosh()).abs() < 4.0 * EPS
            && (b.o.re - 2.0 * 1.0f64.sinh()).abs() < 8.0 * EPS
    );
    assert!(eq.asymptotics(c(1.0, 0.0), c(0.0, 0.0)).is_none() && eq.nu().is_none());
    let free = PhiEq::new(0.0, 0.0).unwrap().basis(3.0);
    assert_eq!((free.e, free.o), (c(1.0, 0.0), c(3.0, 0.0)));
    assert!(matches!(
        PhiEq::new(f64::NAN, 0.1),
        Err(SpecialError::NonFinite { name: "k", .. })
    ));
    assert!(matches!(
        PhiEq::new(1.0, f64::INFINITY),
        Err(SpecialError::NonFinite { name: "gamma", .. })
    ));
    // κ = 500: the solutions reach ~e^{785} and cannot be represented.
    assert!(matches!(
        PhiEq::new(1.0, 1e-3),
        Err(SpecialError::Overflow { .. })
    ));
    let eq = PhiEq::new(0.5, 0.05).unwrap();
    assert!(eq.basis(f64::NAN).e.re.is_nan());
    assert_eq!(eq.nu(), Some(c(0.0, 2.5)));
}

/// Extreme but finite parameters: no panic; either a typed error or finite/NaN values.
#[test]
fn phieq_extreme_inputs_do_not_panic() {
    for &(k, g) in &[
        (0.0, 1e-300),
        (1.0, 5e-324),
        (1e200, 1.0),
        (1.0, 1e300),
        (1e-300, 1e-3),
        (0.0, -2.0),
    ] {
        match PhiEq::new(k, g) {
            Ok(eq) => {
                for &x in &[0.0, 1e-300, 1.0, -7.5, 1e10, 1e300, -1e300] {
                    let _ = eq.solution(c(1.0, 0.0), c(0.0, 1.0), x);
                }
                let _ = eq.asymptotics(c(1.0, 0.0), c(0.0, 0.0));
                let _ = eq.decaying_data(true);
            }
            Err(e) => eprintln!("k = {k}, γ = {g}: {e}"),
        }
    }
    assert!(hermite_function(usize::MAX, 1.0).is_nan());
}
