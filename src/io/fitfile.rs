//! Fit files `fits/<case>.toml`: the typed schema of every section, written by `vdyn fit`
//! and read by `sim`, `eigen`, `report` and `--params FILE` through the same types.
//!
//! ```text
//!   [meta]         schema_version, case, vdyn_version, inputs (file name → SHA-256)
//!   [vehicle]      mass, a, b, wheelbase, steering_ratio, axle masses
//!   [cornering]    the chosen formulation's C1, C2, η, verdict, radius, range, goodness of
//!                  fit; [cornering.free] and [cornering.fixed] hold both formulations
//!   [yaw_inertia]  Izz with its interval, rule of thumb, band, goodness of fit
//!   [relaxation]   k, Izz, σ1, σ2 with intervals, goodness of fit, the test against none
//!   [roll]         the single-track roll model fitted to the FRFs (Izz, k, K_φ, D_φ, e1
//!                  with intervals; e2, m_s, h, I_xx held), the model the data support
//!   [brush]        (fits/tyre.toml) c_p, μ, contact scale with intervals
//! ```
//!
//! Every section is a serde struct with unknown keys refused, so a hand-edited or older
//! file gets an error naming the key. Values that are not finite are written explicitly as
//! TOML's `nan` / `inf` rather than dropped. An update takes an exclusive lock for the whole
//! read-modify-write, so that two `vdyn fit` processes on the same case take turns, and
//! writes the result atomically (temp file + rename).

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The schema version this vdyn writes and reads.
pub const SCHEMA_VERSION: u32 = 4;

/// The fit file of a case. Case names are checked where they enter
/// ([`crate::io::names`]); a name that would leave `fits_dir` never reaches a path here
/// (it maps to a file name that cannot be written, `invalid-case-name.toml`, and
/// [`update`] refuses it).
pub fn path(fits_dir: &Path, case: &str) -> PathBuf {
    if crate::io::names::is_valid(case) {
        fits_dir.join(format!("{case}.toml"))
    } else {
        fits_dir.join("invalid-case-name.toml")
    }
}

pub use crate::stats::Interval;

/// `[meta]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Meta {
    /// Schema version ([`SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// Case name.
    pub case: String,
    /// The vdyn version that wrote the file last.
    pub vdyn_version: String,
    /// Input file name → SHA-256 (hex).
    #[serde(default)]
    pub inputs: BTreeMap<String, String>,
}

/// `[vehicle]`: mass and CG of the case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSection {
    /// Mass m [kg].
    pub mass: f64,
    /// CG to front axle a [m].
    pub a: f64,
    /// CG to rear axle b [m].
    pub b: f64,
    /// Wheelbase l [m].
    pub wheelbase: f64,
    /// Steering ratio i_s [-].
    pub steering_ratio: f64,
    /// Front axle mass [kg].
    pub front_axle_mass: f64,
    /// Rear axle mass [kg].
    pub rear_axle_mass: f64,
}

/// One formulation of the steady-state fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormulationSection {
    /// Front axle cornering stiffness C1 [N/rad].
    pub c1: Interval,
    /// Rear axle cornering stiffness C2 [N/rad].
    pub c2: Interval,
    /// Correlation of the C1 and C2 estimates.
    pub correlation_c1_c2: f64,
    /// Understeer gradient η [rad/(m/s²)], front-wheel angle.
    pub understeer_gradient: Interval,
    /// η [deg/g].
    pub understeer_gradient_deg_per_g: Interval,
    /// Estimated steering-wheel offset [rad] (free intercepts only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steer_offset_rad: Option<Interval>,
    /// Estimated side-slip offset [rad] (free intercepts only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta_offset_rad: Option<Interval>,
    /// R² of the steering and side-slip lines.
    pub r2_steer: f64,
    /// R² of β.
    pub r2_beta: f64,
    /// Residuals, parameters' degrees of freedom and s².
    pub n: usize,
    /// Degrees of freedom.
    pub dof: usize,
    /// Residual variance factor.
    pub s2: f64,
    /// Largest relative difference between the QP and argmin solutions.
    pub qp_argmin_difference: f64,
}

/// `[cornering]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorneringSection {
    /// The formulation whose values the top-level keys repeat ("free-intercepts").
    pub formulation: String,
    /// C1 [N/rad] of the chosen formulation.
    pub c1: Interval,
    /// C2 [N/rad] of the chosen formulation.
    pub c2: Interval,
    /// η [deg/g] of the chosen formulation.
    pub understeer_gradient_deg_per_g: Interval,
    /// Covariance of (C1, C2) behind their default intervals [(N/rad)²] (what the FRF fit
    /// propagates into Izz and k).
    pub covariance_c1_c2: [[f64; 2]; 2],
    /// What the default intervals are made of ("noise", "jackknife").
    pub interval_kind: String,
    /// "understeer", "neutral" or "oversteer".
    pub verdict: String,
    /// |η| below which the verdict is "neutral" [deg/g].
    pub neutral_tolerance_deg_per_g: f64,
    /// Characteristic (understeer) or critical (oversteer) speed [km/h]; absent when
    /// neutral.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub characteristic_speed_kmh: Option<f64>,
    /// Average corner radius [m].
    pub radius_m: f64,
    /// "average" or "per-run".
    pub radius_mode: String,
    /// |a_y| range of the runs used [m/s²].
    pub ay_range: [f64; 2],
    /// Runs used.
    pub runs_used: Vec<usize>,
    /// "run means" or "samples".
    pub points: String,
    /// Free intercepts (ISO 4138 gradient method).
    pub free: FormulationSection,
    /// Fixed intercepts (the exercise's formulation).
    pub fixed: FormulationSection,
    /// Warnings of the fit.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// `[yaw_inertia]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct YawInertiaSection {
    /// Izz fitted with the 2-state model [kg m²], default interval.
    pub izz: Interval,
    /// Its noise-only interval.
    pub izz_noise_only: Interval,
    /// What the default interval is made of.
    pub interval_kind: String,
    /// Rule of thumb m·a·b [kg m²].
    pub izz_rule_of_thumb: f64,
    /// Izz / (m a b).
    pub dynamic_index: f64,
    /// Test speed (mean vx) [m/s].
    pub speed_ms: f64,
    /// Fit band [Hz] and coherence threshold.
    pub band_hz: [f64; 2],
    /// Coherence threshold of the band.
    pub coherence_min: f64,
    /// Frequencies in the band.
    pub band_points: usize,
    /// Welch window [samples].
    pub window: usize,
    /// Welch overlap (fraction).
    pub overlap: f64,
    /// Weighted residual sum of squares.
    pub weighted_ssr: f64,
    /// Residual variance factor.
    pub s2: f64,
    /// Degrees of freedom.
    pub dof: usize,
    /// Warnings.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// `[relaxation]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelaxationSection {
    /// Axle lateral stiffness k [N/m] (σ_i = C_i/k), default interval.
    pub k: Interval,
    /// Its noise-only interval.
    pub k_noise_only: Interval,
    /// Izz fitted with relaxation [kg m²], default interval.
    pub izz: Interval,
    /// Its noise-only interval.
    pub izz_noise_only: Interval,
    /// What the default intervals are made of.
    pub interval_kind: String,
    /// Reduced χ² with relaxation.
    pub reduced_chi2: f64,
    /// Runs-test p of the residuals with relaxation.
    pub runs_test_p: f64,
    /// Front relaxation length σ1 = C1/k [m].
    pub sigma1: Interval,
    /// Rear relaxation length σ2 = C2/k [m].
    pub sigma2: Interval,
    /// Correlation of the Izz and k estimates.
    pub correlation_izz_k: f64,
    /// Test speed [m/s].
    pub speed_ms: f64,
    /// Weighted residual sums without and with relaxation.
    pub weighted_ssr_no_relaxation: f64,
    /// With relaxation.
    pub weighted_ssr_relaxation: f64,
    /// F statistic of the nested comparison.
    pub f_statistic: f64,
    /// Its p-value, written to 3 significant digits; below 1e-15 (where TOML's plain decimals
    /// would run to a hundred digits and any such p means the same) written as 0.
    #[serde(serialize_with = "p_value")]
    pub f_test_p: f64,
    /// False when the data carry no measurable tyre lag.
    pub supported: bool,
    /// Residual variance factor.
    pub s2: f64,
    /// Degrees of freedom.
    pub dof: usize,
    /// Warnings.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// `[roll]`: a single-track roll model fitted to the random-steer FRFs
/// ([`crate::model::single_track_roll`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RollSection {
    /// The model of these parameters (roll or roll_relaxation).
    pub model: crate::ident::frf_roll::FrfModel,
    /// The model the FRF comparison selects.
    pub chosen_by_data: crate::ident::frf_roll::FrfModel,
    /// Izz [kg m²], noise-only interval.
    pub izz: Interval,
    /// Tyre lateral stiffness k [N/m] (roll_relaxation only), noise-only interval.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k: Option<Interval>,
    /// Roll stiffness K_φ [N m/rad], noise-only interval.
    pub k_phi: Interval,
    /// Roll damping D_φ [N m s/rad], noise-only interval.
    pub d_phi: Interval,
    /// Front axle force per roll angle e1 [N/rad] (interval [0, 0] when held).
    pub e1: Interval,
    /// Rear axle force per roll angle e2 [N/rad] (held: not identifiable).
    pub e2: f64,
    /// Sprung mass m_s [kg] (given).
    pub sprung_mass: f64,
    /// Roll arm h [m] (given).
    pub h: f64,
    /// Roll inertia about the roll axis I_xx [kg m²] (given).
    pub ixx: f64,
    /// Where m_s, h, I_xx come from.
    pub given_source: crate::model::single_track_roll::GivenSource,
    /// The parameters held because not identifiable from these data, and those estimated
    /// but not measurable (interval wider than the value, written as nan).
    pub not_identifiable: Vec<String>,
    /// Test speed [m/s].
    pub speed_ms: f64,
    /// Reduced χ² over a_y and r.
    pub reduced_chi2: f64,
    /// AIC of this model and of the relaxation model.
    pub aic: f64,
    /// AIC of the relaxation model, for comparison.
    pub aic_relaxation: f64,
    /// Largest change of Izz when the given h or I_xx change by ±25% [%].
    pub izz_change_percent: f64,
}

/// One axle of `[axle]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxleCurveSection {
    /// "magicformula" or "brush": the characteristic with the smaller AIC.
    pub chosen: String,
    /// Its parameters by name (B, C, D, E or c_p, mu).
    pub parameters: BTreeMap<String, f64>,
    /// Load of one tyre of the brush axle [N].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fz_tyre: Option<f64>,
    /// Small-signal stiffness (tangent at α = 0) [N/rad].
    pub tangent: Interval,
    /// AIC of the Magic Formula fit.
    pub aic_magic_formula: f64,
    /// AIC of the brush fit.
    pub aic_brush: f64,
    /// R² of the chosen fit.
    pub r2: f64,
    /// RMS force residual [N].
    pub rms_n: f64,
    /// True when the runs reach visibly into saturation.
    pub saturation_visible: bool,
}

/// `[axle]`: the nonlinear axle characteristics and the small-signal stiffnesses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxleSection {
    /// Front axle.
    pub front: AxleCurveSection,
    /// Rear axle.
    pub rear: AxleCurveSection,
    /// Small-signal C1 [N/rad].
    pub small_signal_c1: Interval,
    /// Small-signal C2 [N/rad].
    pub small_signal_c2: Interval,
    /// How the small-signal C1, C2 were estimated (absent in files of older vdyn).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub small_signal: Option<SmallSignalSection>,
    /// Warnings.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// `[axle.small_signal]`: the window and the interval's make-up of the small-signal C1, C2,
/// front then rear.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SmallSignalSection {
    /// The estimator, in words.
    pub method: String,
    /// Runs in the chosen window.
    pub window_runs: [usize; 2],
    /// Largest |a_y| of the window [m/s²].
    pub window_max_abs_ay: [f64; 2],
    /// χ² test p-value of the chosen window.
    pub chi2_p: [f64; 2],
    /// Nominal standard error [N/rad].
    pub nominal_std: [f64; 2],
    /// Model-form standard deviation [N/rad].
    pub model_form_std: [f64; 2],
    /// Share of the interval's variance that is model form.
    pub model_form_share: [f64; 2],
    /// Covariance of (C1, C2) [(N/rad)²].
    pub covariance_c1_c2: [[f64; 2]; 2],
}

/// One estimate of the brush fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EstimateSection {
    /// Parameter name.
    pub name: String,
    /// Value and 95% interval.
    pub value: Interval,
    /// True when the estimate lies at a bound.
    pub at_bound: bool,
}

/// `[brush]` of fits/tyre.toml.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrushSection {
    /// Tyre model ("brush").
    pub model: String,
    /// The fitted parameter set, ready for the brush model.
    pub params: crate::model::brush::BrushParams,
    /// The estimates with their intervals.
    pub estimates: Vec<EstimateSection>,
    /// R² of the forces.
    pub r2: f64,
    /// RMS force residual [N].
    pub rms_force_n: f64,
    /// Points fitted.
    pub points: usize,
    /// Degrees of freedom.
    pub dof: usize,
    /// Warnings.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// A whole fit file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitFile {
    /// `[meta]`.
    pub meta: Meta,
    /// `[vehicle]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<VehicleSection>,
    /// `[cornering]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cornering: Option<CorneringSection>,
    /// `[yaw_inertia]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw_inertia: Option<YawInertiaSection>,
    /// `[relaxation]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relaxation: Option<RelaxationSection>,
    /// `[brush]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub brush: Option<BrushSection>,
    /// `[axle]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axle: Option<AxleSection>,
    /// `[roll]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roll: Option<RollSection>,
}

/// The section an update writes.
#[derive(Clone, Debug)]
pub enum Section {
    /// `[vehicle]`.
    Vehicle(VehicleSection),
    /// `[cornering]`.
    Cornering(Box<CorneringSection>),
    /// `[yaw_inertia]`.
    YawInertia(YawInertiaSection),
    /// `[relaxation]`.
    Relaxation(RelaxationSection),
    /// `[brush]`.
    Brush(BrushSection),
    /// `[axle]`.
    Axle(Box<AxleSection>),
    /// `[roll]`.
    Roll(Box<RollSection>),
}

impl FitFile {
    /// An empty file of a case.
    pub fn new(case: &str) -> Self {
        FitFile {
            meta: Meta {
                schema_version: SCHEMA_VERSION,
                case: case.into(),
                vdyn_version: env!("CARGO_PKG_VERSION").into(),
                inputs: BTreeMap::new(),
            },
            vehicle: None,
            cornering: None,
            yaw_inertia: None,
            relaxation: None,
            brush: None,
            axle: None,
            roll: None,
        }
    }

    /// Reads a fit file; a missing file, an older schema and a bad key are errors that name
    /// the file and the key.
    pub fn load(path: &Path) -> Result<Self> {
        let text = read_text(path)?;
        parse(path, &text)
    }

    /// Sets one section.
    pub fn set(&mut self, s: Section) {
        match s {
            Section::Vehicle(v) => self.vehicle = Some(v),
            Section::Cornering(c) => self.cornering = Some(*c),
            Section::YawInertia(y) => self.yaw_inertia = Some(y),
            Section::Relaxation(r) => self.relaxation = Some(r),
            Section::Brush(b) => self.brush = Some(b),
            Section::Axle(a) => self.axle = Some(*a),
            Section::Roll(r) => self.roll = Some(*r),
        }
    }

    /// The TOML text of the file.
    pub fn to_toml(&self) -> Result<String> {
        Ok(format!(
            "# vdyn fit file (schema {}): one section per identification, written by `vdyn fit`.\n{}",
            SCHEMA_VERSION,
            toml::to_string(self).map_err(|e| Error::Internal(format!("fit file: {e}")))?
        ))
    }

    /// `[vehicle]`, or an error naming the command that writes it.
    pub fn vehicle(&self, path: &Path) -> Result<&VehicleSection> {
        self.vehicle
            .as_ref()
            .ok_or_else(|| missing(path, "vehicle", &self.cornering_cmd()))
    }

    /// `[cornering]`, or an error naming the command that writes it.
    pub fn cornering(&self, path: &Path) -> Result<&CorneringSection> {
        self.cornering
            .as_ref()
            .ok_or_else(|| missing(path, "cornering", &self.cornering_cmd()))
    }

    /// `[yaw_inertia]`, or an error naming the command that writes it.
    pub fn yaw_inertia(&self, path: &Path) -> Result<&YawInertiaSection> {
        self.yaw_inertia.as_ref().ok_or_else(|| {
            missing(
                path,
                "yaw_inertia",
                &format!("vdyn fit frf --case {}", self.meta.case),
            )
        })
    }

    /// `[relaxation]`, or an error naming the command that writes it.
    pub fn relaxation(&self, path: &Path) -> Result<&RelaxationSection> {
        self.relaxation.as_ref().ok_or_else(|| {
            missing(
                path,
                "relaxation",
                &format!("vdyn fit frf --case {} --relaxation", self.meta.case),
            )
        })
    }

    fn cornering_cmd(&self) -> String {
        format!("vdyn fit cornering --case {}", self.meta.case)
    }
}

fn missing(path: &Path, name: &str, cmd: &str) -> Error {
    Error::file(
        path,
        format!("no [{name}] section"),
        format!("run `{cmd}` first"),
    )
}

fn read_text(path: &Path) -> Result<String> {
    crate::io::config::read_toml_text(
        path,
        "fit file not found",
        "run `vdyn fit cornering --case <case>` first (or give --params FILE)",
    )
}

/// The schema version a fit file's text declares (None: none, an older vdyn's file).
fn declared_version(text: &str) -> Option<i64> {
    let t: toml::Table = toml::from_str(text).ok()?;
    t.get("meta")?.get("schema_version")?.as_integer()
}

fn parse(path: &Path, text: &str) -> Result<FitFile> {
    if text.trim().is_empty() {
        return Err(Error::file(
            path,
            "empty file",
            "re-run the `vdyn fit` commands that write it (or delete the file)",
        ));
    }
    match declared_version(text) {
        Some(v) if v == SCHEMA_VERSION as i64 => {}
        Some(v) => {
            return Err(Error::file(
                path,
                format!("[meta] schema_version = {v}, this vdyn reads {SCHEMA_VERSION}"),
                "re-run the `vdyn fit` commands that write it (or delete the file)",
            ))
        }
        None => {
            // Either not TOML at all (the parser names the line) or an older file.
            if toml::from_str::<toml::Table>(text).is_ok() {
                return Err(Error::file(
                    path,
                    "no [meta] schema_version: written by an older vdyn",
                    "re-run the `vdyn fit` commands that write it (or delete the file)",
                ));
            }
        }
    }
    let f: FitFile = crate::io::config::parse_toml(path, text)?;
    f.check(path)?;
    Ok(f)
}

impl FitFile {
    /// Checks the values the models need: positive masses, lengths and stiffnesses.
    fn check(&self, path: &Path) -> Result<()> {
        crate::io::names::check(&path.display().to_string(), "[meta] case", &self.meta.case)?;
        let pos = |k: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::file(
                    path,
                    format!("{k} = {v} must be a positive finite number"),
                    "re-run the fit that writes it instead of editing the file",
                ))
            }
        };
        if let Some(v) = &self.vehicle {
            pos("vehicle.mass", v.mass)?;
            pos("vehicle.a", v.a)?;
            pos("vehicle.b", v.b)?;
            pos("vehicle.wheelbase", v.wheelbase)?;
            pos("vehicle.steering_ratio", v.steering_ratio)?;
        }
        if let Some(c) = &self.cornering {
            pos("cornering.c1.value", c.c1.value)?;
            pos("cornering.c2.value", c.c2.value)?;
        }
        if let Some(y) = &self.yaw_inertia {
            pos("yaw_inertia.izz.value", y.izz.value)?;
        }
        if let Some(r) = &self.relaxation {
            pos("relaxation.izz.value", r.izz.value)?;
            pos("relaxation.k.value", r.k.value)?;
        }
        crate::io::fitcheck::check(self, path)
    }
}

/// SHA-256 of a file, hex.
pub fn sha256(path: &Path) -> Result<String> {
    let bytes = crate::io::mat::read_bytes(path)?;
    Ok(format!("{:x}", Sha256::digest(&bytes)))
}

/// An exclusive lock on `<case>.toml.lock` beside the fit file, held for the whole
/// read-modify-write and released when the file handle closes (also when the process dies,
/// so no lock is ever left behind). The lock file itself stays: deleting it would let a
/// second process lock a new file while a third still holds the old one.
struct Lock(#[allow(dead_code)] std::fs::File);

fn lock(path: &Path) -> Result<Lock> {
    let lp = path.with_extension("toml.lock");
    if let Some(d) = lp.parent() {
        if !d.as_os_str().is_empty() {
            std::fs::create_dir_all(d).map_err(|e| {
                Error::file(d, format!("cannot create folder ({e})"), "check --fits-dir")
            })?;
        }
    }
    let f = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lp)
        .map_err(|e| {
            Error::file(
                &lp,
                format!("cannot open the lock ({e})"),
                "check --fits-dir",
            )
        })?;
    let t0 = Instant::now();
    loop {
        match f.try_lock() {
            Ok(()) => return Ok(Lock(f)),
            Err(std::fs::TryLockError::WouldBlock) => {
                if t0.elapsed() > Duration::from_secs(60) {
                    return Err(Error::file(
                        path,
                        "another vdyn process has held the fit file's lock for a minute",
                        "wait for it to finish, then run the command again",
                    ));
                }
                std::thread::sleep(Duration::from_millis(5));
            }
            Err(std::fs::TryLockError::Error(e)) => {
                return Err(Error::file(
                    &lp,
                    format!("cannot lock ({e})"),
                    "check that --fits-dir is on a local file system",
                ))
            }
        }
    }
}

/// Replaces the given sections of the fit file (creating it if needed), keeping the others,
/// and records `inputs` (file name → SHA-256) in `[meta]`. A file of an older schema is
/// replaced (its sections cannot be read back); a current file that does not parse is an
/// error, so that a hand edit is never overwritten silently.
pub fn update(
    path: &Path,
    case: &str,
    inputs: &[(String, String)],
    sections: Vec<Section>,
) -> Result<FitFile> {
    crate::io::names::check(&path.display().to_string(), "case", case)?;
    let _lock = lock(path)?;
    let mut f = if path.exists() {
        let text = read_text(path)?;
        match declared_version(&text) {
            Some(v) if v == SCHEMA_VERSION as i64 => parse(path, &text)?,
            _ if toml::from_str::<toml::Table>(&text).is_ok() => FitFile::new(case),
            _ => parse(path, &text)?,
        }
    } else {
        FitFile::new(case)
    };
    f.meta.schema_version = SCHEMA_VERSION;
    f.meta.case = case.into();
    f.meta.vdyn_version = env!("CARGO_PKG_VERSION").into();
    for (name, hash) in inputs {
        f.meta.inputs.insert(name.clone(), hash.clone());
    }
    for s in sections {
        f.set(s);
    }
    crate::io::atomic::write_str(path, &f.to_toml()?)?;
    Ok(f)
}

/// A p-value as a fit file writes it: 3 significant digits, 0 below 1e-15.
fn p_value<S: serde::Serializer>(p: &f64, s: S) -> std::result::Result<S::Ok, S::Error> {
    let r = if p.abs() < 1e-15 {
        0.0
    } else {
        format!("{p:.2e}").parse().unwrap_or(*p)
    };
    s.serialize_f64(r)
}
