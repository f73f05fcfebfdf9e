//! The exponential time-differencing Runge–Kutta scheme ETDRK4 of Cox and Matthews with the
//! φ-functions evaluated by contour integrals (Kassam and Trefethen, SIAM J. Sci. Comput. 26,
//! 2005), for `y_t = 𝓛y + 𝓝(y)` with 𝓛 diagonal in Fourier space; step-size control by step
//! doubling with local extrapolation.

use super::field::PeriodicField;
use super::flow::{Flow, Rhs};
use super::kernels;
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
    /// (the cancellation of the closed forms near z = 0 never occurs on the circle); the
    /// factors of 𝓝, q, f₁, f₂ and f₃, times `factor` at each position if given (the part of 𝓝
    /// that is a multiplier per position, applied here once instead of at each evaluation).
    fn new(linear: &[Complex64], h: f64, factor: Option<&[Complex64]>) -> Self {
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
        for (p, &l) in linear.iter().enumerate() {
            let g = factor.map_or(Complex64::new(1.0, 0.0), |f| f[p]);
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
            c.q.push(q * s * g);
            c.f1.push(f1 * s * g);
            c.f2.push(2.0 * (f2 * s) * g);
            c.f3.push(f3 * s * g);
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
///
/// For a real field and a flow that keeps it real ([`Flow::keeps_real`]) the solver is real
/// ([`KdvSolver::is_real`]): for the flows of (vt) it steps the coefficients of a + ib for
/// the pairs (a, b) of neighbouring entries of each row, with about half the FFTs of a complex
/// field; for the commutator and nonlocal flows [`KdvSolver::run`] makes the coefficients
/// those of a real field after each step.
#[derive(Debug, Clone)]
pub struct KdvSolver {
    rhs: Rhs,
    cache: HashMap<u64, Coefficients>,
    flow: Flow,
    real: bool,
    /// d²n, the length of the coefficients of a field.
    full: usize,
    /// The coefficients of [`KdvSolver::step`] in the solver's layout.
    inner: Vec<Complex64>,
    // work arrays
    nv: Vec<Complex64>,
    na: Vec<Complex64>,
    nb: Vec<Complex64>,
    nc: Vec<Complex64>,
    /// e₂y, ey, e₂a and a stage a, b or c.
    t: Vec<Complex64>,
    u: Vec<Complex64>,
    ea: Vec<Complex64>,
    stage: Vec<Complex64>,
}

impl KdvSolver {
    /// A solver for `flow` on fields shaped like `like` (grid, dimension and kind), real when
    /// `like` is real and the flow keeps real fields real.
    pub fn new(like: &PeriodicField, flow: &Flow) -> Result<Self, KdvError> {
        let real = like.is_real() && flow.keeps_real();
        let rhs = Rhs::new(like.grid(), like.dim(), like.kind(), flow, real)?;
        let full = like.coefficients().len();
        let size = rhs.blocks * like.grid().points();
        let z = vec![Complex64::new(0.0, 0.0); size];
        Ok(KdvSolver {
            rhs,
            cache: HashMap::new(),
            flow: flow.clone(),
            real,
            full,
            inner: z.clone(),
            nv: z.clone(),
            na: z.clone(),
            nb: z.clone(),
            nc: z.clone(),
            t: z.clone(),
            u: z.clone(),
            ea: z.clone(),
            stage: z,
        })
    }

    /// Compute and cache the coefficients of h if they are not cached.
    fn prepare(&mut self, h: f64) {
        if !self.cache.contains_key(&h.to_bits()) {
            if self.cache.len() > 64 {
                self.cache.clear();
            }
            let co = Coefficients::new(&self.rhs.linear, h, self.rhs.stage_factor());
            self.cache.insert(h.to_bits(), co);
        }
    }

    /// Whether the solver is real: it takes the fields it steps as real ones.
    pub fn is_real(&self) -> bool {
        self.real
    }

    /// One ETDRK4 step of size h, in place on the coefficients `y` (d²n, the layout of
    /// [`PeriodicField`]). A real solver takes them as those of a real field (the result is
    /// exactly one: ĉ_{−m} = conj ĉ_m).
    pub fn step(&mut self, y: &mut [Complex64], h: f64) -> Result<(), KdvError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(KdvError::Step(h));
        }
        if y.len() != self.full {
            return Err(KdvError::Length {
                expected: self.full,
                got: y.len(),
            });
        }
        let mut inner = std::mem::take(&mut self.inner);
        self.rhs.gather(y, &mut inner);
        let done = self.step_inner(&mut inner, h);
        self.rhs.scatter(&inner, y);
        self.inner = inner;
        done
    }

    /// One step (Cox–Matthews ETDRK4: three stages a, b, c and the combination) on
    /// coefficients in the solver's layout (blocks of n coefficients).
    fn step_inner(&mut self, y: &mut [Complex64], h: f64) -> Result<(), KdvError> {
        let n = self.rhs.linear.len();
        self.prepare(h);
        let co = &self.cache[&h.to_bits()];
        // a flow whose 𝓝 reads y alone gets the stages a, b, c written into its input
        let direct = self.rhs.has_direct_input();
        let (nv, na, nb, nc) = (&mut self.nv, &mut self.na, &mut self.nb, &mut self.nc);
        let (t, u, ea, stage) = (&mut self.t, &mut self.u, &mut self.ea, &mut self.stage);
        self.rhs.nonlinear_unscaled(y, nv)?;
        // t = e₂y (stages a and b), u = ey (the combination); all per block of n
        for ((yb, tb), ub) in y.chunks(n).zip(t.chunks_mut(n)).zip(u.chunks_mut(n)) {
            kernels::start(&co.e2, &co.e, yb, tb, ub);
        }
        // a = t + q𝓝(y), and e₂a for the stage c
        let dest: &mut [Complex64] = if direct { self.rhs.input() } else { stage };
        for (((tb, nvb), db), eab) in t
            .chunks(n)
            .zip(nv.chunks(n))
            .zip(dest.chunks_mut(n))
            .zip(ea.chunks_mut(n))
        {
            kernels::stage_a(tb, &co.q, nvb, &co.e2, db, eab);
        }
        if direct {
            self.rhs.nonlinear_from_input(na);
        } else {
            self.rhs.nonlinear_unscaled(stage, na)?;
        }
        // b = t + q𝓝(a)
        let dest: &mut [Complex64] = if direct { self.rhs.input() } else { stage };
        for ((tb, nab), db) in t.chunks(n).zip(na.chunks(n)).zip(dest.chunks_mut(n)) {
            kernels::stage_b(tb, &co.q, nab, db);
        }
        if direct {
            self.rhs.nonlinear_from_input(nb);
        } else {
            self.rhs.nonlinear_unscaled(stage, nb)?;
        }
        // c = e₂a + q(2𝓝(b) − 𝓝(y))
        let dest: &mut [Complex64] = if direct { self.rhs.input() } else { stage };
        for (((eab, nbb), nvb), db) in ea
            .chunks(n)
            .zip(nb.chunks(n))
            .zip(nv.chunks(n))
            .zip(dest.chunks_mut(n))
        {
            kernels::stage_c(eab, &co.q, nbb, nvb, db);
        }
        if direct {
            self.rhs.nonlinear_from_input(nc);
        } else {
            self.rhs.nonlinear_unscaled(stage, nc)?;
        }
        let last = kernels::Last {
            f1: &co.f1,
            f2: &co.f2,
            f3: &co.f3,
        };
        let mut finite = true;
        for (((((yb, ub), nvb), nab), nbb), ncb) in y
            .chunks_mut(n)
            .zip(u.chunks(n))
            .zip(nv.chunks(n))
            .zip(na.chunks(n))
            .zip(nb.chunks(n))
            .zip(nc.chunks(n))
        {
            finite &= kernels::last_stage(&last, ub, nvb, nab, nbb, ncb, yb);
        }
        if finite {
            Ok(())
        } else {
            Err(KdvError::BlowUp)
        }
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
        if initial.coefficients().len() != self.full {
            return Err(KdvError::Length {
                expected: self.full,
                got: initial.coefficients().len(),
            });
        }
        if self.real && !initial.is_real() {
            return Err(KdvError::ComplexField);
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
        // a real field stays real under a flow that keeps real fields real
        field.set_real(initial.is_real() && self.flow.keeps_real());
        let scale0 = initial.max_coefficient().max(f64::MIN_POSITIVE);
        let mut run = KdvRun {
            flow: self.flow.clone(),
            snapshots: vec![Snapshot {
                t: 0.0,
                field: field.clone(),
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
        // the current coefficients and two work arrays, in the solver's layout
        let mut cur = self.inner.clone();
        self.rhs.gather(field.coefficients(), &mut cur);
        let mut y2 = cur.clone();
        let mut y1 = cur.clone();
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
                    y2.copy_from_slice(&cur);
                    self.step_inner(&mut y2, hh).map(|_| 0.0)
                } else {
                    // step doubling: one step of hh against two of hh/2
                    y1.copy_from_slice(&cur);
                    y2.copy_from_slice(&cur);
                    self.step_inner(&mut y1, hh)
                        .and_then(|_| self.step_inner(&mut y2, 0.5 * hh))
                        .and_then(|_| self.step_inner(&mut y2, 0.5 * hh))
                        .map(|_| {
                            // the norms of the field's own coefficients, in any layout
                            let scale = self.rhs.max_coefficient(&y2, None);
                            let diff = self.rhs.max_coefficient(&y1, Some(&y2));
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
                    self.rhs.scatter(&y2, field.coefficients_mut());
                    field.project_real();
                    self.rhs.gather(field.coefficients(), &mut cur);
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

/// A power of two near `0.01 / max|𝓝(y)|/|y|`, capped by the span and by the stability of the
/// explicit part for flows without a linear part.
fn initial_step(s: &mut KdvSolver, field: &PeriodicField, span: f64) -> Result<f64, KdvError> {
    let mut y = s.inner.clone();
    s.rhs.gather(field.coefficients(), &mut y);
    let mut ny = vec![Complex64::new(0.0, 0.0); y.len()];
    s.rhs.nonlinear(&y, &mut ny)?;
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
