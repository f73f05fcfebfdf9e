//! Periodic d×d matrix functions on a uniform grid, held by their Fourier coefficients: the
//! state of the flows of section 8, and the trigonometric potential it defines for the
//! spectral checks.

use super::KdvError;
use crate::linalg::CMat;
use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::PI;
use std::sync::Arc;

/// Which function a [`PeriodicField`] holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldKind {
    /// The potential U of `L = −D² + U`.
    Potential,
    /// The matrix V of (ufv), `U = 2V_x` (the variable of (vt) and of the nonlocal flows).
    V,
}

/// The FFTs of one grid size and the wavenumbers `κ_m = 2πm/T` in FFT order (the Nyquist
/// mode, which has no well-defined derivative, gets κ = 0).
#[derive(Clone)]
pub struct Grid {
    n: usize,
    period: f64,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    kappa: Vec<f64>,
}

impl std::fmt::Debug for Grid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Grid")
            .field("n", &self.n)
            .field("period", &self.period)
            .finish()
    }
}

impl Grid {
    /// `n` points on one period `[0, T)`: n even, at least 16, at most
    /// [`crate::limits::MAX_KDV_POINTS`]; T finite and positive.
    pub fn new(n: usize, period: f64) -> Result<Self, KdvError> {
        if !(16..=crate::limits::MAX_KDV_POINTS).contains(&n) || n % 2 == 1 {
            return Err(KdvError::Points(n));
        }
        if !crate::spectral::potential::period_in_range(period) {
            return Err(KdvError::Period(period));
        }
        let mut planner = FftPlanner::new();
        let kappa = (0..n)
            .map(|p| {
                if 2 * p == n {
                    0.0
                } else {
                    let m = if 2 * p < n {
                        p as f64
                    } else {
                        p as f64 - n as f64
                    };
                    2.0 * PI * m / period
                }
            })
            .collect();
        Ok(Grid {
            n,
            period,
            forward: planner.plan_fft_forward(n),
            inverse: planner.plan_fft_inverse(n),
            kappa,
        })
    }

    /// Number of points (and Fourier modes) per entry.
    pub fn points(&self) -> usize {
        self.n
    }

    /// The period T.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The grid points `x_p = pT/n`.
    pub fn x(&self, p: usize) -> f64 {
        self.period * p as f64 / self.n as f64
    }

    /// The wavenumbers κ in FFT order.
    pub fn kappa(&self) -> &[f64] {
        &self.kappa
    }

    /// The mode number m of FFT position p.
    pub fn mode(&self, p: usize) -> i64 {
        if 2 * p < self.n {
            p as i64
        } else {
            p as i64 - self.n as i64
        }
    }

    /// Samples → coefficients, in place, for each block of n values (normalised by 1/n).
    pub fn to_fourier(&self, data: &mut [Complex64]) {
        self.forward.process(data);
        let s = 1.0 / self.n as f64;
        for z in data.iter_mut() {
            *z *= s;
        }
    }

    /// Coefficients → samples, in place, for each block of n values.
    pub fn to_physical(&self, data: &mut [Complex64]) {
        self.inverse.process(data);
    }

    /// The length of the scratch buffer that [`Grid::fft_with`] needs.
    pub(crate) fn scratch_len(&self) -> usize {
        self.forward
            .get_inplace_scratch_len()
            .max(self.inverse.get_inplace_scratch_len())
    }

    /// The unnormalised FFT (forward: samples → n·coefficients, as [`Grid::to_fourier`]
    /// without the 1/n; inverse: as [`Grid::to_physical`]) of each block of n values, in
    /// place, with a caller's scratch of at least [`Grid::scratch_len`] values (no
    /// allocation).
    pub(crate) fn fft_with(
        &self,
        forward: bool,
        data: &mut [Complex64],
        scratch: &mut [Complex64],
    ) {
        let fft = if forward {
            &self.forward
        } else {
            &self.inverse
        };
        let len = fft.get_inplace_scratch_len();
        fft.process_with_scratch(data, &mut scratch[..len]);
    }

    /// Multiply each block of coefficients by `(iκ)^k` (the k-th derivative).
    pub fn differentiate(&self, data: &mut [Complex64], k: u32) {
        if k == 0 {
            return;
        }
        for block in data.chunks_mut(self.n) {
            for (z, &kap) in block.iter_mut().zip(&self.kappa) {
                *z *= Complex64::new(0.0, kap).powu(k);
            }
        }
    }

    /// Zero the modes |m| > n/3 in each block (the 2/3 rule, exact for quadratic products).
    pub fn dealias(&self, data: &mut [Complex64]) {
        let cut = self.n / 3;
        for block in data.chunks_mut(self.n) {
            for (p, z) in block.iter_mut().enumerate() {
                if self.mode(p).unsigned_abs() as usize > cut {
                    *z = Complex64::new(0.0, 0.0);
                }
            }
        }
    }
}

/// A periodic d×d matrix function on a [`Grid`], by the Fourier coefficients of its d² entries
/// (entry (i, j) occupies `coefficients()[(i·d + j)·n .. (i·d + j + 1)·n]`, FFT order).
#[derive(Debug, Clone)]
pub struct PeriodicField {
    grid: Grid,
    d: usize,
    kind: FieldKind,
    hat: Vec<Complex64>,
    real: bool,
}

impl PeriodicField {
    /// Sample `f` at the grid points (d ≥ 1, at most [`crate::limits::MAX_KDV_DIM`]); errors
    /// for non-finite values. The field is marked real when every sample is.
    pub fn from_fn(
        grid: Grid,
        d: usize,
        kind: FieldKind,
        mut f: impl FnMut(f64, &mut CMat),
    ) -> Result<Self, KdvError> {
        if d == 0 || d > crate::limits::MAX_KDV_DIM {
            return Err(KdvError::Dimension(d));
        }
        let n = grid.points();
        let mut hat = vec![Complex64::new(0.0, 0.0); d * d * n];
        let mut m = CMat::zeros(d, d);
        let mut real = true;
        for p in 0..n {
            let x = grid.x(p);
            f(x, &mut m);
            for i in 0..d {
                for j in 0..d {
                    let z = m[(i, j)];
                    if !(z.re.is_finite() && z.im.is_finite()) {
                        return Err(KdvError::NonFinite {
                            x,
                            row: i + 1,
                            col: j + 1,
                        });
                    }
                    real &= z.im == 0.0;
                    hat[(i * d + j) * n + p] = z;
                }
            }
        }
        grid.to_fourier(&mut hat);
        Ok(PeriodicField {
            grid,
            d,
            kind,
            hat,
            real,
        })
    }

    /// A field from its values at the n grid points (each d×d).
    pub fn from_samples(grid: Grid, kind: FieldKind, samples: &[CMat]) -> Result<Self, KdvError> {
        if samples.len() != grid.points() {
            return Err(KdvError::Length {
                expected: grid.points(),
                got: samples.len(),
            });
        }
        let d = samples[0].nrows();
        if let Some(m) = samples.iter().find(|m| m.nrows() != d || m.ncols() != d) {
            return Err(KdvError::Shape {
                what: "a sample",
                d,
                rows: m.nrows(),
                cols: m.ncols(),
            });
        }
        let mut next = samples.iter();
        PeriodicField::from_fn(grid, d, kind, |_, out| {
            // from_fn visits the grid points in order, once each
            if let Some(m) = next.next() {
                out.copy_from(m);
            }
        })
    }

    /// A field from its coefficients (length d²n, layout as in the type's documentation).
    pub fn from_coefficients(
        grid: Grid,
        d: usize,
        kind: FieldKind,
        hat: Vec<Complex64>,
        real: bool,
    ) -> Result<Self, KdvError> {
        if d == 0 || d > crate::limits::MAX_KDV_DIM {
            return Err(KdvError::Dimension(d));
        }
        if hat.len() != d * d * grid.points() {
            return Err(KdvError::Length {
                expected: d * d * grid.points(),
                got: hat.len(),
            });
        }
        if let Some(k) = hat
            .iter()
            .position(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            return Err(KdvError::NonFiniteCoefficient(k));
        }
        Ok(PeriodicField {
            grid,
            d,
            kind,
            hat,
            real,
        })
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The dimension d.
    pub fn dim(&self) -> usize {
        self.d
    }

    /// What the field holds.
    pub fn kind(&self) -> FieldKind {
        self.kind
    }

    /// Whether the field is real (its samples were real and the flows keep it so).
    pub fn is_real(&self) -> bool {
        self.real
    }

    /// Mark the field real or not (a run marks its fields real when the flow keeps them so).
    pub(crate) fn set_real(&mut self, real: bool) {
        self.real = real;
    }

    /// The Fourier coefficients (see the type's documentation).
    pub fn coefficients(&self) -> &[Complex64] {
        &self.hat
    }

    pub(crate) fn coefficients_mut(&mut self) -> &mut [Complex64] {
        &mut self.hat
    }

    /// The values at the grid points.
    pub fn samples(&self) -> Vec<CMat> {
        let (n, d) = (self.grid.points(), self.d);
        let mut data = self.hat.clone();
        for block in data.chunks_mut(n) {
            self.grid.to_physical(block);
        }
        (0..n)
            .map(|p| CMat::from_fn(d, d, |i, j| data[(i * d + j) * n + p]))
            .collect()
    }

    /// The k-th derivative, as a field of the same kind.
    pub fn derivative(&self, k: u32) -> PeriodicField {
        let mut out = self.clone();
        self.grid.differentiate(&mut out.hat, k);
        out
    }

    /// The potential U: itself for [`FieldKind::Potential`], `2V_x` for [`FieldKind::V`].
    pub fn potential(&self) -> PeriodicField {
        match self.kind {
            FieldKind::Potential => self.clone(),
            FieldKind::V => {
                let mut u = self.derivative(1);
                for z in u.hat.iter_mut() {
                    *z *= 2.0;
                }
                u.kind = FieldKind::Potential;
                u
            }
        }
    }

    /// The Fourier tail: the largest coefficient with |m| > n/4 over the largest
    /// coefficient (0 for a zero field). A resolved smooth field has a tail at rounding.
    pub fn tail(&self) -> f64 {
        let n = self.grid.points();
        let (mut top, mut all) = (0.0f64, 0.0f64);
        for block in self.hat.chunks(n) {
            for (p, z) in block.iter().enumerate() {
                let a = z.norm();
                all = all.max(a);
                if self.grid.mode(p).unsigned_abs() as usize > n / 4 {
                    top = top.max(a);
                }
            }
        }
        if all > 0.0 {
            top / all
        } else {
            0.0
        }
    }

    /// The largest |coefficient| (a size for relative errors).
    pub fn max_coefficient(&self) -> f64 {
        self.hat.iter().map(|z| z.norm()).fold(0.0, f64::max)
    }

    /// The largest entry difference of two fields on the same grid (∞ for a mismatch of
    /// shape or grid), on the samples.
    pub fn max_difference(&self, other: &PeriodicField) -> f64 {
        if self.d != other.d || self.grid.points() != other.grid.points() {
            return f64::INFINITY;
        }
        let (a, b) = (self.samples(), other.samples());
        a.iter()
            .zip(&b)
            .map(|(x, y)| (x - y).iter().map(|z| z.norm()).fold(0.0, f64::max))
            .fold(0.0, f64::max)
    }

    /// Make the coefficients those of a real function (`ĉ_{−m} = conj(ĉ_m)`, the Nyquist mode
    /// real), for a real field after a step.
    pub(crate) fn project_real(&mut self) {
        if !self.real {
            return;
        }
        let n = self.grid.points();
        for block in self.hat.chunks_mut(n) {
            block[0].im = 0.0;
            block[n / 2].im = 0.0;
            for p in 1..n / 2 {
                let a = block[p];
                let b = block[n - p].conj();
                let avg = (a + b) * 0.5;
                block[p] = avg;
                block[n - p] = avg.conj();
            }
        }
    }

    /// The trigonometric interpolant of U (see [`FieldKind`]) as a potential of period T,
    /// for the spectral checks.
    pub fn trig_potential(&self) -> TrigPotential {
        let u = self.potential();
        let n = u.grid.points();
        let d = u.d;
        // keep the modes |m| < n/2 (the Nyquist mode is dropped: it has no real interpolant)
        let modes: Vec<(i64, usize)> = (0..n)
            .filter(|&p| 2 * p != n)
            .map(|p| (u.grid.mode(p), p))
            .collect();
        let symmetric = {
            let mut s = true;
            for i in 0..d {
                for j in 0..i {
                    for p in 0..n {
                        let a = u.hat[(i * d + j) * n + p];
                        let b = u.hat[(j * d + i) * n + p];
                        s &= (a - b).norm() <= 1e-13 * u.max_coefficient().max(1e-300);
                    }
                }
            }
            s
        };
        TrigPotential {
            d,
            period: u.grid.period(),
            coefficients: modes
                .iter()
                .map(|&(m, p)| (m, CMat::from_fn(d, d, |i, j| u.hat[(i * d + j) * n + p])))
                .collect(),
            real: u.real,
            symmetric,
        }
    }
}

/// The trigonometric polynomial `U(x) = Σ_m Û_m e^{2πimx/T}` of a [`PeriodicField`], as a
/// [`crate::spectral::Potential`] (the potential (schper) of the spectral checks).
#[derive(Debug, Clone)]
pub struct TrigPotential {
    d: usize,
    period: f64,
    coefficients: Vec<(i64, CMat)>,
    real: bool,
    symmetric: bool,
}

impl crate::spectral::Potential for TrigPotential {
    fn dim(&self) -> usize {
        self.d
    }

    fn eval_into(&self, x: f64, out: &mut CMat) {
        out.fill(Complex64::new(0.0, 0.0));
        let w = 2.0 * PI * x / self.period;
        for (m, c) in &self.coefficients {
            let e = Complex64::from_polar(1.0, w * *m as f64);
            for (o, z) in out.iter_mut().zip(c.iter()) {
                *o += z * e;
            }
        }
        if self.real {
            for o in out.iter_mut() {
                o.im = 0.0;
            }
        }
        if self.symmetric {
            let t = out.transpose();
            *out = (&*out + t) * Complex64::new(0.5, 0.0);
        }
    }

    fn period(&self) -> Option<f64> {
        Some(self.period)
    }

    fn is_real(&self) -> bool {
        self.real
    }

    fn is_symmetric(&self) -> bool {
        self.symmetric
    }
}
