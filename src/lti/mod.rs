//! Continuous linear time-invariant systems in state-space form
//!
//! ```text
//!   dx/dt = A x + B u,     y = C x + D u
//! ```
//!
//! with frequency response H(jω) = C (jωI − A)⁻¹ B + D, exact discretisation for sampled
//! inputs (zero-order hold: u constant over a step; first-order hold: u linear between
//! samples), simulation from an initial state, modes (eigenvalues → natural frequency [Hz],
//! damping ratio, damped frequency [Hz]) and the steady-state (DC) gain −C A⁻¹ B + D.
//!
//! Discretisation uses the matrix exponential of an augmented matrix (Van Loan):
//!
//! ```text
//!   ZOH: exp([[A, B], [0, 0]] h)            = [[Φ, Γ], [0, I]]
//!        x[k+1] = Φ x[k] + Γ u[k]
//!   FOH: exp([[A, B, 0], [0, 0, I], [0, 0, 0]] h) = [[Φ, Γ1, Γ2], ...]
//!        x[k+1] = Φ x[k] + Γ1 u[k] + (Γ2 / h) (u[k+1] − u[k])
//! ```
//!
//! The FOH form is exact for inputs that are piecewise linear between samples, which is how a
//! measured steering angle sampled at 100 Hz is best read.
//!
//! Simulation runs in fixed-size kernels for the sizes vdyn uses (2 and 4 states with one
//! input: the single-track models; 8 states with 1 or 3 inputs: the Wk filter, the half car),
//! forming x[k+1] column by column of Φ, Γ1, Γ2 without allocating per sample, and either
//! handing each output to the caller ([`Discrete::for_each_output`], into reused vectors
//! with [`Discrete::simulate_into`]) or, for many outputs over long records, storing the
//! states and computing every output at once as one matrix product ([`Block`]). The plain
//! [`Discrete::simulate`] is the reference the tests hold them to.

pub mod drive;
pub mod track;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// A continuous state-space system.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// State matrix (n×n).
    pub a: DMatrix<f64>,
    /// Input matrix (n×m).
    pub b: DMatrix<f64>,
    /// Output matrix (p×n).
    pub c: DMatrix<f64>,
    /// Feedthrough matrix (p×m).
    pub d: DMatrix<f64>,
}

/// Hold assumed between input samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hold {
    /// Input constant over each step.
    Zero,
    /// Input linear between samples.
    First,
}

/// A discretised system: x[k+1] = Φ x[k] + Γ1 u[k] + Γ2 (u[k+1] − u[k]).
#[derive(Clone, Debug)]
pub struct Discrete {
    /// Step h [s].
    pub h: f64,
    /// Transition matrix Φ = exp(A h).
    pub phi: DMatrix<f64>,
    /// Input matrix for u[k].
    pub gamma1: DMatrix<f64>,
    /// Input matrix for the increment u[k+1] − u[k] (zero for ZOH).
    pub gamma2: DMatrix<f64>,
    /// Output matrices.
    pub c: DMatrix<f64>,
    /// Feedthrough.
    pub d: DMatrix<f64>,
}

/// One mode of a system.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Mode {
    /// Eigenvalue, real part [1/s].
    pub re: f64,
    /// Eigenvalue, imaginary part [rad/s] (≥ 0; the conjugate is implied).
    pub im: f64,
    /// Undamped natural frequency |λ|/2π [Hz].
    pub natural_frequency_hz: f64,
    /// Damping ratio −Re λ / |λ| [-] (1 for a stable real root, negative when unstable).
    pub damping_ratio: f64,
    /// Damped frequency |Im λ|/2π [Hz].
    pub damped_frequency_hz: f64,
    /// True for a complex pair.
    pub oscillatory: bool,
}

impl StateSpace {
    /// Builds a system, checking dimensions.
    pub fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> Self {
        let n = a.nrows();
        assert!(a.ncols() == n && b.nrows() == n && c.ncols() == n);
        assert!(d.nrows() == c.nrows() && d.ncols() == b.ncols());
        StateSpace { a, b, c, d }
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Frequency response H(j 2π f) (p×m complex) at frequency `f_hz`.
    pub fn freq_response(&self, f_hz: f64) -> DMatrix<Complex64> {
        let n = self.n_states();
        let w = 2.0 * std::f64::consts::PI * f_hz;
        let mut m = DMatrix::<Complex64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] = Complex64::new(-self.a[(i, j)], 0.0);
            }
            m[(i, i)] += Complex64::new(0.0, w);
        }
        let b = self.b.map(|x| Complex64::new(x, 0.0));
        let c = self.c.map(|x| Complex64::new(x, 0.0));
        let d = self.d.map(|x| Complex64::new(x, 0.0));
        let x = m.lu().solve(&b).unwrap_or_else(|| {
            DMatrix::from_element(n, self.n_inputs(), Complex64::new(f64::NAN, f64::NAN))
        });
        c * x + d
    }

    /// Frequency response of output `out` to input `inp` at each frequency [Hz].
    pub fn freq_response_siso(&self, freqs_hz: &[f64], out: usize, inp: usize) -> Vec<Complex64> {
        freqs_hz
            .iter()
            .map(|&f| self.freq_response(f)[(out, inp)])
            .collect()
    }

    /// Steady-state gain −C A⁻¹ B + D, or `None` when A is singular.
    pub fn dc_gain(&self) -> Option<DMatrix<f64>> {
        let x = self.a.clone().lu().solve(&self.b)?;
        Some(&self.d - &self.c * x)
    }

    /// Exact discretisation with step `h` and the given hold.
    pub fn discretise(&self, h: f64, hold: Hold) -> Discrete {
        let n = self.n_states();
        let m = self.n_inputs();
        match hold {
            Hold::Zero => {
                let mut big = DMatrix::zeros(n + m, n + m);
                big.view_mut((0, 0), (n, n)).copy_from(&(&self.a * h));
                big.view_mut((0, n), (n, m)).copy_from(&(&self.b * h));
                let e = expm(&big);
                Discrete {
                    h,
                    phi: e.view((0, 0), (n, n)).into_owned(),
                    gamma1: e.view((0, n), (n, m)).into_owned(),
                    gamma2: DMatrix::zeros(n, m),
                    c: self.c.clone(),
                    d: self.d.clone(),
                }
            }
            Hold::First => {
                // z = [x; u; w] with du/dt = w, dw/dt = 0 and w = Δu/h; scaled by h.
                let mut big = DMatrix::zeros(n + 2 * m, n + 2 * m);
                big.view_mut((0, 0), (n, n)).copy_from(&(&self.a * h));
                big.view_mut((0, n), (n, m)).copy_from(&(&self.b * h));
                for i in 0..m {
                    big[(n + i, n + m + i)] = h;
                }
                let e = expm(&big);
                Discrete {
                    h,
                    phi: e.view((0, 0), (n, n)).into_owned(),
                    gamma1: e.view((0, n), (n, m)).into_owned(),
                    gamma2: e.view((0, n + m), (n, m)).into_owned() / h,
                    c: self.c.clone(),
                    d: self.d.clone(),
                }
            }
        }
    }

    /// Modes, one per real root and one per complex pair, sorted by natural frequency.
    pub fn modes(&self) -> Vec<Mode> {
        modes_of(&self.a)
    }
}

/// The matrix exponential, on the stack for the augmented sizes vdyn discretises (the
/// single-track models 2 and 4 states, the IRI quarter car 4, the Wk filter 8 with one input;
/// the half car 8 states with 3 inputs), else on the heap. Same algorithm (nalgebra's Padé
/// approximant with scaling and squaring) either way; the fixed sizes only avoid its
/// temporaries' allocations, which dominate at these sizes.
///
/// A matrix with a non-finite entry or a 1-norm above [`EXPM_NORM_MAX`] gives a matrix of
/// NaN: nalgebra estimates the number of squarings from the norms of powers up to the 10th,
/// and when one overflows to infinity it asks for 2⁶⁴ − 1 of them (it never returns). Such
/// a matrix comes only from absurd parameters (a stiffness of 1e40 N/rad drawn from an
/// undetermined fit), whose discretisation means nothing.
fn expm(m: &DMatrix<f64>) -> DMatrix<f64> {
    let norm1 = (0..m.ncols())
        .map(|j| m.column(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    if !m.iter().all(|v| v.is_finite()) || norm1 > EXPM_NORM_MAX {
        return DMatrix::from_element(m.nrows(), m.ncols(), f64::NAN);
    }
    macro_rules! fixed {
        ($k:literal) => {{
            let e = nalgebra::SMatrix::<f64, $k, $k>::from_fn(|i, j| m[(i, j)]).exp();
            DMatrix::from_fn($k, $k, |i, j| e[(i, j)])
        }};
    }
    match m.nrows() {
        3 => fixed!(3),
        4 => fixed!(4),
        5 => fixed!(5),
        6 => fixed!(6),
        9 => fixed!(9),
        10 => fixed!(10),
        11 => fixed!(11),
        14 => fixed!(14),
        _ => m.clone().exp(),
    }
}

/// Largest 1-norm of a matrix [`StateSpace::discretise`] exponentiates: its 10th power stays
/// below 1e300, inside f64 (a single-track model stepped at 10 ms has a norm of order 10).
pub const EXPM_NORM_MAX: f64 = 1e30;

/// Most QR iterations of one eigenvalue decomposition. nalgebra's own default is no limit,
/// and on a matrix of absurd magnitudes (a mass of 1e308 kg) the Schur decomposition can
/// then spin for ever; a well-posed 8×8 state matrix converges in a few dozen.
pub const MAX_QR_ITERATIONS: usize = 100_000;

/// Modes of a state matrix; none when the matrix is not finite or its Schur decomposition
/// does not converge within [`MAX_QR_ITERATIONS`] (see [`try_modes_of`]).
pub fn modes_of(a: &DMatrix<f64>) -> Vec<Mode> {
    try_modes_of(a).unwrap_or_default()
}

/// Modes of a state matrix, or None when the matrix is not finite or its Schur
/// decomposition does not converge within [`MAX_QR_ITERATIONS`].
pub fn try_modes_of(a: &DMatrix<f64>) -> Option<Vec<Mode>> {
    if !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    let eig = nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, MAX_QR_ITERATIONS)?
        .complex_eigenvalues();
    let mut out: Vec<Mode> = Vec::new();
    let scale = a.norm().max(1e-300);
    for l in eig.iter() {
        if l.im < -1e-12 * scale {
            continue;
        }
        let wn = l.norm();
        let oscillatory = l.im > 1e-12 * scale;
        out.push(Mode {
            re: l.re,
            im: if oscillatory { l.im } else { 0.0 },
            natural_frequency_hz: wn / (2.0 * std::f64::consts::PI),
            damping_ratio: if wn > 0.0 { -l.re / wn } else { 0.0 },
            damped_frequency_hz: if oscillatory {
                l.im / (2.0 * std::f64::consts::PI)
            } else {
                0.0
            },
            oscillatory,
        });
    }
    out.sort_by(|x, y| x.natural_frequency_hz.total_cmp(&y.natural_frequency_hz));
    Some(out)
}

impl Discrete {
    /// Simulates from state `x0` with inputs `u[k]` (each of length m) sampled every h.
    /// Returns the outputs y[k] = C x[k] + D u[k] (k = 0..N) and the states, one row per
    /// sample. The plain reference recursion (nalgebra products, a row allocated per
    /// sample), which the tests hold the fast kernels to; the models simulate with
    /// [`Discrete::simulate_into`], [`Discrete::for_each_output`] or
    /// [`Discrete::simulate_block`].
    pub fn simulate(&self, x0: &DVector<f64>, u: &[Vec<f64>]) -> SimResult {
        let n = self.phi.nrows();
        let p = self.c.nrows();
        let m = self.gamma1.ncols();
        let nk = u.len();
        let mut x = x0.clone();
        let mut xn = DVector::zeros(n);
        let mut ys = Vec::with_capacity(nk);
        let mut xs = Vec::with_capacity(nk);
        let mut uk = DVector::zeros(m);
        let mut du = DVector::zeros(m);
        let mut y = DVector::zeros(p);
        for k in 0..nk {
            uk.copy_from_slice(&u[k]);
            y.gemv(1.0, &self.c, &x, 0.0);
            y.gemv(1.0, &self.d, &uk, 1.0);
            ys.push(y.as_slice().to_vec());
            xs.push(x.as_slice().to_vec());
            if k + 1 < nk {
                for i in 0..m {
                    du[i] = u[k + 1][i] - u[k][i];
                }
                xn.gemv(1.0, &self.phi, &x, 0.0);
                xn.gemv(1.0, &self.gamma1, &uk, 1.0);
                xn.gemv(1.0, &self.gamma2, &du, 1.0);
                std::mem::swap(&mut x, &mut xn);
            }
        }
        SimResult { y: ys, x: xs }
    }
}

/// A dense matrix stored row-major for tight loops.
#[derive(Clone, Debug)]
struct RowMajor {
    cols: usize,
    v: Vec<f64>,
}

impl RowMajor {
    fn new(m: &DMatrix<f64>) -> Self {
        let cols = m.ncols();
        let mut v = Vec::with_capacity(m.nrows() * cols);
        for i in 0..m.nrows() {
            for j in 0..cols {
                v.push(m[(i, j)]);
            }
        }
        RowMajor { cols, v }
    }
    /// Row `i` times `x`.
    #[inline]
    fn row_dot(&self, i: usize, x: &[f64]) -> f64 {
        if self.cols == 0 {
            return 0.0;
        }
        self.v[i * self.cols..(i + 1) * self.cols]
            .iter()
            .zip(x)
            .map(|(a, b)| a * b)
            .sum()
    }
}

impl Discrete {
    /// The same system with only the outputs `rows`, in that order (a caller that needs
    /// three of sixteen outputs pays for three).
    pub fn select_outputs(&self, rows: &[usize]) -> Discrete {
        Discrete {
            h: self.h,
            phi: self.phi.clone(),
            gamma1: self.gamma1.clone(),
            gamma2: self.gamma2.clone(),
            c: self.c.select_rows(rows),
            d: self.d.select_rows(rows),
        }
    }

    /// Fast simulation for long records: inputs `u` row-major (N × m), outputs row-major
    /// (N × p). Same recursion as [`Discrete::simulate`] without per-sample allocation and
    /// without storing the states.
    pub fn simulate_flat(&self, x0: &[f64], u: &[f64]) -> Vec<f64> {
        let p = self.c.nrows();
        let m = self.gamma1.ncols().max(1);
        let mut y = vec![0.0; (u.len() / m) * p];
        self.for_each_output(x0, u, |k, o, v| y[k * p + o] = v);
        y
    }

    /// Like [`Discrete::simulate_flat`] but returns one vector per output channel.
    pub fn simulate_channels(&self, x0: &[f64], u: &[f64]) -> Vec<Vec<f64>> {
        let mut out = vec![Vec::new(); self.c.nrows()];
        self.simulate_into(x0, u, &mut out);
        out
    }

    /// Like [`Discrete::simulate_channels`] into `out`, one vector per output: each is
    /// cleared and refilled, so a caller that keeps `out` between runs (an optimiser's cost
    /// function, a resampling loop) allocates nothing once the capacity is there.
    pub fn simulate_into(&self, x0: &[f64], u: &[f64], out: &mut [Vec<f64>]) {
        assert_eq!(out.len(), self.c.nrows(), "one output vector per output");
        let nk = u.len() / self.gamma1.ncols().max(1);
        for ch in out.iter_mut() {
            ch.clear();
            ch.reserve(nk);
        }
        self.for_each_output(x0, u, |_, o, v| out[o].push(v));
    }

    /// Runs the recursion from `x0` over row-major inputs `u` (N × m), handing every output
    /// (sample, channel, value) to `emit`. Fixed-size kernels for the state and input sizes
    /// vdyn uses let the compiler unroll and vectorise the inner products; other sizes take
    /// the general loop. Nothing is allocated per sample.
    pub fn for_each_output(&self, x0: &[f64], u: &[f64], emit: impl FnMut(usize, usize, f64)) {
        match (self.phi.nrows(), self.gamma1.ncols()) {
            (8, 3) => Kernel::<8, 3>::new(self).run(x0, u, emit),
            (8, 1) => Kernel::<8, 1>::new(self).run(x0, u, emit),
            (4, 1) => Kernel::<4, 1>::new(self).run(x0, u, emit),
            (2, 1) => Kernel::<2, 1>::new(self).run(x0, u, emit),
            _ => self.run_general(x0, u, emit),
        }
    }

    fn run_general(&self, x0: &[f64], u: &[f64], mut emit: impl FnMut(usize, usize, f64)) {
        let m = self.gamma1.ncols();
        let (c, d) = (RowMajor::new(&self.c), RowMajor::new(&self.d));
        self.states_general(x0, u, |k, x| {
            let uk = &u[k * m..(k + 1) * m];
            for o in 0..self.c.nrows() {
                emit(k, o, c.row_dot(o, x) + d.row_dot(o, uk));
            }
        });
    }
}

/// Preallocated storage of [`Discrete::simulate_block`]: the state and input of every
/// sample side by side (row-major, N × (n + m), written in order by the recursion) and
/// the outputs (N × p, column-major, so that output channel `o` is one contiguous
/// column). Kept between runs, it is reused whenever the sizes match.
#[derive(Clone, Debug, Default)]
pub struct Block {
    z: Vec<f64>,
    w: DMatrix<f64>,
    /// The outputs, one column per output channel.
    pub y: DMatrix<f64>,
}

impl Block {
    /// An empty block (storage comes with the first run).
    pub fn new() -> Self {
        Block::default()
    }
    /// Output channel `o` of the last run.
    pub fn ch(&self, o: usize) -> &[f64] {
        let n = self.y.nrows();
        &self.y.as_slice()[o * n..(o + 1) * n]
    }
    /// Number of samples of the last run.
    pub fn len(&self) -> usize {
        self.y.nrows()
    }
    /// True before the first run or after an empty one.
    pub fn is_empty(&self) -> bool {
        self.y.nrows() == 0
    }
}

impl Discrete {
    /// Simulation for many outputs over long records: the state recursion alone, storing
    /// each sample's state beside its input, then every output at once as one matrix
    /// product Y = [X U] [C D]ᵀ (a cache-blocked, vectorised GEMM), into `block`'s
    /// preallocated storage. The same outputs as [`Discrete::simulate_channels`] up to
    /// rounding (another order of summation).
    pub fn simulate_block(&self, x0: &[f64], u: &[f64], block: &mut Block) {
        let n = self.phi.nrows();
        let m = self.gamma1.ncols();
        let p = self.c.nrows();
        let w = n + m;
        let nk = u.len() / m.max(1);
        block.z.resize(nk * w, 0.0);
        if block.y.shape() != (nk, p) {
            block.y = DMatrix::zeros(nk, p);
        }
        if block.w.shape() != (w, p) {
            block.w = DMatrix::zeros(w, p);
        }
        block.w.view_mut((0, 0), (n, p)).tr_copy_from(&self.c);
        block.w.view_mut((n, 0), (m, p)).tr_copy_from(&self.d);
        let z = &mut block.z;
        let mut put = |k: usize, x: &[f64]| {
            let row = &mut z[k * w..(k + 1) * w];
            row[..n].copy_from_slice(x);
            row[n..].copy_from_slice(&u[k * m..(k + 1) * m]);
        };
        match (n, m) {
            (8, 3) => Kernel::<8, 3>::new(self).states(x0, u, |k, x| put(k, x)),
            (4, 1) => Kernel::<4, 1>::new(self).states(x0, u, |k, x| put(k, x)),
            (2, 1) => Kernel::<2, 1>::new(self).states(x0, u, |k, x| put(k, x)),
            _ => self.states_general(x0, u, put),
        }
        // Y (nk × p, column-major) = Z (nk × w, row-major) · W (w × p, column-major), by
        // matrixmultiply's GEMM (runtime-selected SIMD kernels), which takes any strides.
        // (nalgebra's gemm on a row-major view of Z mis-indexes in its small-size path.)
        let (zs, ws, ys) = (
            block.z.as_slice(),
            block.w.as_slice(),
            block.y.as_mut_slice(),
        );
        assert!(zs.len() == nk * w && ws.len() == w * p && ys.len() == nk * p);
        // SAFETY: the three slices hold exactly the nk × w, w × p and nk × p elements the
        // strides address (checked above); the output does not alias the inputs.
        unsafe {
            matrixmultiply::dgemm(
                nk,
                w,
                p,
                1.0,
                zs.as_ptr(),
                w as isize,
                1,
                ws.as_ptr(),
                1,
                w as isize,
                0.0,
                ys.as_mut_ptr(),
                1,
                nk as isize,
            );
        }
    }

    fn states_general(&self, x0: &[f64], u: &[f64], mut put: impl FnMut(usize, &[f64])) {
        let n = self.phi.nrows();
        let m = self.gamma1.ncols();
        let nk = u.len() / m.max(1);
        let (phi, g1, g2) = (
            RowMajor::new(&self.phi),
            RowMajor::new(&self.gamma1),
            RowMajor::new(&self.gamma2),
        );
        let mut x = x0.to_vec();
        let mut xn = vec![0.0; n];
        let mut du = vec![0.0; m];
        for k in 0..nk {
            put(k, &x);
            if k + 1 < nk {
                let uk = &u[k * m..(k + 1) * m];
                for i in 0..m {
                    du[i] = u[(k + 1) * m + i] - uk[i];
                }
                for (i, v) in xn.iter_mut().enumerate() {
                    *v = phi.row_dot(i, &x) + g1.row_dot(i, uk) + g2.row_dot(i, &du);
                }
                std::mem::swap(&mut x, &mut xn);
            }
        }
    }
}

/// The discretised recursion with fixed state and input sizes. The state update is formed
/// column by column, x⁺ = Σ_j Φ[:, j] x_j + Σ_i Γ1[:, i] u_i + Σ_i Γ2[:, i] Δu_i, so that
/// each term is one fixed-length vector operation the compiler vectorises, rather than N
/// serial dot products.
struct Kernel<const N: usize, const M: usize> {
    /// Columns of Φ, Γ1 and Γ2.
    phi: [[f64; N]; N],
    g1: [[f64; N]; M],
    g2: [[f64; N]; M],
    /// Rows of C and D.
    c: Vec<[f64; N]>,
    d: Vec<[f64; M]>,
}

fn fixed_rows<const K: usize>(m: &DMatrix<f64>) -> Vec<[f64; K]> {
    (0..m.nrows())
        .map(|i| std::array::from_fn(|j| m[(i, j)]))
        .collect()
}

fn fixed_cols<const R: usize, const C: usize>(m: &DMatrix<f64>) -> [[f64; R]; C] {
    std::array::from_fn(|j| std::array::from_fn(|i| m[(i, j)]))
}

fn dot<const K: usize>(a: &[f64; K], b: &[f64; K]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl<const N: usize, const M: usize> Kernel<N, M> {
    fn new(d: &Discrete) -> Self {
        Kernel {
            phi: fixed_cols(&d.phi),
            g1: fixed_cols(&d.gamma1),
            g2: fixed_cols(&d.gamma2),
            c: fixed_rows(&d.c),
            d: fixed_rows(&d.d),
        }
    }

    /// One step: the state after `x` with input `uk` and increment `du`.
    #[inline(always)]
    fn step(&self, x: &[f64; N], uk: &[f64; M], du: &[f64; M]) -> [f64; N] {
        let mut xn = [0.0; N];
        for (col, xj) in self.phi.iter().zip(x) {
            for (o, a) in xn.iter_mut().zip(col) {
                *o += a * xj;
            }
        }
        for ((c1, c2), (ui, di)) in self.g1.iter().zip(&self.g2).zip(uk.iter().zip(du)) {
            for ((o, a), b) in xn.iter_mut().zip(c1).zip(c2) {
                *o += a * ui + b * di;
            }
        }
        xn
    }

    /// Runs the state recursion over row-major inputs, handing every state to `put`.
    fn states(&self, x0: &[f64], u: &[f64], mut put: impl FnMut(usize, &[f64; N])) {
        let nk = u.len() / M;
        let mut x: [f64; N] = std::array::from_fn(|i| x0[i]);
        for k in 0..nk {
            put(k, &x);
            if k + 1 < nk {
                let uk: [f64; M] = std::array::from_fn(|i| u[k * M + i]);
                let du: [f64; M] = std::array::from_fn(|i| u[(k + 1) * M + i] - uk[i]);
                x = self.step(&x, &uk, &du);
            }
        }
    }

    /// Runs the recursion over row-major inputs, handing every output (sample, channel,
    /// value) to `emit`.
    fn run(&self, x0: &[f64], u: &[f64], mut emit: impl FnMut(usize, usize, f64)) {
        self.states(x0, u, |k, x| {
            let uk: [f64; M] = std::array::from_fn(|i| u[k * M + i]);
            for (o, (cr, dr)) in self.c.iter().zip(&self.d).enumerate() {
                emit(k, o, dot(cr, x) + dot(dr, &uk));
            }
        });
    }
}

/// Outputs and states of a simulation, one row per sample.
#[derive(Clone, Debug)]
pub struct SimResult {
    /// Outputs y[k].
    pub y: Vec<Vec<f64>>,
    /// States x[k].
    pub x: Vec<Vec<f64>>,
}

impl SimResult {
    /// Output channel `i` as a vector over time.
    pub fn output(&self, i: usize) -> Vec<f64> {
        self.y.iter().map(|r| r[i]).collect()
    }
    /// State `i` as a vector over time.
    pub fn state(&self, i: usize) -> Vec<f64> {
        self.x.iter().map(|r| r[i]).collect()
    }
}

/// Integrates dx/dt = f(t, x) with classical fourth-order Runge-Kutta, fixed step `h`,
/// returning the state at each multiple of `h` up to `n_steps`. Used in tests as the
/// independent reference for the exact discretisation, and by the nonlinear models.
pub fn rk4<F: FnMut(f64, &[f64]) -> Vec<f64>>(
    mut f: F,
    x0: &[f64],
    h: f64,
    n_steps: usize,
) -> Vec<Vec<f64>> {
    let mut x = x0.to_vec();
    let mut out = vec![x.clone()];
    let add = |x: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        x.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    for i in 0..n_steps {
        let t = i as f64 * h;
        let k1 = f(t, &x);
        let k2 = f(t + h / 2.0, &add(&x, &k1, h / 2.0));
        let k3 = f(t + h / 2.0, &add(&x, &k2, h / 2.0));
        let k4 = f(t + h, &add(&x, &k3, h));
        for j in 0..x.len() {
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        out.push(x.clone());
    }
    out
}
