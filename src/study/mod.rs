//! The study layer: the exercise's operations on a data folder, each taking typed inputs
//! (parameters, measurements, options) and returning a typed, `Serialize` result that holds
//! every number and series a table, a figure or a sentence needs. The commands in `cli/`
//! print these results and draw their figures; `report/` renders the same results into the
//! study report. Nothing reads a number back out of JSON: the JSON of a command is the
//! serialisation of its result.
//!
//! | module | exercise items |
//! |---|---|
//! | [`ride`] | 1a-1h and the damper optimisation |
//! | [`cornering`] | 2a-2e |
//! | [`dynamics`] | 2f-2i |
//! | [`manoeuvres`] | 2j-2k |
//! | [`tyre`] | 3a-3d and the brush fit |
//! | [`inspect`] | `vdyn inspect` |
//! | [`coverage`] | the coverage study of the intervals on the proving ground |
//! | [`all`] | the whole study, for `vdyn report` |

pub mod all;
pub mod axle;
pub mod case_models;
pub mod cornering;
pub mod cornering_series;
pub mod coverage;
pub mod derived;
pub mod dynamics;
pub mod eigen;
pub mod frf;
pub mod inspect;
pub mod manoeuvres;
pub mod mounting;
pub mod relaxation;
pub mod ride;
pub mod roll_sim;
pub mod summary;
pub mod timedomain;
pub mod tyre;
pub mod verdict;
pub mod wording;
pub mod zeroing;

use crate::error::{Error, Result};
use crate::io::config::{self, VehicleFile};
use crate::io::fitfile;
use crate::io::handling::{self, FileKind, HandlingData};
use crate::model::brush::BrushParams;
use crate::model::halfcar::HalfCarParams;
use crate::model::single_track::VehicleCase;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The folders a study reads and writes.
#[derive(Clone, Debug)]
pub struct Folder {
    /// Inputs: vehicle.toml, halfcar.toml, brush.toml and the measurement files.
    pub data_dir: PathBuf,
    /// Fit files `<case>.toml`.
    pub fits_dir: PathBuf,
}

/// The measurement files of a case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Test {
    /// `steady_state_circular_<case>.mat`.
    SteadyState,
    /// `pseudo_random_<case>.mat`.
    PseudoRandom,
    /// `Jturn_<case>.mat`.
    Jturn,
    /// `lane_change_<case>.mat`.
    LaneChange,
}

impl Test {
    /// File name of the test for a case.
    pub fn file_name(self, case: &str) -> String {
        match self {
            Test::SteadyState => format!("steady_state_circular_{case}.mat"),
            Test::PseudoRandom => format!("pseudo_random_{case}.mat"),
            Test::Jturn => format!("Jturn_{case}.mat"),
            Test::LaneChange => format!("lane_change_{case}.mat"),
        }
    }
    fn kind(self) -> FileKind {
        match self {
            Test::SteadyState => FileKind::SteadyState,
            _ => FileKind::Dynamic,
        }
    }
}

impl Folder {
    /// `vehicle.toml` of the data folder.
    pub fn vehicle_path(&self) -> PathBuf {
        self.data_dir.join("vehicle.toml")
    }

    /// Reads and validates `vehicle.toml`.
    pub fn vehicle(&self) -> Result<VehicleFile> {
        VehicleFile::load(&self.vehicle_path())
    }

    /// The cases named (or every case with `all`, or when none is named and `default_all`),
    /// in the order of vehicle.toml.
    pub fn cases(&self, names: &[String], all: bool) -> Result<(VehicleFile, Vec<VehicleCase>)> {
        let vf = self.vehicle()?;
        let path = self.vehicle_path();
        let chosen: Vec<String> = if all {
            vf.case_names()
        } else if names.is_empty() {
            return Err(Error::Usage(
                "no case given — use --case <name> (repeatable) or --all".into(),
            ));
        } else {
            // Named cases keep the order of vehicle.toml; unknown ones are errors.
            for n in names {
                crate::io::names::check("--case", "case", n)?;
                vf.case(&path, n)?;
            }
            vf.case_names()
                .into_iter()
                .filter(|c| names.contains(c))
                .collect()
        };
        let cs = chosen
            .iter()
            .map(|n| vf.case(&path, n))
            .collect::<Result<Vec<_>>>()?;
        Ok((vf, cs))
    }

    /// Path of a case's measurement file.
    pub fn test_path(&self, test: Test, case: &str) -> PathBuf {
        self.data_dir.join(test.file_name(case))
    }

    /// Reads and validates a case's measurement file, corrected to the CG and the road frame
    /// by `[sensors]` of vehicle.toml ([`mounting::apply`]; unchanged without it).
    pub fn load(&self, vf: &VehicleFile, test: Test, case: &str) -> Result<HandlingData> {
        let mut d = self.load_raw(vf, test, case)?;
        mounting::apply(vf, &self.vehicle_path(), case, &mut d)?;
        Ok(d)
    }

    /// Reads and validates a case's measurement file as recorded (no mounting correction).
    pub fn load_raw(&self, vf: &VehicleFile, test: Test, case: &str) -> Result<HandlingData> {
        handling::load(&self.test_path(test, case), test.kind(), &vf.channels)
    }

    /// `halfcar.toml`.
    pub fn halfcar(&self) -> Result<HalfCarParams> {
        config::load_halfcar(&self.data_dir.join("halfcar.toml"))
    }

    /// `brush.toml`.
    pub fn brush(&self) -> Result<BrushParams> {
        config::load_brush(&self.data_dir.join("brush.toml"))
    }

    /// `mroad.mat` of the data folder.
    pub fn road_path(&self) -> PathBuf {
        self.data_dir.join("mroad.mat")
    }

    /// The fit file of a case.
    pub fn fit_path(&self, case: &str) -> PathBuf {
        fitfile::path(&self.fits_dir, case)
    }

    /// Where the data came from (see [`Provenance`]).
    pub fn provenance(&self) -> Provenance {
        Provenance::of(&self.data_dir)
    }
}

/// An input file and its SHA-256, as recorded in fit files and reports.
#[derive(Clone, Debug, Serialize)]
pub struct InputFile {
    /// File name (without the folder).
    pub name: String,
    /// SHA-256, hex.
    pub sha256: String,
}

impl InputFile {
    /// Name and hash of a file.
    pub fn of(path: &Path) -> Result<Self> {
        Ok(InputFile {
            name: path
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default(),
            sha256: fitfile::sha256(path)?,
        })
    }
    /// As a (name, hash) pair for a fit file's `[meta]`.
    pub fn pair(&self) -> (String, String) {
        (self.name.clone(), self.sha256.clone())
    }
}

/// The truth of one case of synthetic data (the keys of truth.toml a report compares with).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TruthCase {
    /// Front axle cornering stiffness at static load [N/rad].
    pub c1: f64,
    /// Rear axle cornering stiffness at static load [N/rad].
    pub c2: f64,
    /// Yaw inertia [kg m²].
    pub izz: f64,
    /// Axle lateral stiffness [N/m].
    pub k: f64,
    /// Understeer gradient [deg/g].
    pub understeer_gradient_deg_per_g: f64,
    /// Constant sensor offsets in the records, by channel (`delta_s` [rad], `ay` [m/s²],
    /// `r` [rad/s], `beta` [rad]).
    #[serde(default)]
    pub sensor_offsets: BTreeMap<String, f64>,
    /// The roll of the proving ground in the roll model's terms (absent in older files).
    #[serde(default)]
    pub roll: Option<TruthRoll>,
}

/// The roll parameters truth.toml records (`[cases.<case>.roll]`) that a fit is checked on.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct TruthRoll {
    /// Roll stiffness K_φ [N m/rad].
    pub k_phi: f64,
    /// Roll damping D_φ [N m s/rad].
    pub d_phi: f64,
}

#[derive(Deserialize)]
struct TruthFile {
    #[serde(default)]
    synthetic: bool,
    #[serde(default)]
    generator: Option<String>,
    #[serde(default)]
    seed: Option<u64>,
    #[serde(default)]
    cases: BTreeMap<String, TruthCase>,
}

/// Where a data folder's measurements came from. A folder is synthetic only when it
/// declares itself so: `truth.toml` with `synthetic = true`, which `vdyn synth` writes. Any
/// other folder is reported as the user's measurements.
#[derive(Clone, Debug, Serialize)]
pub struct Provenance {
    /// The data folder, as given.
    pub data_dir: String,
    /// True for data generated by `vdyn synth`.
    pub synthetic: bool,
    /// The generator named in truth.toml.
    pub generator: Option<String>,
    /// Its seed.
    pub seed: Option<u64>,
    /// The truth per case (synthetic data only).
    pub truth: BTreeMap<String, TruthCase>,
    /// The coverage study of the generator (data/coverage.toml), when the folder holds one.
    pub coverage: Option<coverage::CoverageTable>,
}

impl Provenance {
    /// Reads the declaration of a data folder.
    pub fn of(data_dir: &Path) -> Self {
        let declared = std::fs::read_to_string(data_dir.join("truth.toml"))
            .ok()
            .and_then(|t| toml::from_str::<TruthFile>(&t).ok())
            .filter(|t| t.synthetic);
        match declared {
            Some(t) => Provenance {
                data_dir: data_dir.display().to_string(),
                synthetic: true,
                generator: t.generator,
                seed: t.seed,
                truth: t.cases,
                coverage: coverage::CoverageTable::read(&data_dir.join("coverage.toml")),
            },
            None => Provenance {
                data_dir: data_dir.display().to_string(),
                synthetic: false,
                generator: None,
                seed: None,
                truth: BTreeMap::new(),
                coverage: None,
            },
        }
    }
}

/// A warning attached to a result: what was found, with its numbers (worded in
/// [`wording`], serialised as `{"<kind>": {fields}}`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Warning {
    /// A warning of an identification.
    Fit(crate::ident::warning::FitWarning),
    /// A warning of the FRF fit of Izz and the tyre relaxation.
    Frf(crate::ident::warning::FrfWarning),
    /// The speed of a random-steer record varies beyond [`frf::SPEED_SPREAD_WARNING`].
    SpeedSpread {
        /// (max − min)/mean [%].
        percent: f64,
        /// Smallest speed [km/h].
        min_kmh: f64,
        /// Largest speed [km/h].
        max_kmh: f64,
    },
    /// The lag the relaxation F-test finds is explained by the roll model instead (it
    /// replaces the FRF fit's not-relaxation warning).
    LagIsRoll {
        /// AIC of the roll model.
        aic_roll: f64,
        /// AIC of the relaxation model.
        aic_relaxation: f64,
    },
    /// The lag is a constant delay of δ_s against a_y, r, not tyre relaxation
    /// ([`relaxation::Delay::Found`]).
    LagIsDelay {
        /// d [s] (> 0: δ_s late).
        delay_s: f64,
        /// Its 95% interval [s].
        ci95_s: [f64; 2],
        /// AIC of the delay model.
        aic_delay: f64,
        /// Smallest AIC of the models without a delay.
        aic_no_delay: f64,
    },
    /// A record's steering rate is beyond a driver's or a robot's.
    SteeringRate {
        /// Peak steering-wheel rate [deg/s].
        deg_s: f64,
        /// The plausible limit [deg/s].
        plausible_deg_s: f64,
    },
    /// The damper optimum's dynamic tyre load exceeds the limit.
    TyreLoadLimit {
        /// Larger tyre-load RMS / static load [-].
        worst: f64,
        /// The limit [-].
        limit: f64,
    },
    /// The sandwich covariance of a time-domain fit is singular: noise-only intervals.
    SandwichSingular {
        /// The record's name.
        record: String,
    },
    /// The small-signal C1, C2 could not be estimated: the dynamic fits hold the secant.
    SecantStiffness {
        /// Why, the estimator's error.
        reason: String,
    },
    /// No saturation of the axle characteristics is visible in the steady-state runs.
    NoSaturation {
        /// Largest |a_y| of the runs [m/s²].
        ay_max: f64,
    },
    /// A manoeuvre is simulated at a constant speed far from the record's mean speed.
    SpeedFarFromRecord {
        /// The simulation's speed [km/h].
        speed_kmh: f64,
        /// The record's mean speed [km/h].
        measured_kmh: f64,
        /// The largest departure not warned about [% of the mean].
        limit_percent: f64,
    },
    /// A linear model is simulated above its critical speed (it oversteers: η < 0).
    UnstableModel {
        /// Which model.
        model: &'static str,
        /// The highest speed of the simulation [km/h].
        speed_kmh: f64,
        /// The model's critical speed √(−l/η) [km/h].
        critical_kmh: f64,
    },
}

impl From<crate::ident::warning::FitWarning> for Warning {
    fn from(w: crate::ident::warning::FitWarning) -> Self {
        Warning::Fit(w)
    }
}

/// The warnings of an identification as study warnings.
pub fn fit_warnings(w: &[crate::ident::warning::FitWarning]) -> Vec<Warning> {
    w.iter().cloned().map(Warning::Fit).collect()
}

/// Relative change b/a − 1 in percent.
pub fn percent_change(from: f64, to: f64) -> f64 {
    100.0 * (to / from - 1.0)
}
