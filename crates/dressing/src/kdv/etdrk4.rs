//! The exponential time-differencing Runge–Kutta scheme ETDRK4 of Cox and Matthews with the
//! φ-functions evaluated by contour integrals (Kassam and Trefethen, SIAM J. Sci. Comput. 26,
//! 2005), for `y_t = 𝓛y + 𝓝(y)` with 𝓛 diagonal in Fourier space; step-size control by step
//! doubling with local extrapolation.

use super::field::PeriodicField;
use super::flow::{Flow, Rhs};
use super::KdvError;
use num_complex::Complex64;
use std::collections::HashMap;
use std::f64::consts::PI;

/// The coefficients of one step size, per Fourier position (`f2` holds twice Cox and
/// Matthews' f₂, the factor with which it enters the step).
#[derive(Debug, Clone)]
struct Coefficients {
    e: Vec<Complex64>,
    e2: Vec<Complex64>,
    q: Vec<Complex64>,
    f1: Vec<Complex64>,
    f2: Vec<Complex64>,
    f3: Vec<Complex64>,
}

/// Points on the contour of the φ-function means.
const CONTOUR_POINTS: usize = 32;

impl Coefficients {
    /// Kassam–Trefethen's formulas, each averaged over a circle of radius 1 around z = h𝓛
    /// (the cancellation of the closed forms near z = 0 never occurs on the circle).
    fn new(linear: &[Complex64], h: f64) -> Self {
        let m = linear.len();
        let mut c = Coefficients {
            e: Vec::with_capacity(m),
            e2: Vec::with_capacity(m),
            q: Vec::with_capacity(m),
            f1: Vec::with_capacity(m),
            f2: Vec::with_capacity(m),
            f3: Vec::with_capacity(m),
        };
        let roots: Vec<Complex64> = (0..CONTOUR_POINTS)
            .map(|j| {
                Complex64::from_polar(1.0, 2.0 * PI * (j as f64 + 0.5) / CONTOUR_POINTS as f64)
            })
            .collect();
        for &l in linear {
            let z = l * h;
            let (mut q, mut f1, mut f2, mut f3) = (
                Complex64::new(0.0, 0.0),
                Complex64::new(0.0, 0.0),
                Complex64::new(0.0, 0.0),
                Complex64::new(0.0, 0.0),
            );
            for r in &roots {
                let w = z + r;
                let ew = w.exp();
                let w3 = w * w * w;
                q += ((w * 0.5).exp() - 1.0) / w;
                f1 += (-4.0 - w + ew * (4.0 - 3.0 * w + w * w)) / w3;
                f2 += (2.0 + w + ew * (w - 2.0)) / w3;
                f3 += (-4.0 - 3.0 * w - w * w + ew * (4.0 - w)) / w3;
            }
            let s = h / CONTOUR_POINTS as f64;
            c.e.push(z.exp());
            c.e2.push((z * 0.5).exp());
            c.q.push(q * s);
            c.f1.push(f1 * s);
            c.f2.push(2.0 * (f2 * s));
            c.f3.push(f3 * s);
        }
        c
    }
}

/// Options of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KdvOptions {
    /// Relative tolerance of the local error (max norm on the Fourier coefficients, relative
    /// to the largest coefficient).
    pub rtol: f64,
    /// A fixed step instead of the step-size control (the last step of each output interval
    /// is shortened to meet it).
    pub fixed_step: Option<f64>,
    /// The largest number of step attempts.
    pub max_steps: usize,
    /// The largest Fourier tail ([`PeriodicField::tail`]) the run accepts before it stops as
    /// unresolved.
    pub max_tail: f64,
}

impl Default for KdvOptions {
    fn default() -> Self {
        KdvOptions {
            rtol: 1e-11,
            fixed_step: None,
            max_steps: 200_000,
            max_tail: 1e-9,
        }
    }
}

/// A field at one time of a run.
#[derive(Debug, Clone)]
pub struct Snapshot {
    /// The time t.
    pub t: f64,
    /// The field at t.
    pub field: PeriodicField,
}

/// The result of [`KdvSolver::run`]: the snapshots reached, and why the run stopped early
/// (if it did; the snapshots before that are kept).
#[derive(Debug, Clone)]
pub struct KdvRun {
    /// The flow.
    pub flow: Flow,
    /// Snapshots at the requested times (the first at t = 0).
    pub snapshots: Vec<Snapshot>,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts.
    pub rejected: usize,
    /// Why the run stopped before the last requested time.
    pub stopped: Option<KdvError>,
}

/// ETDRK4 for one flow on one grid.
#[derive(Debug, Clone)]
pub struct KdvSolver {
    rhs: Rhs,
    cache: HashMap<u64, Coefficients>,
    flow: Flow,
    // work arrays
    nv: Vec<Complex64>,
    na: Vec<Complex64>,
    nb: Vec<Complex64>,
    nc: Vec<Complex64>,
    a: Vec<Complex64>,
    b: Vec<Complex64>,
    c: Vec<Complex64>,
}

impl KdvSolver {
    /// A solver for `flow` on fields shaped like `like` (grid, dimension and kind).
    pub fn new(like: &PeriodicField, flow: &Flow) -> Result<Self, KdvError> {
        let rhs = Rhs::new(like.grid(), like.dim(), like.kind(), flow)?;
        let size = like.coefficients().len();
        let z = vec![Complex64::new(0.0, 0.0); size];
        Ok(KdvSolver {
            rhs,
            cache: HashMap::new(),
            flow: flow.clone(),
            nv: z.clone(),
            na: z.clone(),
            nb: z.clone(),
            nc: z.clone(),
            a: z.clone(),
            b: z.clone(),
            c: z,
        })
    }

    /// Compute and cache the coefficients of h if they are not cached.
    fn prepare(&mut self, h: f64) {
        if !self.cache.contains_key(&h.to_bits()) {
            if self.cache.len() > 64 {
                self.cache.clear();
            }
            let co = Coefficients::new(&self.rhs.linear, h);
            self.cache.insert(h.to_bits(), co);
        }
    }

    /// One ETDRK4 step of size h, in place on the coefficients `y`.
    pub fn step(&mut self, y: &mut [Complex64], h: f64) -> Result<(), KdvError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(KdvError::Step(h));
        }
        if y.len() != self.nv.len() {
            return Err(KdvError::Length {
                expected: self.nv.len(),
                got: y.len(),
            });
        }
        let n = self.rhs.linear.len();
        self.prepare(h);
        let co = &self.cache[&h.to_bits()];
        let (nv, na, nb, nc) = (&mut self.nv, &mut self.na, &mut self.nb, &mut self.nc);
        let (a, b, c) = (&mut self.a, &mut self.b, &mut self.c);
        self.rhs.nonlinear(y, nv)?;
        half_step(co, n, y, nv, a);
        self.rhs.nonlinear(a, na)?;
        half_step(co, n, y, na, b);
        self.rhs.nonlinear(b, nb)?;
        // per block of n coefficients (one matrix entry), position by position
        for (cb, (ab, (nbb, nvb))) in c
            .chunks_mut(n)
            .zip(a.chunks(n).zip(nb.chunks(n).zip(nv.chunks(n))))
        {
            for (p, c) in cb.iter_mut().enumerate() {
                *c = co.e2[p] * ab[p] + co.q[p] * (2.0 * nbb[p] - nvb[p]);
            }
        }
        self.rhs.nonlinear(c, nc)?;
        for (yb, (((nv, na), nb), nc)) in y.chunks_mut(n).zip(
            nv.chunks(n)
                .zip(na.chunks(n))
                .zip(nb.chunks(n))
                .zip(nc.chunks(n)),
        ) {
            for (p, y) in yb.iter_mut().enumerate() {
                *y =
                    co.e[p] * *y + co.f1[p] * nv[p] + co.f2[p] * (na[p] + nb[p]) + co.f3[p] * nc[p];
            }
        }
        Ok(())
    }

    /// Integrate from `initial` (at t = 0) through the increasing times `times` (each > 0),
    /// keeping a snapshot at t = 0 and at each time. `progress` is called with the time
    /// reached after each accepted step. A blow-up, an unresolved field, a flow leaving the
    /// periodic class or the step limit stop the run; the snapshots computed so far are
    /// returned with the reason in [`KdvRun::stopped`].
    pub fn run(
        &mut self,
        initial: &PeriodicField,
        times: &[f64],
        opts: &KdvOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<KdvRun, KdvError> {
        if initial.coefficients().len() != self.nv.len() {
            return Err(KdvError::Length {
                expected: self.nv.len(),
                got: initial.coefficients().len(),
            });
        }
        if times.is_empty()
            || times.iter().any(|t| !(t.is_finite() && *t > 0.0))
            || times.windows(2).any(|w| w[1] <= w[0])
        {
            return Err(KdvError::Times);
        }
        if !(opts.rtol.is_finite() && opts.rtol > 0.0) {
            return Err(KdvError::Tolerance(opts.rtol));
        }
        if let Some(h) = opts.fixed_step {
            if !(h.is_finite() && h > 0.0) {
                return Err(KdvError::Step(h));
            }
        }
        let tail0 = initial.tail();
        if tail0 > opts.max_tail {
            return Err(KdvError::Unresolved {
                t: 0.0,
                tail: tail0,
                points: initial.grid().points(),
            });
        }
        let mut field = initial.clone();
        let scale0 = initial.max_coefficient().max(f64::MIN_POSITIVE);
        let mut run = KdvRun {
            flow: self.flow.clone(),
            snapshots: vec![Snapshot {
                t: 0.0,
                field: initial.clone(),
            }],
            steps: 0,
            rejected: 0,
            stopped: None,
        };
        let mut t = 0.0;
        // a first step from the size of the right-hand side, a power of two
        let mut h = match opts.fixed_step {
            Some(h) => h,
            None => initial_step(self, &field, times[times.len() - 1])?,
        };
        let mut y2 = field.coefficients().to_vec();
        let mut y1 = y2.clone();
        let mut attempts = 0usize;
        for &t_out in times {
            while t < t_out {
                attempts += 1;
                if attempts > opts.max_steps {
                    run.stopped = Some(KdvError::MaxSteps {
                        limit: opts.max_steps,
                        t,
                    });
                    return Ok(run);
                }
                let last = t + h >= t_out * (1.0 - 4.0 * f64::EPSILON);
                let hh = if last { t_out - t } else { h };
                let outcome = if opts.fixed_step.is_some() {
                    y2.copy_from_slice(field.coefficients());
                    self.step(&mut y2, hh).map(|_| 0.0)
                } else {
                    // step doubling: one step of hh against two of hh/2
                    y1.copy_from_slice(field.coefficients());
                    y2.copy_from_slice(field.coefficients());
                    self.step(&mut y1, hh)
                        .and_then(|_| self.step(&mut y2, 0.5 * hh))
                        .and_then(|_| self.step(&mut y2, 0.5 * hh))
                        .map(|_| {
                            let scale = y2.iter().map(|z| z.norm()).fold(0.0, f64::max);
                            let diff = y1
                                .iter()
                                .zip(&y2)
                                .map(|(a, b)| (a - b).norm())
                                .fold(0.0, f64::max);
                            // the error of the half steps is about diff/15 (order 4)
                            diff / 15.0 / (opts.rtol * scale.max(scale0 * 1e-3))
                        })
                };
                let err = match outcome {
                    Ok(e) if e.is_finite() => e,
                    Ok(_) | Err(KdvError::BlowUp) => f64::INFINITY,
                    Err(e) => {
                        run.stopped = Some(e);
                        return Ok(run);
                    }
                };
                if err <= 1.0 {
                    if opts.fixed_step.is_none() {
                        // local extrapolation: (16 y_{h/2} − y_h)/15 cancels the leading
                        // error term (the estimate above stays a bound for the half steps)
                        for (b, a) in y2.iter_mut().zip(&y1) {
                            *b = (*b * 16.0 - a) / 15.0;
                        }
                    }
                    field.coefficients_mut().copy_from_slice(&y2);
                    field.project_real();
                    t = if last { t_out } else { t + hh };
                    run.steps += 1;
                    progress(t);
                    let size = field.max_coefficient();
                    if !(size.is_finite() && size <= 1e12 * scale0) {
                        run.stopped = Some(KdvError::BlowUp);
                        return Ok(run);
                    }
                    let tail = field.tail();
                    if tail > opts.max_tail {
                        run.stopped = Some(KdvError::Unresolved {
                            t,
                            tail,
                            points: field.grid().points(),
                        });
                        return Ok(run);
                    }
                    if opts.fixed_step.is_none() && err < 1.0 / 48.0 && !last {
                        h *= 2.0;
                    }
                } else {
                    run.rejected += 1;
                    if opts.fixed_step.is_some() {
                        run.stopped = Some(KdvError::BlowUp);
                        return Ok(run);
                    }
                    h = if last { hh } else { h };
                    h *= 0.5;
                    if h < 1e-14 * t_out.max(1.0) {
                        run.stopped = Some(KdvError::BlowUp);
                        return Ok(run);
                    }
                }
            }
            run.snapshots.push(Snapshot {
                t: t_out,
                field: field.clone(),
            });
        }
        Ok(run)
    }
}

/// `out = e^{h𝓛/2} y + h φ₁(h𝓛/2) 𝓝`, position by position in each block of n (the stages
/// a and b of the step).
fn half_step(
    co: &Coefficients,
    n: usize,
    y: &[Complex64],
    nl: &[Complex64],
    out: &mut [Complex64],
) {
    for (ob, (yb, nb)) in out.chunks_mut(n).zip(y.chunks(n).zip(nl.chunks(n))) {
        for (((o, y), nl), (e2, q)) in ob.iter_mut().zip(yb).zip(nb).zip(co.e2.iter().zip(&co.q)) {
            *o = e2 * y + q * nl;
        }
    }
}

/// A power of two near `0.01 / max|𝓝(y)|/|y|`, capped by the span and by the stability of the
/// explicit part for flows without a linear part.
fn initial_step(s: &mut KdvSolver, field: &PeriodicField, span: f64) -> Result<f64, KdvError> {
    let y = field.coefficients();
    let mut ny = vec![Complex64::new(0.0, 0.0); y.len()];
    s.rhs.nonlinear(y, &mut ny)?;
    let a = y.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let b = ny.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let guess = if b > 0.0 && a > 0.0 {
        0.01 * a / b
    } else {
        span
    };
    let h = guess.min(span / 4.0).max(span * 1e-9);
    Ok(2f64.powi(h.log2().floor() as i32))
}
