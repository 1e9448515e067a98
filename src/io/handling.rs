//! Handling measurement files (the data contract of DESIGN.md), read into validated channels.
//!
//! Channels: `t` [s], `vx` [m/s], `ay` [m/s²], `r` [rad/s], `delta_s` (steering-WHEEL angle)
//! [rad], and for the steady-state file `beta` [rad] and `run` (1..K, 0 = transient); an
//! optional `roll` [rad] (body roll angle, positive right side down) in any file. Signs
//! follow ISO 8855 (x forward, y left, z up: a left turn gives positive delta_s, r, ay).
//!
//! Checks, each an error naming the file and the variable: missing variable, not a vector,
//! unequal lengths, too few samples, NaN/Inf (count and first index), time not strictly
//! increasing or not uniform (1% of the median step), and units that look wrong: angles in
//! degrees (|delta_s| above 540° worth of radians — more than any steering wheel turns in
//! these tests — or |beta| or |roll| above 20°), vx in km/h (above 360 km/h as m/s), and r in deg/s,
//! vx in km/h, ay in g or a flipped sign found from the kinematics a_y ≈ vx·r where the car
//! corners (the factor between them names the unit). Each message names the likely unit and
//! the `[channels]` scale that fixes it.

use crate::error::{Error, Result};
use crate::io::config::ChannelSpec;
use crate::io::mat::{self, dims_text, MatContents};
pub use crate::measurement::{ChannelSummary, HandlingData};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Fewest samples any handling file may have.
pub const MIN_SAMPLES: usize = 16;
/// Largest plausible |delta_s| in radians (1.5 steering-wheel turns = 540°).
pub const MAX_STEERING_RAD: f64 = 3.0 * std::f64::consts::PI;
/// Largest plausible |beta| in radians (20°: more than a car slides in these tests; β in
/// degrees passes it already at 0.35°).
pub const MAX_BETA_RAD: f64 = 0.35;
/// Largest plausible |roll| in radians (20°: more than a car rolls; a roll angle in degrees
/// passes it at 0.35°, a few tenths of a g).
pub const MAX_ROLL_RAD: f64 = 0.35;
/// Metres per international foot: a lateral acceleration logged in ft/s² is this times too
/// large a number.
const M_PER_FT: f64 = 0.3048;
/// Largest plausible |a_y| [m/s²] (about 3 g: more than any road car's tyres give; a
/// racing car on slicks reaches 2–3 g with downforce).
pub const MAX_LATERAL_ACCELERATION: f64 = 30.0;
/// Lowest sample rate of a handling record [Hz]: the fits resolve yaw dynamics of 1–3 Hz,
/// which need at least a few samples per period.
pub const MIN_SAMPLE_RATE: f64 = 10.0;
/// Largest plausible forward speed [m/s] (360 km/h).
pub const MAX_SPEED: f64 = 100.0;

/// The units a channel is commonly recorded in by mistake, as the factor by which r·vx then
/// differs from a_y (kinematics: a_y = vx·(r + β̇) ≈ vx·r wherever the car corners steadily),
/// with the fix.
const UNIT_SUSPECTS: [(f64, &str, &str); 7] = [
    (
        crate::units::DEG_PER_RAD,
        "r looks like deg/s",
        "convert r to rad/s, or set [channels] r = { name = \"r\", scale = 0.017453292519943295 }",
    ),
    (
        crate::units::KMH_PER_MS,
        "vx looks like km/h",
        "convert vx to m/s, or set [channels] vx = { name = \"vx\", scale = 0.2777777777777778 }",
    ),
    (
        crate::units::KMH_PER_MS * crate::units::DEG_PER_RAD,
        "r looks like deg/s and vx like km/h",
        "set [channels] r = { name = \"r\", scale = 0.017453292519943295 } and vx = { name = \"vx\", scale = 0.2777777777777778 }",
    ),
    (
        crate::units::G_STANDARD,
        "ay looks like g",
        "convert ay to m/s², or set [channels] ay = { name = \"ay\", scale = 9.80665 }",
    ),
    (
        M_PER_FT,
        "ay looks like ft/s²",
        "convert ay to m/s², or set [channels] ay = { name = \"ay\", scale = 0.3048 }",
    ),
    (
        0.001,
        "ay looks like mm/s² (a logger's integer counts)",
        "convert ay to m/s², or set [channels] ay = { name = \"ay\", scale = 0.001 }",
    ),
    (
        -1.0,
        "ay and r have opposite signs: one of them does not follow ISO 8855 (y left, z up)",
        "flip the sign of the wrong one, e.g. [channels] ay = { name = \"ay\", scale = -1.0 }",
    ),
];

/// The least-squares factor k of r·vx ≈ k·a_y over the samples that corner (|a_y| above a
/// fifth of its peak), in any units; None when the record does not corner clearly (r·vx and
/// a_y correlate by less than 0.9 in magnitude, as on a straight or in noise, or one of them
/// is constant to within rounding: variance below 1e-12 of its mean square).
pub fn kinematic_ratio(vx: &[f64], ay: &[f64], r: &[f64]) -> Option<f64> {
    let s = Scan::of(ay);
    kinematic_ratio_of(vx, ay, r, s.sum / ay.len() as f64, s.peak())
}

/// [`kinematic_ratio`] given a_y's mean and peak magnitude: one pass over the three
/// channels together, r·vx never stored. Its sums are shifted by the first r·vx (and a_y
/// centred on its mean), so that they do not cancel when r·vx has a large mean.
fn kinematic_ratio_of(vx: &[f64], ay: &[f64], r: &[f64], ma: f64, peak: f64) -> Option<f64> {
    let n = ay.len().min(r.len()).min(vx.len());
    if n < 10 {
        return None;
    }
    let c = r[0] * vx[0];
    let (mut sb, mut sbb, mut sa, mut saa, mut sab) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut num, mut den, mut k) = (0.0, 0.0, 0usize);
    for ((a, r), v) in ay.iter().zip(r).zip(vx) {
        let rv = r * v;
        let (da, db) = (a - ma, rv - c);
        sa += da;
        sb += db;
        saa += da * da;
        sbb += db * db;
        sab += da * db;
        if a.abs() > 0.2 * peak {
            num += rv * a;
            den += a * a;
            k += 1;
        }
    }
    let nf = n as f64;
    let (saa, sbb, sab) = (saa - sa * sa / nf, sbb - sb * sb / nf, sab - sa * sb / nf);
    let mr = c + sb / nf;
    // A constant signal varies only by rounding: its correlation is noise.
    let varies = |ss: f64, m: f64| ss > 1e-12 * (nf * m * m + ss);
    if !(varies(saa, ma) && varies(sbb, mr)) || (sab / (saa * sbb).sqrt()).abs() < 0.9 {
        return None;
    }
    (k >= 10 && den > 0.0).then(|| num / den)
}

/// What one pass over a channel finds: its non-finite values (how many, the first), its
/// range, its sum.
#[derive(Clone, Copy, Debug)]
struct Scan {
    bad: usize,
    first_bad: Option<usize>,
    min: f64,
    max: f64,
    sum: f64,
}

impl Scan {
    fn of(x: &[f64]) -> Scan {
        let mut s = Scan {
            bad: 0,
            first_bad: None,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            sum: 0.0,
        };
        for (i, &v) in x.iter().enumerate() {
            if !v.is_finite() {
                s.bad += 1;
                s.first_bad.get_or_insert(i);
            }
            s.min = s.min.min(v);
            s.max = s.max.max(v);
            s.sum += v;
        }
        s
    }

    /// The largest magnitude (0 for no samples).
    fn peak(&self) -> f64 {
        0.0f64.max(-self.min).max(self.max)
    }
}

/// Which file of the test programme: decides the required channels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FileKind {
    /// `steady_state_circular_<case>.mat`: needs beta and run.
    SteadyState,
    /// The dynamic tests: t, vx, ay, r, delta_s.
    Dynamic,
}

/// Reads a handling file with an optional channel mapping.
pub fn load(
    path: &Path,
    kind: FileKind,
    map: &BTreeMap<String, ChannelSpec>,
) -> Result<HandlingData> {
    let contents = mat::read(path)?;
    from_owned(contents, kind, map)
}

fn channel(
    c: &mut MatContents,
    name: &str,
    map: &BTreeMap<String, ChannelSpec>,
) -> Result<Option<Vec<f64>>> {
    let (var, scale) = match map.get(name) {
        Some(s) => (s.name().to_string(), s.scale()),
        None => (name.to_string(), 1.0),
    };
    // The variable itself, or the field of the file's one struct of channels.
    let Some(var) = c.resolve(&var)? else {
        return Ok(None);
    };
    let a = c.get(&var)?;
    if a.dims.contains(&0) {
        return Err(Error::file(
            &c.path,
            format!("variable '{var}' is empty ({})", dims_text(&a.dims)),
            "save the channel's samples, or leave the variable out if it is optional",
        ));
    }
    if !a.is_vector() {
        return Err(Error::file(
            &c.path,
            format!("variable '{var}' is {}, not a vector", dims_text(&a.dims)),
            "save each channel as an N×1 vector",
        ));
    }
    if a.data.is_empty() && a.dims.iter().all(|d| *d > 0) {
        return Err(Error::file(
            &c.path,
            format!("variable '{var}' is mapped to two channels"),
            "map each channel of [channels] to its own variable",
        ));
    }
    // The channel takes the decoded numbers over instead of copying them.
    let mut v = c.take(&var).unwrap_or_default();
    if scale != 1.0 {
        v.iter_mut().for_each(|x| *x *= scale);
    }
    Ok(Some(v))
}

fn require(
    c: &mut MatContents,
    name: &str,
    map: &BTreeMap<String, ChannelSpec>,
    why: &str,
) -> Result<Vec<f64>> {
    match channel(c, name, map)? {
        Some(v) => Ok(v),
        None => {
            let var = map.get(name).map_or(name, |s| s.name());
            let todo = match c.similar(var) {
                Some(near) => format!("did you mean '{near}'? Map it in vehicle.toml: [channels] {name} = {{ name = \"{near}\" }}"),
                None => "add it, or map another variable to it in the [channels] table of vehicle.toml".into(),
            };
            Err(Error::file(
                &c.path,
                format!(
                    "required variable '{var}' ({why}) missing (the file has: {})",
                    mat::describe(&c.vars)
                ),
                todo,
            ))
        }
    }
}

/// Validates the contents of a handling file (a copy of them: see [`from_owned`]).
pub fn from_contents(
    c: &MatContents,
    kind: FileKind,
    map: &BTreeMap<String, ChannelSpec>,
) -> Result<HandlingData> {
    from_owned(c.clone(), kind, map)
}

/// Validates the contents of a handling file, taking its channels over without a copy.
pub fn from_owned(
    c: MatContents,
    kind: FileKind,
    map: &BTreeMap<String, ChannelSpec>,
) -> Result<HandlingData> {
    validate(c, kind, map).map(|v| v.data)
}

/// A validated record with what its validation pass found on the way.
#[derive(Clone, Debug)]
pub struct Validated {
    /// The record.
    pub data: HandlingData,
    /// Range and mean of every channel present, in the order of
    /// [`HandlingData::channels`], from the same pass that checks the values are finite.
    pub channels: Vec<ChannelSummary>,
    /// The number of distinct runs (values ≥ 1) of a steady-state record, from the pass
    /// that checks the run index.
    pub runs: Option<usize>,
}

/// Validates the contents of a handling file as [`from_owned`] does, taking its channels
/// over without a copy, and keeps the channel summaries and run count its passes find (no
/// further pass over the data is needed for them).
pub fn validate(
    mut c: MatContents,
    kind: FileKind,
    map: &BTreeMap<String, ChannelSpec>,
) -> Result<Validated> {
    let c = &mut c;
    let path = c.path.clone();
    let path = &path;
    let t = require(c, "t", map, "time, s")?;
    let vx = require(c, "vx", map, "forward speed, m/s")?;
    let ay = require(c, "ay", map, "lateral acceleration, m/s²")?;
    let r = require(c, "r", map, "yaw velocity, rad/s")?;
    let delta_s = require(c, "delta_s", map, "steering-wheel angle, rad")?;
    let (beta, run) = match kind {
        FileKind::SteadyState => (
            Some(require(
                c,
                "beta",
                map,
                "side-slip angle, rad; needed for the steady-state fit",
            )?),
            Some(require(c, "run", map, "run index, 0 = transient")?),
        ),
        FileKind::Dynamic => (channel(c, "beta", map)?, None),
    };
    let roll = channel(c, "roll", map)?;
    let n = t.len();
    let mut all: Vec<(&str, &Vec<f64>)> = vec![
        ("t", &t),
        ("vx", &vx),
        ("ay", &ay),
        ("r", &r),
        ("delta_s", &delta_s),
    ];
    if let Some(b) = &beta {
        all.push(("beta", b));
    }
    if let Some(x) = &run {
        all.push(("run", x));
    }
    if let Some(x) = &roll {
        all.push(("roll", x));
    }
    for (name, x) in &all {
        if x.len() != n {
            return Err(Error::file(
                path,
                format!("channel '{name}' has {} samples but t has {n}", x.len()),
                "all channels must be sampled together; save vectors of equal length",
            ));
        }
    }
    if n < MIN_SAMPLES {
        return Err(Error::file(
            path,
            format!("only {n} samples (at least {MIN_SAMPLES} needed)"),
            "use a longer record",
        ));
    }
    // One pass over each channel: non-finite values, range and sum together.
    let scans: Vec<Scan> = all.iter().map(|(_, x)| Scan::of(x)).collect();
    for ((name, _), s) in all.iter().zip(&scans) {
        if let Some(first) = s.first_bad {
            return Err(Error::file(
                path,
                format!(
                    "channel '{name}' has {} NaN/Inf values (first at sample {}, t index from 1)",
                    s.bad,
                    first + 1
                ),
                "remove or interpolate the gaps before fitting",
            ));
        }
    }
    let peak = |name: &str| {
        all.iter()
            .zip(&scans)
            .find(|((n, _), _)| *n == name)
            .map(|(_, s)| s.peak())
    };
    let fs = check_time(path, &t)?;
    check_rate(path, fs)?;
    let runs = match &run {
        Some(x) => Some(check_run(path, x)?),
        None => None,
    };
    let peaks = Peaks {
        delta_s: peak("delta_s").unwrap_or(0.0),
        beta: peak("beta"),
        roll: peak("roll"),
        vx: peak("vx").unwrap_or(0.0),
        ay: peak("ay").unwrap_or(0.0),
    };
    check_ranges(path, &peaks)?;
    check_kinematics(path, &vx, &ay, &r, scans[2].sum / n as f64, peaks.ay)?;
    let channels = all
        .iter()
        .zip(&scans)
        .map(|((name, _), s)| ChannelSummary::new(name, s.min, s.max, s.sum, n))
        .collect();
    Ok(Validated {
        data: HandlingData {
            path: path.clone(),
            t,
            vx,
            ay,
            r,
            delta_s,
            beta,
            run,
            roll,
            fs,
        },
        channels,
        runs,
    })
}

/// The sample rate against [`MIN_SAMPLE_RATE`]: a rate of 0.01–10 Hz with t counting whole
/// steps of 1–100 is t in milliseconds.
fn check_rate(path: &Path, fs: f64) -> Result<()> {
    if fs >= MIN_SAMPLE_RATE {
        return Ok(());
    }
    let step = 1.0 / fs;
    if (1000.0 * fs) >= MIN_SAMPLE_RATE && (1.0..=100.0).contains(&step) {
        return Err(Error::file(
            path,
            format!("t steps by {step} (a sample rate of {fs:.3} Hz in seconds): t looks like milliseconds"),
            "convert t to seconds, or set [channels] t = { name = \"t\", scale = 0.001 }",
        ));
    }
    Err(Error::file(
        path,
        format!("sample rate {fs:.3} Hz, below the {MIN_SAMPLE_RATE} Hz the handling fits need"),
        "record at 10 Hz or more (100 Hz is usual), or check the unit of t (seconds)",
    ))
}

/// The steady-state run index: whole numbers, none negative, at least one run marked;
/// returns the number of distinct runs (values ≥ 1, to the nearest whole number). The pass
/// keeps the value of each stretch of equal marked values (a few dozen in a test
/// programme), and the distinct ones are counted among those.
fn check_run(path: &Path, run: &[f64]) -> Result<usize> {
    let todo = "number the steady-state runs 1..K and the transients between them 0";
    let (mut fraction, mut negative, mut marked) = (None, None, false);
    let mut stretches: Vec<f64> = Vec::new();
    for (i, v) in run.iter().enumerate() {
        if *v >= 1.0 && stretches.last() != Some(&v.round()) {
            stretches.push(v.round());
        }
        if (v - v.round()).abs() > 1e-9 {
            fraction.get_or_insert(i);
        }
        if *v < 0.0 {
            negative.get_or_insert(i);
        }
        marked |= *v > 0.0;
    }
    if let Some(i) = fraction {
        return Err(Error::file(
            path,
            format!(
                "run holds non-integer values (first at sample {}: {})",
                i + 1,
                run[i]
            ),
            todo,
        ));
    }
    if let Some(i) = negative {
        return Err(Error::file(
            path,
            format!(
                "run holds negative values (first at sample {}: {})",
                i + 1,
                run[i]
            ),
            todo,
        ));
    }
    if !marked {
        return Err(Error::file(
            path,
            "run is 0 everywhere: no steady-state run is marked",
            todo,
        ));
    }
    stretches.sort_unstable_by(f64::total_cmp);
    stretches.dedup();
    Ok(stretches.len())
}

/// The largest magnitudes of the channels the range checks need.
struct Peaks {
    delta_s: f64,
    beta: Option<f64>,
    roll: Option<f64>,
    vx: f64,
    ay: f64,
}

/// Angles in degrees and vx in km/h, from each channel's largest magnitude.
fn check_ranges(path: &Path, p: &Peaks) -> Result<()> {
    let max_steer = p.delta_s;
    if max_steer > MAX_STEERING_RAD {
        return Err(Error::file(
            path,
            format!(
                "delta_s reaches {max_steer:.3}, which as radians is more than 540° of steering wheel: it looks like degrees"
            ),
            "convert to radians, or set [channels] delta_s = { name = \"delta_s\", scale = 0.017453292519943295 } in vehicle.toml",
        ));
    }
    if let Some(mb) = p.beta {
        if mb > MAX_BETA_RAD {
            return Err(Error::file(
                path,
                format!("beta reaches {mb:.3}, which as radians is more than a car slides in these tests (20°): it looks like degrees"),
                "convert to radians, or set [channels] beta = { name = \"beta\", scale = 0.017453292519943295 }",
            ));
        }
    }
    if let Some(mr) = p.roll {
        if mr > MAX_ROLL_RAD {
            return Err(Error::file(
                path,
                format!("roll reaches {mr:.3}, which as radians is more than a car rolls (20°): it looks like degrees"),
                "convert to radians, or set [channels] roll = { name = \"roll\", scale = 0.017453292519943295 }",
            ));
        }
    }
    let max_vx = p.vx;
    if max_vx > MAX_SPEED {
        return Err(Error::file(
            path,
            format!("vx reaches {max_vx:.1}, which as m/s is more than 360 km/h: it looks like km/h"),
            "convert vx to m/s, or set [channels] vx = { name = \"vx\", scale = 0.2777777777777778 }",
        ));
    }
    Ok(())
}

/// The channels against each other: a wrong unit of r, vx or ay shows as a factor between
/// r·vx and a_y (refused, naming the unit when the factor is a known one), and a_y above
/// [`MAX_LATERAL_ACCELERATION`] is refused even where the kinematics say nothing (no
/// clear cornering), with the unit its size suggests.
fn check_kinematics(
    path: &Path,
    vx: &[f64],
    ay: &[f64],
    r: &[f64],
    ay_mean: f64,
    peak: f64,
) -> Result<()> {
    if let Some(k) = kinematic_ratio_of(vx, ay, r, ay_mean, peak) {
        if !(0.6..=1.6).contains(&k) {
            let suspect = UNIT_SUSPECTS
                .iter()
                .find(|(f, _, _)| (k / f - 1.0).abs() < 0.25 && k * f > 0.0);
            return Err(match suspect {
                Some((_, what, fix)) => Error::file(
                    path,
                    format!("r·vx is {k:.3} times ay where the car corners (1 in SI units): {what}"),
                    *fix,
                ),
                None => Error::file(
                    path,
                    format!("r·vx is {k:.3} times ay where the car corners (1 in SI units), a factor no common unit mistake explains"),
                    format!("check the units of r (rad/s), vx (m/s) and ay (m/s²); a [channels] scale converts the wrong one, e.g. ay = {{ name = \"ay\", scale = {k:.6} }}"),
                ),
            });
        }
    }
    if peak > MAX_LATERAL_ACCELERATION {
        // mm/s² makes the numbers 1000 times, ft/s² 3.28 times too large.
        let (unit, scale) = if peak * 0.001 <= MAX_LATERAL_ACCELERATION && peak > 300.0 {
            ("mm/s² (a logger's integer counts)", 0.001)
        } else if peak * M_PER_FT <= MAX_LATERAL_ACCELERATION {
            ("ft/s²", M_PER_FT)
        } else {
            ("another unit than m/s²", 1.0 / peak)
        };
        return Err(Error::file(
            path,
            format!("peak |ay| {peak:.1}, which as m/s² is more than {MAX_LATERAL_ACCELERATION} m/s² (3 g): it looks like {unit}"),
            format!("convert ay to m/s², or set [channels] ay = {{ name = \"ay\", scale = {scale} }}"),
        ));
    }
    Ok(())
}

/// Checks time is strictly increasing and uniform (every step within 1% of the median
/// step); returns the sample rate [Hz], 1 / the median step. One pass over the steps finds
/// the first that does not increase and the smallest and largest; the median is the exact
/// middle step ([`middle_step`]), found without a copy of the steps, and the record is
/// uniform when the smallest and largest steps are within 1% of it.
pub fn check_time(path: &Path, t: &[f64]) -> Result<f64> {
    if t.len() < 2 {
        return Err(Error::file(
            path,
            format!("only {} samples: no time step", t.len()),
            "use a longer record",
        ));
    }
    let (mut first_bad, mut lo, mut hi) = (None, f64::INFINITY, f64::NEG_INFINITY);
    for (i, w) in t.windows(2).enumerate() {
        let d = w[1] - w[0];
        if d <= 0.0 {
            first_bad.get_or_insert(i);
        }
        lo = lo.min(d);
        hi = hi.max(d);
    }
    if let Some(i) = first_bad {
        return Err(Error::file(
            path,
            format!(
                "time is not increasing at sample {} (t = {} then {})",
                i + 2,
                t[i],
                t[i + 1]
            ),
            "sort the record by time or remove repeated samples",
        ));
    }
    let median = middle_step(t);
    let off = |d: f64| (d - median).abs() > 0.01 * median;
    if off(lo) || off(hi) {
        // Only a refused record is passed over again, for the first step that is off.
        let i = t.windows(2).position(|w| off(w[1] - w[0])).unwrap_or(0);
        return Err(Error::file(
            path,
            format!(
                "time is not uniformly sampled: step {} s at sample {} against the usual {} s (a gap or a jitter)",
                t[i + 1] - t[i],
                i + 2,
                median
            ),
            "resample the record to a constant rate",
        ));
    }
    Ok(1.0 / median)
}

/// The median step of a strictly increasing t: the step of rank ⌊(n−1)/2⌋ among the n−1
/// steps in ascending order (the upper middle one for an even count), exactly. Positive
/// doubles order as their bit patterns do, so it is selected by radix on the bits, 16 at a
/// time from the top: each of four passes over the steps counts the next 16 bits of those
/// that share the digits found so far, and the count locates the rank. No copy of the
/// steps is made (the counts take 512 KiB).
pub fn middle_step(t: &[f64]) -> f64 {
    let mut rank = (t.len() - 1) / 2;
    let (mut prefix, mut mask) = (0u64, 0u64);
    let mut counts = vec![0usize; 1 << 16];
    for shift in [48u32, 32, 16, 0] {
        counts.fill(0);
        for w in t.windows(2) {
            let b = (w[1] - w[0]).to_bits();
            if b & mask == prefix {
                counts[((b >> shift) & 0xffff) as usize] += 1;
            }
        }
        let mut digit = 0u64;
        for (d, &c) in counts.iter().enumerate() {
            if rank < c {
                digit = d as u64;
                break;
            }
            rank -= c;
        }
        prefix |= digit << shift;
        mask |= 0xffff << shift;
    }
    f64::from_bits(prefix)
}
