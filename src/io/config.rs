//! Typed, validated configuration files: `vehicle.toml`, `halfcar.toml`, `brush.toml`.
//!
//! Every file is read as a regular file through a bounded reader ([`crate::io::input`]),
//! with unknown keys refused (a typo must not silently fall back to a default, also inside
//! a `[channels]` entry), every physical quantity checked against its plausible range
//! ([`crate::plausible`]), and every error names the file, the key, the value and its range.

use crate::error::{Error, Result};
use crate::plausible;
use indexmap::IndexMap;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

pub use crate::model::brush::BrushParams;
pub use crate::model::halfcar::HalfCarParams;
pub use crate::model::single_track::VehicleCase;
use crate::model::single_track_roll::{GivenSource, RollGiven, DEFAULT_ROLL_GYRATION};

/// Reads and deserialises a TOML file; errors name the file and the line.
pub fn load_toml<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let text = read_text(path)?;
    parse_toml(path, &text)
}

/// The text of a configuration file, read as a regular file through a reader bounded by
/// [`MAX_TOML_BYTES`]; errors name the file.
pub fn read_text(path: &Path) -> Result<String> {
    read_toml_text(
        path,
        "file not found",
        "check the path (or --data-dir / --fits-dir)",
    )
}

/// [`read_text`] with the words of a missing file (`missing`, `todo`) chosen by the caller.
pub fn read_toml_text(path: &Path, missing: &str, todo: &str) -> Result<String> {
    use crate::io::input::{self, ReadError};
    let bytes = input::read_bounded(path, MAX_TOML_BYTES).map_err(|e| match e {
        ReadError::Io(e) if e.kind() == std::io::ErrorKind::NotFound => {
            Error::file(path, missing, todo)
        }
        ReadError::Io(e) => Error::file(
            path,
            format!("cannot read file ({e})"),
            "check its permissions",
        ),
        ReadError::NotRegular(kind) => {
            Error::file(path, input::not_regular_text(kind), input::NOT_REGULAR_TODO)
        }
        ReadError::TooLarge { at_least } => too_large(path, at_least),
    })?;
    String::from_utf8(bytes).map_err(|e| {
        Error::file(
            path,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
            "save it as UTF-8 text",
        )
    })
}

fn too_large(path: &Path, bytes: u64) -> Error {
    Error::file(
        path,
        format!(
            "{} is too large for a configuration file (at most {})",
            crate::io::mat::bytes_text(bytes),
            crate::io::mat::bytes_text(MAX_TOML_BYTES)
        ),
        "check that it is the right file",
    )
}

/// Largest configuration or fit file vdyn reads [bytes]: a real one is a few kilobytes.
pub const MAX_TOML_BYTES: u64 = 4 << 20;

/// Refuses a TOML file larger than [`MAX_TOML_BYTES`] before reading it (by its metadata:
/// [`read_text`] does not rely on it).
pub fn check_size(path: &Path) -> Result<()> {
    match std::fs::metadata(path) {
        Ok(m) if m.len() > MAX_TOML_BYTES => Err(too_large(path, m.len())),
        _ => Ok(()),
    }
}

/// Deserialises TOML text; `path` names it in errors.
pub fn parse_toml<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        // The line number and the line itself, so that the key at fault is named.
        let line = e
            .span()
            .map(|s| {
                let start = s.start.min(text.len());
                let n = text[..start].lines().count().max(1);
                let from = text[..start].rfind('\n').map_or(0, |i| i + 1);
                let to = text[from..].find('\n').map_or(text.len(), |i| from + i);
                let l = text.get(from..to).unwrap_or("").trim();
                if l.is_empty() || l.chars().count() > 80 {
                    format!("line {n}: ")
                } else {
                    format!("line {n} ({l}): ")
                }
            })
            .unwrap_or_default();
        let msg = e.message().replace('\n', " ");
        Error::file(
            path,
            format!("{line}{msg}"),
            "fix the key or value (units are SI)",
        )
    })
}

/// Checks that `value` is finite and > 0.
pub fn positive(path: &Path, key: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::file(
            path,
            format!("{key} = {value} must be a positive finite number"),
            "correct it (SI units: kg, m, N/m, N s/m, kg m²)",
        ))
    }
}

/// The part 2 vehicle: `data/vehicle.toml`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// Geometry and steering.
    pub vehicle: VehicleSection,
    /// Load cases by name (`unloaded`, `loaded`, ...), in the order of the file: every
    /// command and the report list them in that order.
    pub cases: IndexMap<String, CaseMasses>,
    /// Optional mapping of channel names to the variables of the user's files.
    #[serde(default)]
    pub channels: BTreeMap<String, ChannelSpec>,
    /// Optional limits on what one measurement file may make vdyn read.
    #[serde(default)]
    pub limits: Option<LimitsSection>,
    /// Optional m_s, h, I_xx of the single-track roll model, for every case.
    #[serde(default)]
    pub roll: Option<RollTable>,
    /// Optional two-track geometry of the small-signal stiffness, for every case.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geometry: Option<crate::io::geometry::GeometryTable>,
    /// Optional mounting of the sensors: positions, body-fixed or levelled, delays.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensors: Option<crate::io::sensors::SensorsTable>,
}

/// `[roll]` of vehicle.toml, or `[cases.<name>.roll]` for one case (each key optional; a
/// case's keys take precedence over `[roll]`'s, which take precedence over the defaults of
/// [`RollGiven::defaults`]).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RollTable {
    /// Sprung share of the case's mass m_s/m, in (0, 1] [-].
    pub sprung_mass_share: Option<f64>,
    /// Roll arm h: sprung CG above the roll axis [m].
    pub h: Option<f64>,
    /// Roll inertia of the sprung mass about the roll axis [kg m²].
    pub ixx: Option<f64>,
}

impl RollTable {
    fn validate(&self, path: &Path, table: &str) -> Result<()> {
        let src = path.display().to_string();
        if let Some(h) = self.h {
            plausible::ROLL_ARM.check(&src, &format!("{table}.h"), h)?;
        }
        if let Some(i) = self.ixx {
            plausible::ROLL_INERTIA.check(&src, &format!("{table}.ixx"), i)?;
        }
        if let Some(s) = self.sprung_mass_share {
            plausible::SPRUNG_SHARE.check_or(
                &src,
                &format!("{table}.sprung_mass_share"),
                s,
                "give the sprung mass as a share of the case's mass",
            )?;
        }
        Ok(())
    }
}

/// `[limits]` of vehicle.toml (each key optional; the command line's `--max-input` and
/// `--max-samples` take precedence).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// Largest number of bytes one MAT file may hold or inflate to.
    pub max_input_bytes: Option<u64>,
    /// Largest number of elements of one variable.
    pub max_samples: Option<u64>,
}

/// `[vehicle]` of vehicle.toml.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSection {
    /// Wheelbase l [m].
    pub wheelbase: f64,
    /// Steering ratio i_s: delta_s = i_s · delta (front wheel) [-].
    pub steering_ratio: f64,
}

/// `[cases.<name>]` of vehicle.toml: axle masses from the scales.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CaseMasses {
    /// Mass on the front axle [kg].
    pub front_axle_mass: f64,
    /// Mass on the rear axle [kg].
    pub rear_axle_mass: f64,
    /// Optional roll quantities of this case.
    #[serde(default)]
    pub roll: Option<RollTable>,
    /// Optional two-track geometry of this case (over `[geometry]`, key by key).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geometry: Option<crate::io::geometry::GeometryTable>,
}

/// One entry of `[channels]`: a variable name, or a name with a scale factor that converts
/// the stored values to SI (`{ name = "SWA_deg", scale = 0.017453292519943295 }`). A key
/// other than `name` and `scale` (a typo such as `scal`) is refused, never ignored.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged, try_from = "RawChannel")]
pub enum ChannelSpec {
    /// Another variable name, SI units.
    Name(String),
    /// A variable name and the factor to multiply its values by.
    Scaled {
        /// Variable name in the file.
        name: String,
        /// Factor to SI units (1 when not given).
        scale: f64,
    },
}

/// A `[channels]` entry as written, before its keys are checked.
#[derive(Deserialize)]
#[serde(untagged)]
enum RawChannel {
    Name(String),
    Table(BTreeMap<String, toml::Value>),
}

impl TryFrom<RawChannel> for ChannelSpec {
    type Error = String;
    fn try_from(raw: RawChannel) -> std::result::Result<Self, String> {
        let mut t = match raw {
            RawChannel::Name(n) => return Ok(ChannelSpec::Name(n)),
            RawChannel::Table(t) => t,
        };
        if let Some(k) = t.keys().find(|k| !["name", "scale"].contains(&k.as_str())) {
            return Err(format!(
                "unknown key `{}` in a [channels] entry: its keys are `name` and `scale`",
                k.escape_debug()
            ));
        }
        let name = match t.remove("name") {
            Some(toml::Value::String(n)) => n,
            Some(v) => return Err(format!("`name` = {v} is not a string")),
            None => return Err("a [channels] entry needs `name` (the variable's name)".into()),
        };
        let scale = match t.remove("scale") {
            None => one(),
            Some(toml::Value::Float(f)) => f,
            Some(toml::Value::Integer(i)) => i as f64,
            Some(v) => return Err(format!("`scale` = {v} is not a number")),
        };
        Ok(ChannelSpec::Scaled { name, scale })
    }
}

fn one() -> f64 {
    1.0
}

impl ChannelSpec {
    /// Variable name in the file.
    pub fn name(&self) -> &str {
        match self {
            ChannelSpec::Name(n) => n,
            ChannelSpec::Scaled { name, .. } => name,
        }
    }
    /// Scale factor to SI.
    pub fn scale(&self) -> f64 {
        match self {
            ChannelSpec::Name(_) => 1.0,
            ChannelSpec::Scaled { scale, .. } => *scale,
        }
    }
}

/// Channel names of the handling data contract.
pub const CHANNELS: [&str; 8] = ["t", "vx", "ay", "r", "delta_s", "beta", "run", "roll"];

impl VehicleFile {
    /// Reads and validates `vehicle.toml`.
    pub fn load(path: &Path) -> Result<Self> {
        let v: VehicleFile = load_toml(path)?;
        v.validate(path)?;
        Ok(v)
    }

    /// Checks every value against its plausible range ([`crate::plausible`]).
    pub fn validate(&self, path: &Path) -> Result<()> {
        let src = path.display().to_string();
        plausible::WHEELBASE.check(&src, "vehicle.wheelbase", self.vehicle.wheelbase)?;
        plausible::STEERING_RATIO.check(
            &src,
            "vehicle.steering_ratio",
            self.vehicle.steering_ratio,
        )?;
        if self.cases.is_empty() {
            return Err(Error::file(
                path,
                "no [cases.<name>] table",
                "add at least one case with front_axle_mass and rear_axle_mass",
            ));
        }
        for (name, c) in &self.cases {
            crate::io::names::check(
                &src,
                &format!("[cases.{}]: case name", name.escape_debug()),
                name,
            )?;
            let key = |k: &str| format!("cases.{name}.{k}");
            plausible::AXLE_MASS.check(&src, &key("front_axle_mass"), c.front_axle_mass)?;
            plausible::AXLE_MASS.check(&src, &key("rear_axle_mass"), c.rear_axle_mass)?;
            plausible::VEHICLE_MASS.check(
                &src,
                &format!("cases.{name}: front_axle_mass + rear_axle_mass"),
                c.front_axle_mass + c.rear_axle_mass,
            )?;
            if let Some(r) = &c.roll {
                r.validate(path, &format!("cases.{name}.roll"))?;
            }
        }
        if let Some(r) = &self.roll {
            r.validate(path, "roll")?;
        }
        if let Some(g) = &self.geometry {
            g.validate(path, "geometry")?;
        }
        for (name, c) in &self.cases {
            if let Some(g) = &c.geometry {
                g.validate(path, &format!("cases.{name}.geometry"))?;
            }
            self.two_track(path, name)?;
        }
        if let Some(t) = &self.sensors {
            let tracks = [self.geometry.as_ref()]
                .into_iter()
                .chain(self.cases.values().map(|c| c.geometry.as_ref()))
                .flatten()
                .flat_map(|g| [g.track_front, g.track_rear])
                .flatten()
                .fold(None, |m: Option<f64>, t| {
                    Some(m.unwrap_or(0.0).max(0.5 * t))
                });
            t.validate(path, self.vehicle.wheelbase, tracks)?;
        }
        for (key, spec) in &self.channels {
            if !CHANNELS.contains(&key.as_str()) {
                return Err(Error::file(
                    path,
                    format!("channels.{key}: unknown channel"),
                    format!("use one of {}", CHANNELS.join(", ")),
                ));
            }
            crate::io::names::check(&src, &format!("channels.{key}: variable"), spec.name())?;
            let s = spec.scale();
            plausible::CHANNEL_SCALE.check_or(
                &src,
                &format!("|channels.{key}.scale|"),
                s.abs(),
                "set the factor that converts the stored values to SI units",
            )?;
        }
        Ok(())
    }

    /// m_s, h and I_xx of case `name` of mass `m` [kg]: the case's `[cases.<name>.roll]`,
    /// else `[roll]`, else the defaults, key by key.
    pub fn roll_given(&self, name: &str, m: f64) -> RollGiven {
        let d = RollGiven::defaults(m);
        let case = self
            .cases
            .get(name)
            .and_then(|c| c.roll)
            .unwrap_or_default();
        let all = self.roll.unwrap_or_default();
        let pick = |c: Option<f64>, a: Option<f64>| c.or(a);
        let share = pick(case.sprung_mass_share, all.sprung_mass_share);
        let h = pick(case.h, all.h);
        let ixx = pick(case.ixx, all.ixx);
        let any = share.is_some() || h.is_some() || ixx.is_some();
        let ms = share.map_or(d.ms, |s| s * m);
        let h = h.unwrap_or(d.h);
        RollGiven {
            ms,
            h,
            ixx: ixx.unwrap_or(ms * (DEFAULT_ROLL_GYRATION.powi(2) + h * h)),
            source: if any {
                GivenSource::VehicleFile
            } else {
                GivenSource::Defaults
            },
        }
    }

    /// The two-track geometry of case `name` ([`crate::io::geometry::two_track`]), None
    /// without a `[geometry]` table.
    pub fn two_track(
        &self,
        path: &Path,
        name: &str,
    ) -> Result<Option<crate::ident::small_signal::TwoTrack>> {
        let veh = self.case(path, name)?;
        let case = self.cases.get(name).and_then(|c| c.geometry.as_ref());
        crate::io::geometry::two_track(path, &veh, self.geometry.as_ref(), case)
    }

    /// The names of the cases, in the order of vehicle.toml.
    pub fn case_names(&self) -> Vec<String> {
        self.cases.keys().cloned().collect()
    }

    /// One case, or an error listing the known ones.
    pub fn case(&self, path: &Path, name: &str) -> Result<VehicleCase> {
        let c = self.cases.get(name).ok_or_else(|| {
            Error::file(
                path,
                format!("unknown case '{name}'"),
                format!("use one of: {}", self.case_names().join(", ")),
            )
        })?;
        Ok(VehicleCase {
            case: name.to_string(),
            wheelbase: self.vehicle.wheelbase,
            steering_ratio: self.vehicle.steering_ratio,
            front_axle_mass: c.front_axle_mass,
            rear_axle_mass: c.rear_axle_mass,
        })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HalfCarFile {
    halfcar: HalfCarParams,
}

/// Reads and validates `halfcar.toml` into the model's parameters.
pub fn load_halfcar(path: &Path) -> Result<HalfCarParams> {
    let f: HalfCarFile = load_toml(path)?;
    validate_halfcar(&f.halfcar, path)?;
    Ok(f.halfcar)
}

/// Checks every half-car value against its plausible range ([`crate::plausible`]),
/// including that the unsprung masses are lighter than the corners.
pub fn validate_halfcar(h: &HalfCarParams, path: &Path) -> Result<()> {
    use crate::plausible::*;
    let src = path.display().to_string();
    let p = |r: &Range, k: &str, v: f64| r.check(&src, &format!("halfcar.{k}"), v);
    p(&WHEELBASE, "wheelbase", h.wheelbase)?;
    p(&CORNER_MASS, "corner_mass_front", h.corner_mass_front)?;
    p(&CORNER_MASS, "corner_mass_rear", h.corner_mass_rear)?;
    p(&PITCH_INERTIA, "pitch_inertia", h.pitch_inertia)?;
    p(&UNSPRUNG_MASS, "unsprung_mass_front", h.unsprung_mass_front)?;
    p(&UNSPRUNG_MASS, "unsprung_mass_rear", h.unsprung_mass_rear)?;
    p(&SPRING_STIFFNESS, "spring_front", h.spring_front)?;
    p(&SPRING_STIFFNESS, "spring_rear", h.spring_rear)?;
    p(&DAMPING, "damper_front", h.damper_front)?;
    p(&DAMPING, "damper_rear", h.damper_rear)?;
    p(&TYRE_VERTICAL_STIFFNESS, "tyre_stiffness", h.tyre_stiffness)?;
    p(&GRAVITY, "gravity", h.gravity)?;
    if h.unsprung_mass_front >= h.corner_mass_front || h.unsprung_mass_rear >= h.corner_mass_rear {
        return Err(Error::file(
            path,
            "an unsprung mass is not lighter than its corner mass",
            "corner masses include the unsprung mass: check halfcar.corner_mass_* and unsprung_mass_*",
        ));
    }
    Ok(())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BrushFile {
    brush: BrushParams,
}

/// Reads and validates `brush.toml` into the model's parameters.
pub fn load_brush(path: &Path) -> Result<BrushParams> {
    let f: BrushFile = load_toml(path)?;
    validate_brush(&f.brush, path)?;
    Ok(f.brush)
}

/// Checks every brush value against its plausible range ([`crate::plausible`]).
pub fn validate_brush(b: &BrushParams, path: &Path) -> Result<()> {
    use crate::plausible::*;
    let src = path.display().to_string();
    TYRE_RADIUS.check(&src, "brush.r_f", b.r_f)?;
    TYRE_VERTICAL_STIFFNESS.check(&src, "brush.c_z", b.c_z)?;
    TREAD_STIFFNESS.check(&src, "brush.c_p", b.c_p)?;
    FRICTION.check(&src, "brush.mu", b.mu)?;
    CONTACT_SCALE.check(&src, "brush.contact_scale", b.contact_scale)
}
