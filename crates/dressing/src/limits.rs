//! The limits of the library, in one place: the sizes, step counts and windows beyond which
//! a computation is refused up front (with the limit and the reason in the error) instead of
//! running for hours, exhausting memory or returning numbers that rounding has emptied of
//! meaning. README.md lists them for users.

/// The largest problem text read ([`crate::problem::from_toml`]): 16 MiB. Parsing TOML takes
/// about fifty times the text in memory, so the limit keeps a problem file under a gigabyte
/// of memory; the largest files the tool writes itself (a Darboux table of 1024 samples of an 8×8
/// complex potential) are a few MB.
pub const MAX_PROBLEM_BYTES: usize = 16 << 20;

/// The largest dimension d of a chain (fbtop) or a top (Bog2) (for a period-N chain (fbx),
/// N·d, the dimension of its block chain): 32. A right-hand side costs O(d³) (matrix
/// products and the Sylvester solve of (fbtop)) and the invariants O(d⁴) (the traces
/// tr Mᵏ, k ≤ d), so that a run of a few thousand steps takes seconds at d = 32 and minutes
/// at d = 100; and tr Pᵈ of entries of size one reaches the overflow threshold of double
/// precision near d = 200.
pub const MAX_SYSTEM_DIM: usize = 32;

/// The largest dimension d of a potential whose band structure or discrete levels are
/// computed ([`crate::spectral::spectrum::spectrum`], [`crate::spectral::discrete::levels`],
/// the Darboux transformation): 8. The Hill and Galerkin matrices have d times as many rows
/// as a scalar problem and the certified θ-sweep of a coupled potential needs hundreds of
/// their eigen-decompositions: about 3 s at d = 8 and 20 s at d = 12 on the shipped kind of
/// potential.
pub const MAX_POTENTIAL_DIM: usize = 8;

/// The shortest period of a potential: 1e-6. The spectral methods work with the multipliers
/// `e^{±iT√(λ − U)}` and the Hill levels `(2πk/T)²`: below this the multipliers of a band
/// and of a gap of a potential of size one differ from each other by less than the error of
/// the monodromy, and the level spacing overflows long before T = 1e-150.
pub const MIN_PERIOD: f64 = 1e-6;

/// The longest period of a potential: 1e6 (the Hill matrices of a window grow with T√λ, so
/// even a narrow window needs more rows than [`crate::spectral::hill::MAX_MATRIX`] beyond
/// it).
pub const MAX_PERIOD: f64 = 1e6;

/// The default largest number of steps of a run ([`crate::trajectory::RunSpec::max_steps`])
/// of a system of dimension `d` (for a period-N chain N·d): 8·10⁶/d³, between 10⁴ and 10⁶,
/// a few seconds of work for every dimension (measured: a 2×2 chain about 130,000 DOP853
/// steps per second, a 3-D top 125,000, a 32-D top 1,300, invariants included). A run that
/// needs more says so and names the setting that raises it.
pub fn default_max_steps(d: usize) -> usize {
    let d = d.max(1) as f64;
    (8e6 / (d * d * d)).clamp(1e4, 1e6) as usize
}

/// The most memory the dense output of a continuation past poles
/// ([`crate::trajectory::run_past_poles`]) may take: 256 MiB (the dense output of every
/// step is kept to sample the output points; a stiff state would otherwise take memory
/// without bound).
pub const MAX_DENSE_BYTES: usize = 256 << 20;

/// The largest grid of the KdV solver ([`crate::kdv`]): points per period and entry.
pub const MAX_KDV_POINTS: usize = 1 << 16;

/// The largest dimension d of the KdV solver's d×d fields ([`crate::kdv`]).
pub const MAX_KDV_DIM: usize = 8;

/// The highest local flow t_k of (vt) the KdV solver generates ([`crate::kdv::symbolic`]):
/// the words of the recursion grow like Catalan numbers in k.
pub const MAX_KDV_FLOW: usize = 4;
