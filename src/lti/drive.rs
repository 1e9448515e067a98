//! Simulation drivers for linear systems whose matrices depend on a scheduling variable (the
//! single-track model on its forward speed): constant speed by one exact discretisation with
//! a first-order hold (the input is read as piecewise linear between samples), or the
//! measured speed sample by sample (the system re-discretised at each sample's speed). The
//! state starts at zero (straight running at rest in the model's deviation variables).

use super::{Hold, StateSpace};
use nalgebra::DVector;

/// Speed of the simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum Speed {
    /// Constant [m/s].
    Constant(f64),
    /// The measured speed per sample [m/s].
    Varying(Vec<f64>),
}

/// Simulated outputs (one vector per output) of the single-input family `system(u)` driven by
/// `input` sampled every `dt` at speed `speed`.
pub fn simulate_scheduled(
    system: impl Fn(f64) -> StateSpace,
    input: &[f64],
    dt: f64,
    speed: &Speed,
) -> Vec<Vec<f64>> {
    let n = input.len();
    match speed {
        Speed::Constant(u) => {
            let sys = system(*u);
            let d = sys.discretise(dt, Hold::First);
            d.simulate_channels(&vec![0.0; sys.n_states()], input)
        }
        Speed::Varying(us) => {
            let nx = system(10.0).n_states();
            let no = system(10.0).n_outputs();
            let mut x = DVector::zeros(nx);
            let mut y: Vec<Vec<f64>> = vec![Vec::with_capacity(n); no];
            for k in 0..n {
                let d = system(us[k].max(0.5)).discretise(dt, Hold::First);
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
    }
}
