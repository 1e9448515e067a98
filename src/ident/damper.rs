//! Damper optimisation (beyond the exercise): the front and rear damping that minimise the
//! ISO 2631-1 Wk-weighted RMS body acceleration on a measured road, subject to a dynamic
//! tyre-load limit, posed as an argmin problem (Nelder-Mead in log-damping, a quadratic
//! penalty on the constraint) over the half-car forward model.

use crate::error::{Error, Result};
use crate::lti::Hold;
use crate::model::halfcar::drive::{equilibrium, road_inputs, Track};
use crate::model::halfcar::{out, HalfCar};
use crate::signal::iso2631;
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

/// One ride of the damper search: the road under both wheels interpolated once (as
/// [`road_ride`](crate::model::halfcar::drive::road_ride) does it), the Wk filter discretised once, and the body-acceleration buffer
/// kept between evaluations, so that an evaluation allocates nothing per sample. Only the
/// three outputs the cost needs (body acceleration and both tyre forces) are computed.
pub struct DamperRide {
    /// Road heights front/rear and the gravity input, row-major (N × 3).
    u: Vec<f64>,
    /// Road heights under the wheels at t = 0 (the car starts in equilibrium on them).
    start: [f64; 2],
    dt: f64,
    wk: crate::lti::Discrete,
    acc: std::cell::RefCell<Vec<f64>>,
}

impl DamperRide {
    /// The ride over `track`; the same checks as
    /// [`road_ride`](crate::model::halfcar::drive::road_ride).
    pub fn new(car: &HalfCar, track: &Track) -> Result<Self> {
        let road = road_inputs(car, track, "road")?;
        let u: Vec<f64> = road[0]
            .iter()
            .zip(&road[1])
            .flat_map(|(a, b)| [*a, *b, 1.0])
            .collect();
        Ok(DamperRide {
            start: [road[0][0], road[1][0]],
            acc: std::cell::RefCell::new(Vec::with_capacity(road[0].len())),
            u,
            dt: track.dt,
            wk: iso2631::wk_system().discretise(track.dt, Hold::First),
        })
    }

    /// Comfort and road-holding with the front/rear damping `d` [N s/m].
    pub fn point(&self, car: &HalfCar, d: (f64, f64)) -> DamperPoint {
        let mut c = car.clone();
        c.p.damper_front = d.0;
        c.p.damper_rear = d.1;
        let st = c.statics();
        let disc = c
            .state_space()
            .discretise(self.dt, Hold::First)
            .select_outputs(&[out::ACC_CG, out::FT1, out::FT2]);
        let x0 = equilibrium(&c, self.start);
        let s = [st.tyre_preload_front, st.tyre_preload_rear];
        let mut acc = self.acc.borrow_mut();
        acc.clear();
        let mut sq = [0.0; 2];
        disc.for_each_output(x0.as_slice(), &self.u, |_, o, v| match o {
            0 => acc.push(v),
            _ => sq[o - 1] += (v - s[o - 1]) * (v - s[o - 1]),
        });
        let n = acc.len().max(1) as f64;
        let mut w2 = 0.0;
        self.wk
            .for_each_output(&[0.0; 8], &acc, |_, _, v| w2 += v * v);
        DamperPoint {
            damper_front: d.0,
            damper_rear: d.1,
            comfort_aw: (w2 / n).sqrt(),
            tyre_load_front: (sq[0] / n).sqrt() / s[0],
            tyre_load_rear: (sq[1] / n).sqrt() / s[1],
        }
    }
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
    ride: &'a DamperRide,
    limit: f64,
}

impl argmin::core::CostFunction for DamperCost<'_> {
    type Param = DVector<f64>;
    type Output = f64;
    fn cost(&self, th: &DVector<f64>) -> std::result::Result<f64, argmin::core::Error> {
        let d = (th[0].exp(), th[1].exp());
        let p = self.ride.point(self.car, d);
        let viol = (p.tyre_load_front - self.limit).max(0.0).powi(2)
            + (p.tyre_load_rear - self.limit).max(0.0).powi(2);
        Ok(p.comfort_aw + 1e3 * viol)
    }
}

/// Front/rear damping minimising the Wk-weighted body acceleration on a track, subject to
/// dynamic tyre-load RMS ≤ `limit` × static load (a quadratic penalty), by argmin's
/// Nelder-Mead in log-damping; plus the trade-off curve of scaled baseline dampers.
pub fn optimise_dampers(car: &HalfCar, track: &Track, limit: f64) -> Result<DamperOptimum> {
    use argmin::core::{Executor, State};
    use argmin::solver::neldermead::NelderMead;
    let (c1, c2) = (car.p.damper_front, car.p.damper_rear);
    let ride = DamperRide::new(car, track)?;
    let cost = DamperCost {
        car,
        ride: &ride,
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
    let best = ride.point(car, (th[0].exp(), th[1].exp()));
    let baseline = ride.point(car, (c1, c2));
    let tradeoff = [0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0]
        .iter()
        .map(|s| ride.point(car, (c1 * s, c2 * s)))
        .collect();
    Ok(DamperOptimum {
        best,
        baseline,
        tradeoff,
        evaluations,
        limit,
    })
}
