//! Simulation drivers for linear systems whose matrices depend on a scheduling variable (the
//! single-track model on its forward speed): constant speed by one exact discretisation with
//! a first-order hold (the input is read as piecewise linear between samples), or the
//! measured speed sample by sample. The state starts at zero (straight running at rest in
//! the model's deviation variables).
//!
//! **Measured speed.** Step k runs the system discretised at the speed of sample k. A
//! measured vx carries sensor noise, so nearly every sample has a speed of its own, and one
//! matrix exponential per sample (tens of thousands per record, hundreds of draws per
//! interval) is what the scheduled simulation cost. Instead each sample's speed is rounded to
//! a logarithmic grid of ratio 1 + [`SPEED_GRID_RATIO`] and the system is discretised once per
//! grid speed reached (a few hundred over a lane change's speed range):
//!
//! ```text
//!   u_g = exp(ε · round(ln(u_k) / ε)),   ε = ln(1 + SPEED_GRID_RATIO),   |u_g/u_k − 1| ≤ ε/2
//! ```
//!
//! The single-track matrices depend on u through 1/u and u (entries of the form c/u, c·u
//! and constants), so each entry of A, B, C, D moves by at most ε/2 relative (to first
//! order), and a stable system's output by the same order relative to its size: ε/2 = 5e-5
//! for the default ratio, against speed noise of about 0.1% per sample. tests/sim.rs holds
//! the grid to the exact per-sample discretisation ([`simulate_per_sample`]) within 2e-4 of
//! each output's peak (four times the bound, for the sensitivity of the outputs to the
//! entries). Speeds below 0.5 m/s are raised to 0.5 m/s (the model divides by u).

use super::{Discrete, Hold, StateSpace};
use nalgebra::DVector;
use std::collections::HashMap;

/// Relative step of the speed grid of a scheduled simulation [-].
pub const SPEED_GRID_RATIO: f64 = 1e-4;

/// Lowest speed a scheduled simulation discretises at [m/s].
pub const SPEED_FLOOR: f64 = 0.5;

/// Speed of the simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum Speed {
    /// Constant [m/s].
    Constant(f64),
    /// The measured speed per sample [m/s].
    Varying(Vec<f64>),
}

/// Simulated outputs (one vector per output) of the single-input family `system(u)` driven by
/// `input` sampled every `dt` at speed `speed` (a varying speed on the grid of the module
/// doc).
pub fn simulate_scheduled(
    system: impl Fn(f64) -> StateSpace,
    input: &[f64],
    dt: f64,
    speed: &Speed,
) -> Vec<Vec<f64>> {
    match speed {
        Speed::Constant(u) => {
            let sys = system(*u);
            let d = sys.discretise(dt, Hold::First);
            d.simulate_channels(&vec![0.0; sys.n_states()], input)
        }
        Speed::Varying(us) => {
            let eps = SPEED_GRID_RATIO.ln_1p();
            let keys: Vec<i64> = us
                .iter()
                .map(|u| (u.max(SPEED_FLOOR).ln() / eps).round() as i64)
                .collect();
            let mut grid: HashMap<i64, Discrete> = HashMap::new();
            for &key in &keys {
                grid.entry(key).or_insert_with(|| {
                    system((key as f64 * eps).exp()).discretise(dt, Hold::First)
                });
            }
            run_varying(&system, input, |k| &grid[&keys[k]])
        }
    }
}

/// The reference of the grid: the system discretised at every sample's own speed (one
/// matrix exponential per sample; for tests and short records).
pub fn simulate_per_sample(
    system: impl Fn(f64) -> StateSpace,
    input: &[f64],
    dt: f64,
    speeds: &[f64],
) -> Vec<Vec<f64>> {
    let steps: Vec<Discrete> = speeds
        .iter()
        .map(|u| system(u.max(SPEED_FLOOR)).discretise(dt, Hold::First))
        .collect();
    run_varying(&system, input, |k| &steps[k])
}

/// The recursion x[k+1] = Φ_k x[k] + Γ1_k u[k] + Γ2_k (u[k+1] − u[k]), y[k] = C_k x[k] +
/// D_k u[k], with the discretisation of step k from `at(k)`.
fn run_varying<'a>(
    system: &impl Fn(f64) -> StateSpace,
    input: &[f64],
    at: impl Fn(usize) -> &'a Discrete,
) -> Vec<Vec<f64>> {
    let n = input.len();
    let probe = system(10.0);
    let mut x = DVector::zeros(probe.n_states());
    let mut y: Vec<Vec<f64>> = vec![Vec::with_capacity(n); probe.n_outputs()];
    for k in 0..n {
        let d = at(k);
        let yk = &d.c * &x + &d.d * input[k];
        for (o, ch) in y.iter_mut().enumerate() {
            ch.push(yk[o]);
        }
        if k + 1 < n {
            x = &d.phi * &x + &d.gamma1 * input[k] + &d.gamma2 * (input[k + 1] - input[k]);
        }
    }
    y
}
