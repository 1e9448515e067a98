//! `[geometry]` of vehicle.toml (optional) and `[cases.<name>.geometry]` for one case: the
//! two-track geometry the small-signal cornering stiffness needs for its per-wheel
//! kinematics and load transfer ([`crate::ident::small_signal::TwoTrack`]).
//!
//! Keys, SI units; a case's keys take precedence over `[geometry]`'s, key by key:
//!
//! - `track_front`, `track_rear` [m] and `cg_height` [m, CG above the ground]: required (the
//!   spec sheet's numbers; the CG height of a loaded case from tilting it on the scales);
//! - the lateral load transfer, one of: `front_load_transfer_share` λ_f [-] (the front
//!   axle's share of the total m a_y h), or `roll_stiffness_front`, `roll_stiffness_rear`
//!   [N m/rad] with `roll_centre_front`, `roll_centre_rear` [m] (kinematics-and-compliance
//!   data; all of the mass taken as sprung);
//! - `ackermann` [-]: 0 parallel steering (the default), 1 full Ackermann, < 0 anti-Ackermann;
//! - `load_sensitivity` ε = (Fz/C)·∂C/∂Fz of the tyres at the static load [-] (a tyre
//!   test's load sweep). Without it the estimator takes [`DEFAULT_LOAD_SENSITIVITY`] ±
//!   [`DEFAULT_LOAD_SENSITIVITY_STD`] and adds that uncertainty to the interval as model form.

use crate::error::{Error, Result};
use crate::ident::small_signal::TwoTrack;
use crate::model::single_track::VehicleCase;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// ε of passenger-car tyres near their rated load when vehicle.toml does not give it: the
/// cornering stiffness grows like Fz^ε with ε about 0.6-1.0 (Pacejka, Tyre and Vehicle
/// Dynamics, 3rd ed., ch. 4: C_α = p_Ky1 F_z0 sin(2 atan(F_z / (p_Ky2 F_z0))) with p_Ky2 of
/// 1.5-4 gives 0.6-0.95 at the rated load).
pub const DEFAULT_LOAD_SENSITIVITY: f64 = 0.8;
/// Standard uncertainty of [`DEFAULT_LOAD_SENSITIVITY`] (the range 0.6-1.0 as ±1.3 σ).
pub const DEFAULT_LOAD_SENSITIVITY_STD: f64 = 0.15;

/// The table, each key optional (the requirements are checked on the merged table).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct GeometryTable {
    pub track_front: Option<f64>,
    pub track_rear: Option<f64>,
    pub cg_height: Option<f64>,
    pub front_load_transfer_share: Option<f64>,
    pub roll_stiffness_front: Option<f64>,
    pub roll_stiffness_rear: Option<f64>,
    pub roll_centre_front: Option<f64>,
    pub roll_centre_rear: Option<f64>,
    pub ackermann: Option<f64>,
    pub load_sensitivity: Option<f64>,
}

/// Physical range of each key: lower bound (excluded when the flag is false), upper bound.
const RANGES: [(&str, f64, bool, f64); 10] = [
    ("track_front", 0.5, true, 3.0),
    ("track_rear", 0.5, true, 3.0),
    ("cg_height", 0.1, true, 2.5),
    ("front_load_transfer_share", 0.0, true, 1.0),
    ("roll_stiffness_front", 0.0, false, 1e7),
    ("roll_stiffness_rear", 0.0, false, 1e7),
    ("roll_centre_front", -0.5, true, 2.0),
    ("roll_centre_rear", -0.5, true, 2.0),
    ("ackermann", -1.0, true, 1.0),
    ("load_sensitivity", 0.0, true, 1.5),
];

impl GeometryTable {
    fn values(&self) -> [Option<f64>; 10] {
        [
            self.track_front,
            self.track_rear,
            self.cg_height,
            self.front_load_transfer_share,
            self.roll_stiffness_front,
            self.roll_stiffness_rear,
            self.roll_centre_front,
            self.roll_centre_rear,
            self.ackermann,
            self.load_sensitivity,
        ]
    }

    /// Every given key finite and inside its physical range (`table` names it).
    pub fn validate(&self, path: &Path, table: &str) -> Result<()> {
        for ((key, lo, closed, hi), v) in RANGES.iter().zip(self.values()) {
            let Some(v) = v else { continue };
            let above = if *closed { v >= *lo } else { v > *lo };
            if !(v.is_finite() && above && v <= *hi) {
                let low = if *closed { "from" } else { "above" };
                return Err(Error::file(
                    path,
                    format!("{table}.{key} = {v} is outside its physical range ({low} {lo} to {hi})"),
                    "correct the value (SI units: m, N m/rad; shares and fractions as numbers, not percent)",
                ));
            }
        }
        Ok(())
    }

    /// `case`'s keys over `self`'s.
    fn merged(&self, case: &GeometryTable) -> GeometryTable {
        GeometryTable {
            track_front: case.track_front.or(self.track_front),
            track_rear: case.track_rear.or(self.track_rear),
            cg_height: case.cg_height.or(self.cg_height),
            front_load_transfer_share: case
                .front_load_transfer_share
                .or(self.front_load_transfer_share),
            roll_stiffness_front: case.roll_stiffness_front.or(self.roll_stiffness_front),
            roll_stiffness_rear: case.roll_stiffness_rear.or(self.roll_stiffness_rear),
            roll_centre_front: case.roll_centre_front.or(self.roll_centre_front),
            roll_centre_rear: case.roll_centre_rear.or(self.roll_centre_rear),
            ackermann: case.ackermann.or(self.ackermann),
            load_sensitivity: case.load_sensitivity.or(self.load_sensitivity),
        }
    }
}

/// The two-track geometry of case `veh` from `[geometry]` (`all`) and its
/// `[cases.<name>.geometry]` (`case`); None when neither is given. A one-line error names
/// a missing key, a load transfer given twice or not at all, a roll centre at or above the
/// CG, or roll stiffnesses too low to hold the car up.
pub fn two_track(
    path: &Path,
    veh: &VehicleCase,
    all: Option<&GeometryTable>,
    case: Option<&GeometryTable>,
) -> Result<Option<TwoTrack>> {
    if all.is_none() && case.is_none() {
        return Ok(None);
    }
    let t = all
        .copied()
        .unwrap_or_default()
        .merged(&case.copied().unwrap_or_default());
    let name = &veh.case;
    let bad = |what: String, todo: &str| Error::file(path, what, todo.to_string());
    let need = |key: &str, v: Option<f64>| {
        v.ok_or_else(|| {
            bad(
                format!("[geometry] of case '{name}' has no {key}"),
                "add it to [geometry] or [cases.<name>.geometry] (or remove the table)",
            )
        })
    };
    let track = [
        need("track_front", t.track_front)?,
        need("track_rear", t.track_rear)?,
    ];
    let h = need("cg_height", t.cg_height)?;
    let m = veh.mass();
    let roll = [
        t.roll_stiffness_front,
        t.roll_stiffness_rear,
        t.roll_centre_front,
        t.roll_centre_rear,
    ];
    let transfer = match (t.front_load_transfer_share, roll.iter().any(Option::is_some)) {
        (Some(_), true) => {
            return Err(bad(
                format!("[geometry] of case '{name}' gives the load transfer twice (front_load_transfer_share and roll stiffnesses)"),
                "keep one of them",
            ))
        }
        (Some(share), false) => TwoTrack::transfer_from_share(m, h, share, track),
        (None, false) => {
            return Err(bad(
                format!("[geometry] of case '{name}' gives no lateral load transfer"),
                "add front_load_transfer_share, or roll_stiffness_front, roll_stiffness_rear, roll_centre_front and roll_centre_rear",
            ))
        }
        (None, true) => {
            let k = [
                need("roll_stiffness_front", roll[0])?,
                need("roll_stiffness_rear", roll[1])?,
            ];
            let rc = [
                need("roll_centre_front", roll[2])?,
                need("roll_centre_rear", roll[3])?,
            ];
            if rc.iter().any(|&r| r >= h) {
                return Err(bad(
                    format!("[geometry] of case '{name}': a roll centre ({} m, {} m) at or above the CG height {h} m", rc[0], rc[1]),
                    "give roll-centre heights above the ground, below the CG",
                ));
            }
            TwoTrack::transfer_from_roll(m, [veh.a(), veh.b()], h, k, rc, track).ok_or_else(|| {
                bad(
                    format!("[geometry] of case '{name}': roll stiffnesses {} + {} N m/rad cannot hold a {m:.0} kg body with its CG {h} m high (the roll is unstable)", k[0], k[1]),
                    "check the units of roll_stiffness_front and roll_stiffness_rear (N m/rad, not N m/deg)",
                )
            })?
        }
    };
    let (load_sensitivity, load_sensitivity_std) = match t.load_sensitivity {
        Some(e) => (e, 0.0),
        None => (DEFAULT_LOAD_SENSITIVITY, DEFAULT_LOAD_SENSITIVITY_STD),
    };
    Ok(Some(TwoTrack {
        track,
        cg_height: h,
        transfer,
        ackermann: t.ackermann.unwrap_or(0.0),
        load_sensitivity,
        load_sensitivity_std,
    }))
}
