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
//! `[yaw_inertia.joint]`, `[relaxation.joint]` and `[roll.joint]` hold the joint distribution
//! of the held C1, C2 and the section's fitted parameters
//! ([`crate::ident::frf_uncertainty::Joint`]: parameter keys, standard deviations, correlation
//! matrix), what the intervals of the models' eigenvalues are drawn from; files without them
//! (older vdyn) stay readable, their parameters drawn independent of C1, C2.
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
use std::sync::Mutex;
use std::time::Duration;

/// The schema version this vdyn writes and reads.
pub const SCHEMA_VERSION: u32 = 6;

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
    /// SHA-256 (hex) of the file's text as vdyn wrote it, with this value itself blank: a
    /// file whose text no longer matches was edited since ([`content_hash`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub content_sha256: Option<String>,
    /// Input file name → SHA-256 (hex).
    #[serde(default)]
    pub inputs: BTreeMap<String, String>,
}

/// `[vehicle]`: mass and CG of the case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSection {
    /// Mass m [kg].
    #[serde(rename = "mass_kg")]
    pub mass: f64,
    /// CG to front axle a [m].
    #[serde(rename = "a_m")]
    pub a: f64,
    /// CG to rear axle b [m].
    #[serde(rename = "b_m")]
    pub b: f64,
    /// Wheelbase l [m].
    #[serde(rename = "wheelbase_m")]
    pub wheelbase: f64,
    /// Steering ratio i_s [-].
    pub steering_ratio: f64,
    /// Front axle mass [kg].
    #[serde(rename = "front_axle_mass_kg")]
    pub front_axle_mass: f64,
    /// Rear axle mass [kg].
    #[serde(rename = "rear_axle_mass_kg")]
    pub rear_axle_mass: f64,
}

/// One formulation of the steady-state fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormulationSection {
    /// Front axle cornering stiffness C1 [N/rad].
    #[serde(rename = "c1_n_per_rad")]
    pub c1: Interval,
    /// Rear axle cornering stiffness C2 [N/rad].
    #[serde(rename = "c2_n_per_rad")]
    pub c2: Interval,
    /// Correlation of the C1 and C2 estimates.
    pub correlation_c1_c2: f64,
    /// Understeer gradient η [rad/(m/s²)], front-wheel angle.
    #[serde(rename = "understeer_gradient_rad_per_ms2")]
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
    /// Largest relative difference between the QP and argmin solutions [-], written with
    /// three significant digits ([`SHORT_KEYS`]).
    pub qp_argmin_difference: f64,
}

/// `[cornering]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorneringSection {
    /// The formulation whose values the top-level keys repeat ("free-intercepts").
    pub formulation: String,
    /// C1 [N/rad] of the chosen formulation.
    #[serde(rename = "c1_n_per_rad")]
    pub c1: Interval,
    /// C2 [N/rad] of the chosen formulation.
    #[serde(rename = "c2_n_per_rad")]
    pub c2: Interval,
    /// η [deg/g] of the chosen formulation.
    pub understeer_gradient_deg_per_g: Interval,
    /// Covariance of (C1, C2) behind their default intervals [(N/rad)²] (what the FRF fit
    /// propagates into Izz and k).
    #[serde(rename = "covariance_c1_c2_n2_per_rad2")]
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
    #[serde(rename = "ay_range_ms2")]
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
    #[serde(rename = "izz_kgm2")]
    pub izz: Interval,
    /// Its noise-only interval.
    #[serde(rename = "izz_noise_only_kgm2")]
    pub izz_noise_only: Interval,
    /// What the default interval is made of.
    pub interval_kind: String,
    /// Rule of thumb m·a·b [kg m²].
    #[serde(rename = "izz_rule_of_thumb_kgm2")]
    pub izz_rule_of_thumb: f64,
    /// Izz / (m a b).
    pub dynamic_index: f64,
    /// Test speed (mean vx) [m/s].
    #[serde(rename = "speed_m_per_s")]
    pub speed_ms: f64,
    /// Fit band [Hz] and coherence threshold.
    pub band_hz: [f64; 2],
    /// Coherence threshold of the band.
    pub coherence_min: f64,
    /// Frequencies in the band.
    pub band_points: usize,
    /// Welch window [samples].
    #[serde(rename = "window_samples")]
    pub window: usize,
    /// Welch overlap (fraction).
    pub overlap: f64,
    /// Weighted residual sum of squares.
    pub weighted_ssr: f64,
    /// Residual variance factor.
    pub s2: f64,
    /// Degrees of freedom.
    pub dof: usize,
    /// The C1, C2 the fit held (absent in files of older vdyn: the secant of `[cornering]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<crate::ident::frf_uncertainty::HeldStiffness>,
    /// The joint distribution of the held C1, C2 and the fitted parameters, what `eigen`
    /// draws from (absent in files of older vdyn: the parameters drawn independent of C1, C2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint: Option<crate::ident::frf_uncertainty::Joint>,
    /// Warnings.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// `[relaxation]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelaxationSection {
    /// Axle lateral stiffness k [N/m] (σ_i = C_i/k), default interval.
    #[serde(rename = "k_n_per_m")]
    pub k: Interval,
    /// Its noise-only interval.
    #[serde(rename = "k_noise_only_n_per_m")]
    pub k_noise_only: Interval,
    /// Izz fitted with relaxation [kg m²], default interval.
    #[serde(rename = "izz_kgm2")]
    pub izz: Interval,
    /// Its noise-only interval.
    #[serde(rename = "izz_noise_only_kgm2")]
    pub izz_noise_only: Interval,
    /// What the default intervals are made of.
    pub interval_kind: String,
    /// Reduced χ² with relaxation.
    pub reduced_chi2: f64,
    /// Runs-test p of the residuals with relaxation.
    pub runs_test_p: f64,
    /// Correlation of the Izz and k estimates.
    pub correlation_izz_k: f64,
    /// Test speed [m/s].
    #[serde(rename = "speed_m_per_s")]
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
    /// False when the relaxation fit did not converge: then k and Izz are not estimates,
    /// and `sim` and `eigen` refuse the section unless told `--unconverged` (absent in
    /// files of older vdyn: true).
    #[serde(default = "converged_default")]
    pub converged: bool,
    /// A constant delay of δ_s against a_y, r found in the FRFs [s] (> 0: δ_s late), with
    /// its 95% interval: then k is not the tyres' lateral stiffness.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay_s: Option<Interval>,
    /// Residual variance factor.
    pub s2: f64,
    /// Degrees of freedom.
    pub dof: usize,
    /// The C1, C2 the fit held (absent in files of older vdyn: the secant of `[cornering]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<crate::ident::frf_uncertainty::HeldStiffness>,
    /// The joint distribution of the held C1, C2 and the fitted parameters, what `eigen`
    /// draws from (absent in files of older vdyn: the parameters drawn independent of C1, C2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint: Option<crate::ident::frf_uncertainty::Joint>,
    /// Warnings.
    #[serde(default)]
    pub warnings: Vec<String>,
}

fn converged_default() -> bool {
    true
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
    #[serde(rename = "izz_kgm2")]
    pub izz: Interval,
    /// Tyre lateral stiffness k [N/m] (roll_relaxation only), noise-only interval.
    #[serde(rename = "k_n_per_m", default, skip_serializing_if = "Option::is_none")]
    pub k: Option<Interval>,
    /// Roll stiffness K_φ [N m/rad], noise-only interval.
    #[serde(rename = "k_phi_nm_per_rad")]
    pub k_phi: Interval,
    /// Roll damping D_φ [N m s/rad], noise-only interval.
    #[serde(rename = "d_phi_nms_per_rad")]
    pub d_phi: Interval,
    /// Front axle force per roll angle e1 [N/rad] (interval [0, 0] when held).
    #[serde(rename = "e1_n_per_rad")]
    pub e1: Interval,
    /// Rear axle force per roll angle e2 [N/rad] (held: not identifiable).
    #[serde(rename = "e2_n_per_rad")]
    pub e2: f64,
    /// Sprung mass m_s [kg] (given).
    #[serde(rename = "sprung_mass_kg")]
    pub sprung_mass: f64,
    /// Roll arm h [m] (given).
    #[serde(rename = "h_m")]
    pub h: f64,
    /// Roll inertia about the roll axis I_xx [kg m²] (given).
    #[serde(rename = "ixx_kgm2")]
    pub ixx: f64,
    /// Where m_s, h, I_xx come from.
    pub given_source: crate::model::single_track_roll::GivenSource,
    /// The parameters held because not identifiable from these data, and those estimated
    /// but not measurable (interval wider than the value, written as nan).
    pub not_identifiable: Vec<String>,
    /// Test speed [m/s].
    #[serde(rename = "speed_m_per_s")]
    pub speed_ms: f64,
    /// Reduced χ² over a_y and r.
    pub reduced_chi2: f64,
    /// AIC of this model and of the relaxation model.
    pub aic: f64,
    /// AIC of the relaxation model, for comparison.
    pub aic_relaxation: f64,
    /// Largest change of Izz when the given h or I_xx change by ±25% [%].
    pub izz_change_percent: f64,
    /// The joint distribution of the held C1, C2 and the fitted Izz, (k), K_φ, D_φ, (e1),
    /// what `eigen` draws the roll model's modes from (absent in files of older vdyn: the
    /// roll model's modes get no intervals).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint: Option<crate::ident::frf_uncertainty::Joint>,
}

/// One axle of `[axle]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxleCurveSection {
    /// "magic_formula", "brush" or "linear": the characteristic with the smaller AIC (the
    /// spelling of `aic_magic_formula`; schema 5 wrote "magicformula").
    pub chosen: String,
    /// Its parameters by name (B, C, D, E or c_p, mu).
    pub parameters: BTreeMap<String, f64>,
    /// Load of one tyre of the brush axle [N].
    #[serde(rename = "fz_tyre_n", default, skip_serializing_if = "Option::is_none")]
    pub fz_tyre: Option<f64>,
    /// Small-signal stiffness (tangent at α = 0) [N/rad].
    #[serde(rename = "tangent_n_per_rad")]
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
    #[serde(rename = "small_signal_c1_n_per_rad")]
    pub small_signal_c1: Interval,
    /// Small-signal C2 [N/rad].
    #[serde(rename = "small_signal_c2_n_per_rad")]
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
    #[serde(rename = "window_max_abs_ay_ms2")]
    pub window_max_abs_ay: [f64; 2],
    /// χ² test p-value of the chosen window.
    pub chi2_p: [f64; 2],
    /// Nominal standard error [N/rad].
    #[serde(rename = "nominal_std_n_per_rad")]
    pub nominal_std: [f64; 2],
    /// Model-form standard deviation [N/rad].
    #[serde(rename = "model_form_std_n_per_rad")]
    pub model_form_std: [f64; 2],
    /// Share of the interval's variance that is model form.
    pub model_form_share: [f64; 2],
    /// Covariance of (C1, C2) [(N/rad)²].
    #[serde(rename = "covariance_c1_c2_n2_per_rad2")]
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
                content_sha256: None,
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

    /// Reads a fit file for use: a missing file, a newer or unknown schema, an unknown
    /// section and a bad key are errors that name the file and the key; a schema 4 file is
    /// migrated in memory. Then, when the command set a [`UsePolicy`], the inputs the
    /// file records are checked ([`crate::io::fitfile_stale`]): a stale fit is a warning, or
    /// with `--strict` an error.
    pub fn load(path: &Path) -> Result<Self> {
        let text = read_text(path)?;
        let f = parse(path, &text)?;
        crate::io::fitfile_stale::check_use(path, &f)?;
        Ok(f)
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

    /// The TOML text of the file, `[meta] content_sha256` set to the hash of that text
    /// ([`content_hash`]).
    pub fn to_toml(&self) -> Result<String> {
        let mut f = self.clone();
        f.meta.content_sha256 = Some(String::new());
        let text = format!(
            "{}{}",
            header(),
            short_floats(
                &toml::to_string(&f).map_err(|e| Error::Internal(format!("fit file: {e}")))?
            )
        );
        let h = content_hash(&text)
            .ok_or_else(|| Error::Internal("fit file: no content_sha256 written".into()))?;
        Ok(text.replacen(HASH_BLANK, &format!("{HASH_KEY}\"{h}\""), 1))
    }

    /// The relaxation lengths σ1 = C1/k and σ2 = C2/k [m] of `[relaxation]`, with the C1, C2
    /// its fit held (`[relaxation.stiffness]`; `[cornering]` for files without it). σ is
    /// stored once, as k: the file holds no second copy.
    pub fn relaxation_lengths(&self, path: &Path) -> Result<[f64; 2]> {
        let r = self.relaxation(path)?;
        let k = r.k.value;
        let (c1, c2) = match &r.stiffness {
            Some(h) => (h.c1.value, h.c2.value),
            None => {
                let c = self.cornering(path)?;
                (c.c1.value, c.c2.value)
            }
        };
        Ok([c1 / k, c2 / k])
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

/// Keys whose value is written with three significant digits in e-notation (valid TOML),
/// not as the 32-character decimal a float that small takes: "2.97e-13".
pub const SHORT_KEYS: &[&str] = &["qp_argmin_difference"];

/// `text` with the value of every [`SHORT_KEYS`] line rewritten as `{:.2e}`.
fn short_floats(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let short = SHORT_KEYS.iter().find_map(|k| {
            let v: f64 = line
                .strip_prefix(k)?
                .strip_prefix(" = ")?
                .trim()
                .parse()
                .ok()?;
            Some(format!("{k} = {v:.2e}\n"))
        });
        out.push_str(short.as_deref().unwrap_or(line));
    }
    out
}

/// The comment a fit file opens with: what it is, the units of its keys, and the rule for
/// hand edits.
fn header() -> String {
    format!(
        "# vdyn fit file (schema {SCHEMA_VERSION}): one section per identification, written by `vdyn fit`.\n\
         # Units are in the keys: _kg, _m, _kgm2 (kg m²), _n_per_rad, _n_per_m, _nm_per_rad, _nms_per_rad,\n\
         # _n2_per_rad2 ((N/rad)²), _rad_per_ms2 (rad/(m/s²)), _deg_per_g, _m_per_s (m/s), _ms2 (m/s²), _kmh,\n\
         # _hz, _rad, _n; keys without one are dimensionless (ratios, correlations, R², s², p, counts;\n\
         # qp_argmin_difference is the largest relative difference of the QP and iterative C1, C2). Keys\n\
         # named by the model: [axle.<axle>.parameters] B [1/rad], C, E [-], D [N], F0 [N] (force offset),\n\
         # c_p [N/m²], mu [-];\n\
         # [brush.params] r_f [m], c_z [N/m], c_p [N/m²], mu, contact_scale [-].\n\
         # [<section>.joint]: std_dev[i] is in the unit of the key parameters[i] names; correlation is a\n\
         # symmetric matrix with 1 on the diagonal (edit both halves); the draws of `eigen` use it.\n\
         # vdyn refuses to overwrite a file edited since it wrote it ([meta] content_sha256).\n"
    )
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

/// The sections of a fit file, in the order of [`FitFile`].
const SECTIONS: &[&str] = &[
    "meta",
    "vehicle",
    "cornering",
    "yaw_inertia",
    "relaxation",
    "brush",
    "axle",
    "roll",
];

const HASH_KEY: &str = "content_sha256 = ";
const HASH_BLANK: &str = "content_sha256 = \"\"";

/// SHA-256 (hex) of a fit file's text with the value of its first `content_sha256 = "…"`
/// line blanked; None when the text has no such line.
pub fn content_hash(text: &str) -> Option<String> {
    let start = text
        .match_indices(HASH_KEY)
        .map(|(i, _)| i)
        .find(|&i| i == 0 || text.as_bytes()[i - 1] == b'\n')?;
    let value = start + HASH_KEY.len();
    let rest = text[value..].strip_prefix('"')?;
    let end = value + 1 + rest.find('"')? + 1;
    let blanked = format!("{}{}{}", &text[..start], HASH_BLANK, &text[end..]);
    Some(format!("{:x}", Sha256::digest(blanked.as_bytes())))
}

/// The hash a fit file's text declares in `content_sha256`.
pub fn declared_hash(table: &toml::Table) -> Option<&str> {
    table.get("meta")?.get("content_sha256")?.as_str()
}

/// How a fit file on disk stands for a rewrite.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TextOrigin {
    /// Its text is what vdyn wrote (the hash matches).
    AsWritten,
    /// Its text differs from what vdyn wrote: edited since.
    Edited,
    /// Written by an older vdyn that kept no hash (schema 4): taken as written.
    Unhashed,
}

/// Parses a fit file's text: schema 6 as it is, schemas 4 and 5 migrated
/// ([`crate::io::fitfile_migrate`]); anything else refused with the fix. Then the values are
/// checked ([`FitFile::check`], the one validation hook).
fn parse(path: &Path, text: &str) -> Result<FitFile> {
    parse_with_origin(path, text).map(|(f, _)| f)
}

/// A fit file's text parsed and checked, with where that text comes from ([`TextOrigin`]: as vdyn
/// wrote it, edited since, or from a schema without a hash), read from its
/// `[meta] content_sha256`.
pub fn parse_with_origin(path: &Path, text: &str) -> Result<(FitFile, TextOrigin)> {
    let keep =
        "move it away to keep it (e.g. to <case>.toml.kept), then re-run the `vdyn fit` commands";
    if text.trim().is_empty() {
        return Err(Error::file(
            path,
            "empty file",
            "re-run the `vdyn fit` commands that write it (or delete the file)",
        ));
    }
    let mut table: toml::Table = crate::io::config::parse_toml(path, text)?;
    let version = match table.get("meta").map(|m| m.get("schema_version")) {
        None => {
            return Err(Error::file(
                path,
                "no [meta] table: vdyn cannot tell which schema the file has",
                format!(
                    "restore [meta] (schema_version = {SCHEMA_VERSION}, case = \"…\"), or {keep}"
                ),
            ))
        }
        Some(None) => {
            return Err(Error::file(
                path,
                "[meta] has no schema_version: vdyn cannot tell which schema the file has",
                format!("restore schema_version = {SCHEMA_VERSION} in [meta], or {keep}"),
            ))
        }
        Some(Some(v)) => v.as_integer().ok_or_else(|| {
            Error::file(
                path,
                format!("[meta] schema_version = {v} is not an integer"),
                format!("restore schema_version = {SCHEMA_VERSION}, or {keep}"),
            )
        })?,
    };
    if let Some(unknown) = table.keys().find(|k| !SECTIONS.contains(&k.as_str())) {
        return Err(Error::file(
            path,
            format!("unknown section [{unknown}] (this vdyn knows [{}])", SECTIONS.join("], [")),
            "remove it or rename it to a known section; vdyn does not rewrite a file it cannot fully read",
        ));
    }
    // A schema 5 file keeps its hash: one edited since vdyn wrote it is migrated for use
    // but, like an edited file of this schema, not rewritten.
    let hashed = |table: &toml::Table| match declared_hash(table) {
        Some(h) if content_hash(text).as_deref() == Some(h) => TextOrigin::AsWritten,
        _ => TextOrigin::Edited,
    };
    let migrated = version != SCHEMA_VERSION as i64;
    let provenance = if version == SCHEMA_VERSION as i64 {
        hashed(&table)
    } else if (crate::io::fitfile_migrate::FROM as i64..SCHEMA_VERSION as i64).contains(&version) {
        let origin = match hashed(&table) {
            TextOrigin::Edited if version >= 5 => TextOrigin::Edited,
            _ => TextOrigin::Unhashed,
        };
        crate::io::fitfile_migrate::migrate(path, &mut table, version)?;
        origin
    } else if version > SCHEMA_VERSION as i64 {
        return Err(Error::file(
            path,
            format!("[meta] schema_version = {version}: written by a newer vdyn (this one reads schema {} to {SCHEMA_VERSION})", crate::io::fitfile_migrate::FROM),
            "use that newer vdyn, or move the file away (vdyn does not rewrite a file it cannot fully read)",
        ));
    } else {
        return Err(Error::file(
            path,
            format!("[meta] schema_version = {version}: too old to migrate (this vdyn migrates {} to {SCHEMA_VERSION})", crate::io::fitfile_migrate::FROM),
            keep,
        ));
    };
    let f: FitFile = if migrated {
        crate::io::config::parse_toml(path, &migrated_text(&table)?).map_err(|e| match e {
            // The line numbers are those of the migrated text: name the key, not the line.
            Error::Input { what, todo, .. } => Error::file(
                path,
                format!(
                    "schema {version} file, migrated to {SCHEMA_VERSION}: {}",
                    what.split_once(" (")
                        .map_or(what.as_str(), |(_, rest)| rest)
                        .trim_start_matches('(')
                        .replacen("):", ":", 1)
                ),
                todo,
            ),
            other => other,
        })?
    } else {
        crate::io::config::parse_toml(path, text)?
    };
    f.check(path)?;
    Ok((f, provenance))
}

/// A table as TOML text, for the typed parse (which names the key at fault).
fn migrated_text(table: &toml::Table) -> Result<String> {
    toml::to_string(table).map_err(|e| Error::Internal(format!("fit file: {e}")))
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
            pos("vehicle.mass_kg", v.mass)?;
            pos("vehicle.a_m", v.a)?;
            pos("vehicle.b_m", v.b)?;
            pos("vehicle.wheelbase_m", v.wheelbase)?;
            pos("vehicle.steering_ratio", v.steering_ratio)?;
        }
        if let Some(c) = &self.cornering {
            pos("cornering.c1_n_per_rad.value", c.c1.value)?;
            pos("cornering.c2_n_per_rad.value", c.c2.value)?;
        }
        if let Some(y) = &self.yaw_inertia {
            pos("yaw_inertia.izz_kgm2.value", y.izz.value)?;
        }
        if let Some(r) = &self.relaxation {
            pos("relaxation.izz_kgm2.value", r.izz.value)?;
            pos("relaxation.k_n_per_m.value", r.k.value)?;
        }
        crate::io::fitcheck::check(self, path)
    }
}

/// SHA-256 of a file, hex, read in blocks ([`crate::io::mat::sha256_hex`]).
pub fn sha256(path: &Path) -> Result<String> {
    crate::io::mat::sha256_hex(path)
}

/// The lock of a fit file's read-modify-write ([`crate::io::lock`]): `<case>.toml.lock`
/// beside it, never followed through a symbolic link.
fn lock(path: &Path) -> Result<crate::io::lock::Lock> {
    let lp = path.with_extension("toml.lock");
    let d = lp
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    crate::io::lock::create_folder(d, "--fits-dir")?;
    crate::io::lock::acquire(&lp, path, Duration::from_secs(60))
}

/// One update of a fit file: the sections to set and the inputs to record.
#[derive(Clone, Debug)]
struct Update {
    path: PathBuf,
    case: String,
    inputs: Vec<(String, String)>,
    sections: Vec<Section>,
}

/// The updates of the open transaction ([`Transaction`]), None when none is open.
static PENDING: Mutex<Option<Vec<Update>>> = Mutex::new(None);

fn pending() -> std::sync::MutexGuard<'static, Option<Vec<Update>>> {
    PENDING.lock().unwrap_or_else(|p| p.into_inner())
}

/// The fit-file writes of one command, held back until [`Transaction::commit`]: while one
/// is open, [`update`] checks that the file may be rewritten and returns the merged file,
/// but writes nothing, so that a command writes its results first and its fit files last,
/// and a command that fails before the commit leaves every fit file as it was. Dropping
/// the transaction without a commit discards the updates. The `vdyn` binary opens one
/// around every command; a library caller without one writes at once.
#[derive(Debug)]
pub struct Transaction {
    _private: (),
}

impl Transaction {
    /// Opens the transaction (one per process at a time; a second discards the first's
    /// updates).
    pub fn begin() -> Self {
        *pending() = Some(Vec::new());
        Transaction { _private: () }
    }

    /// Writes the held updates, one fit file after the other (each atomically, under its
    /// lock, re-read and re-checked so that a concurrent `vdyn fit` of another section is
    /// kept); returns the files written.
    pub fn commit(self) -> Result<Vec<PathBuf>> {
        let updates = pending().take().unwrap_or_default();
        let mut paths: Vec<PathBuf> = Vec::new();
        for u in &updates {
            if !paths.contains(&u.path) {
                paths.push(u.path.clone());
            }
        }
        for p in &paths {
            let mine: Vec<&Update> = updates.iter().filter(|u| &u.path == p).collect();
            write_updates(p, &mine)?;
        }
        Ok(paths)
    }
}

impl Drop for Transaction {
    fn drop(&mut self) {
        *pending() = None;
    }
}

/// The file on disk as a rewrite may start from: absent (a new file), as vdyn wrote it, or
/// a schema 4 file migrated; anything vdyn cannot fully read, or a file edited since vdyn
/// wrote it, is refused with the fix.
fn base_for_rewrite(path: &Path, case: &str) -> Result<FitFile> {
    if std::fs::symlink_metadata(path).is_err() {
        return Ok(FitFile::new(case));
    }
    let text = read_text(path)?;
    let (f, provenance) = parse_with_origin(path, &text)?;
    if provenance == TextOrigin::Edited {
        return Err(Error::file(
            path,
            "edited since vdyn wrote it ([meta] content_sha256 does not match its text): vdyn does not overwrite it",
            format!("keep your edit under another name (mv {0} {0}.edited) or delete the file, then run the command again", path.display()),
        ));
    }
    if f.meta.case != case {
        return Err(Error::file(
            path,
            format!(
                "[meta] case = \"{}\" but this is the fit file of case '{case}'",
                f.meta.case
            ),
            "move the file away or correct [meta] case, then run the command again",
        ));
    }
    Ok(f)
}

fn apply(f: &mut FitFile, u: &Update) {
    f.meta.schema_version = SCHEMA_VERSION;
    f.meta.case = u.case.clone();
    f.meta.vdyn_version = env!("CARGO_PKG_VERSION").into();
    for (name, hash) in &u.inputs {
        f.meta.inputs.insert(name.clone(), hash.clone());
    }
    for s in &u.sections {
        f.set(s.clone());
    }
}

fn write_updates(path: &Path, updates: &[&Update]) -> Result<FitFile> {
    let Some(first) = updates.first() else {
        return Err(Error::Internal("fit file: no update".into()));
    };
    let _lock = lock(path)?;
    let mut f = base_for_rewrite(path, &first.case)?;
    for u in updates {
        apply(&mut f, u);
    }
    crate::io::atomic::write_str(path, &f.to_toml()?)?;
    Ok(f)
}

/// Replaces the given sections of the fit file (creating it if needed), keeping the others,
/// and records `inputs` (file name → SHA-256) in `[meta]`. The file on disk must be one vdyn
/// can fully read (schema 5, or schema 4, migrated with every section kept) and must not
/// have been edited since vdyn wrote it; otherwise this is an error that names the file,
/// and nothing is written. Inside a [`Transaction`] the write waits for its commit.
pub fn update(
    path: &Path,
    case: &str,
    inputs: &[(String, String)],
    sections: Vec<Section>,
) -> Result<FitFile> {
    crate::io::names::check(&path.display().to_string(), "case", case)?;
    let u = Update {
        path: path.to_path_buf(),
        case: case.into(),
        inputs: inputs.to_vec(),
        sections,
    };
    let mut guard = pending();
    if let Some(held) = guard.as_mut() {
        let mut f = base_for_rewrite(path, case)?;
        for earlier in held.iter().filter(|e| e.path == path) {
            apply(&mut f, earlier);
        }
        apply(&mut f, &u);
        held.push(u);
        return Ok(f);
    }
    drop(guard);
    write_updates(path, &[&u])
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
