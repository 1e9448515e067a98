//! Damper optimisation (beyond the exercise): the front and rear damping that minimise the
//! ISO 2631-1 Wk-weighted RMS body acceleration on a measured road, subject to a dynamic
//! tyre-load limit, posed as an argmin problem (Nelder-Mead in log-damping, a quadratic
//! penalty on the constraint) over the half-car forward model.

use crate::error::{Error, Result};
use crate::model::halfcar::drive::road_ride;
use crate::model::halfcar::{out, HalfCar};
use crate::signal::{self, iso2631};
use nalgebra::DVector;
use serde::Serialize;

/// Comfort and road-holding of one damper setting on a road.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DamperPoint {
    /// Front damping [N s/m].
    pub damper_front: f64,
    /// Rear damping [N s/m].
    pub damper_rear: f64,
    /// Wk-weighted RMS body acceleration [m/s²].
    pub comfort_aw: f64,
    /// Dynamic tyre-load RMS over static load, front.
    pub tyre_load_front: f64,
    /// Rear.
    pub tyre_load_rear: f64,
}

/// Evaluates a damper setting on a track.
pub fn damper_point(
    car: &HalfCar,
    d: (f64, f64),
    x: &[f64],
    z: &[f64],
    speed: f64,
    length: f64,
    dt: f64,
) -> Result<DamperPoint> {
    let mut c = car.clone();
    c.p.damper_front = d.0;
    c.p.damper_rear = d.1;
    let tr = road_ride(&c, x, z, speed, length, dt, "road")?;
    let st = c.statics();
    let rms_dyn = |o: usize, s: f64| {
        let v: Vec<f64> = tr.ch(o).iter().map(|f| f - s).collect();
        signal::stats(&v).rms / s
    };
    Ok(DamperPoint {
        damper_front: d.0,
        damper_rear: d.1,
        comfort_aw: iso2631::weighted_rms(tr.ch(out::ACC_CG), dt),
        tyre_load_front: rms_dyn(out::FT1, st.tyre_preload_front),
        tyre_load_rear: rms_dyn(out::FT2, st.tyre_preload_rear),
    })
}

/// Result of the damper optimisation.
#[derive(Clone, Debug, Serialize)]
pub struct DamperOptimum {
    /// The optimum.
    pub best: DamperPoint,
    /// The setting of halfcar.toml, for comparison.
    pub baseline: DamperPoint,
    /// Trade-off curve: both dampers scaled by 0.25-4 × the baseline.
    pub tradeoff: Vec<DamperPoint>,
    /// Cost evaluations.
    pub evaluations: u64,
    /// Tyre-load limit (dynamic RMS / static load).
    pub limit: f64,
}

struct DamperCost<'a> {
    car: &'a HalfCar,
    x: &'a [f64],
    z: &'a [f64],
    speed: f64,
    length: f64,
    dt: f64,
    limit: f64,
}

impl argmin::core::CostFunction for DamperCost<'_> {
    type Param = DVector<f64>;
    type Output = f64;
    fn cost(&self, th: &DVector<f64>) -> std::result::Result<f64, argmin::core::Error> {
        let d = (th[0].exp(), th[1].exp());
        let p = damper_point(
            self.car,
            d,
            self.x,
            self.z,
            self.speed,
            self.length,
            self.dt,
        )
        .map_err(|e| argmin::core::Error::msg(e.to_string()))?;
        let viol = (p.tyre_load_front - self.limit).max(0.0).powi(2)
            + (p.tyre_load_rear - self.limit).max(0.0).powi(2);
        Ok(p.comfort_aw + 1e3 * viol)
    }
}

/// Front/rear damping minimising the Wk-weighted body acceleration on a track, subject to
/// dynamic tyre-load RMS ≤ `limit` × static load (a quadratic penalty), by argmin's
/// Nelder-Mead in log-damping; plus the trade-off curve of scaled baseline dampers.
pub fn optimise_dampers(
    car: &HalfCar,
    x: &[f64],
    z: &[f64],
    speed: f64,
    length: f64,
    dt: f64,
    limit: f64,
) -> Result<DamperOptimum> {
    use argmin::core::{Executor, State};
    use argmin::solver::neldermead::NelderMead;
    let (c1, c2) = (car.p.damper_front, car.p.damper_rear);
    let cost = DamperCost {
        car,
        x,
        z,
        speed,
        length,
        dt,
        limit,
    };
    let simplex = vec![
        DVector::from_vec(vec![c1.ln(), c2.ln()]),
        DVector::from_vec(vec![(c1 * 1.5).ln(), c2.ln()]),
        DVector::from_vec(vec![c1.ln(), (c2 * 1.5).ln()]),
    ];
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-4)
        .map_err(|e| Error::Internal(format!("argmin: {e}")))?;
    let res = Executor::new(cost, solver)
        .configure(|s| s.max_iters(80))
        .run()
        .map_err(|e| Error::Internal(format!("damper optimisation: {e}")))?;
    let th = res
        .state()
        .get_best_param()
        .cloned()
        .unwrap_or_else(|| DVector::from_vec(vec![c1.ln(), c2.ln()]));
    let evaluations = res.state().get_iter();
    let best = damper_point(car, (th[0].exp(), th[1].exp()), x, z, speed, length, dt)?;
    let baseline = damper_point(car, (c1, c2), x, z, speed, length, dt)?;
    let tradeoff = [0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0]
        .iter()
        .map(|s| damper_point(car, (c1 * s, c2 * s), x, z, speed, length, dt))
        .collect::<Result<Vec<_>>>()?;
    Ok(DamperOptimum {
        best,
        baseline,
        tradeoff,
        evaluations,
        limit,
    })
}
