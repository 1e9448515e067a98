//! `vdyn halfcar ...` and `vdyn road psd`: exercise part 1.

use super::{to_json, Globals, Output};
use crate::error::Result;
use crate::io::road;
use crate::model::halfcar::modes::HalfCarMode;
use crate::plot;
use crate::study::ride::{
    self, DamperOptions, DamperStudy, FlatStudy, RideOptions, RideStudy, RoadPsdStudy,
    StaticsStudy, StepOptions, StepStudy,
};
use std::fmt::Write;
use std::path::PathBuf;

/// Arguments of `vdyn halfcar`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub what: What,
}

/// The half-car commands.
#[derive(clap::Subcommand, Debug)]
pub enum What {
    /// 1a: sprung mass, CG location, static loads and the preloads of springs and tyres.
    Params,
    /// 1d: flat road from the undeflected geometry. With preload (default) nothing moves;
    /// with --no-preload the body settles to its static deflection.
    Flat {
        /// Springs and tyres start at their free length.
        #[arg(long)]
        no_preload: bool,
        /// Duration [s].
        #[arg(long, default_value_t = 10.0)]
        duration: f64,
    },
    /// 1e: a road step, front axle first; unilateral tyre contact (Fz ≥ 0) unless --linear.
    Step {
        /// Step height [m].
        #[arg(long, default_value_t = 0.1)]
        height: f64,
        /// Distance to the step [m].
        #[arg(long, default_value_t = 20.0)]
        at: f64,
        /// Forward speed [km/h], as in every other command (before vdyn 0.2 this flag alone
        /// took m/s). Default 36 km/h.
        #[arg(long)]
        speed: Option<f64>,
        /// Run the unconstrained linear model (tyres may pull the road).
        #[arg(long)]
        linear: bool,
    },
    /// 1g-1h: the ride over the measured left track with 1 ms output: peak/RMS table and
    /// acceleration spectra.
    Road {
        /// Road file (MAT, variable mroad N×3).
        #[arg(long)]
        road: Option<PathBuf>,
        /// Speed [km/h].
        #[arg(long, default_value_t = 80.0)]
        speed: f64,
        /// Length [m].
        #[arg(long, default_value_t = 500.0)]
        length: f64,
    },
    /// Natural frequencies, damping ratios and mode shapes.
    Modes,
    /// Front/rear damping minimising the Wk-weighted body acceleration on the measured road,
    /// with dynamic tyre-load RMS ≤ 30% of static load.
    Optimise {
        /// Road file.
        #[arg(long)]
        road: Option<PathBuf>,
        /// Speed [km/h].
        #[arg(long, default_value_t = 80.0)]
        speed: f64,
        /// Tyre-load limit (dynamic RMS / static).
        #[arg(long, default_value_t = 0.3)]
        limit: f64,
    },
}

/// Arguments of `vdyn road`.
#[derive(clap::Args, Debug)]
pub struct RoadArgs {
    #[command(subcommand)]
    pub what: RoadWhat,
}

/// The road commands.
#[derive(clap::Subcommand, Debug)]
pub enum RoadWhat {
    /// 1f: spatial PSD of both tracks, the fitted slope (waviness) with its interval,
    /// Gd(n0 = 0.1 cycles/m), the ISO 8608 class and the IRI.
    Psd {
        /// Road file (default <data-dir>/mroad.mat).
        file: Option<PathBuf>,
    },
}

/// Item 1a text.
pub fn params_text(st: &StaticsStudy) -> String {
    let s = &st.statics;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "1a  sprung mass of the half car m_s = {:.1} kg (front {:.1} + rear {:.1} kg)",
        s.m_s, s.sprung_front, s.sprung_rear
    );
    let _ = writeln!(
        t,
        "    CG to front axle a = {:.4} m, to rear axle b = {:.4} m (L = {} m)",
        s.a, s.b, st.params.wheelbase
    );
    let _ = writeln!(t, "    static loads / preloads: springs front {:.1} N, rear {:.1} N; tyres front {:.1} N, rear {:.1} N", s.spring_preload_front, s.spring_preload_rear, s.tyre_preload_front, s.tyre_preload_rear);
    let _ = writeln!(
        t,
        "    static deflections without preload: springs {:.2} / {:.2} mm, tyres {:.2} / {:.2} mm",
        1e3 * s.spring_deflection_front,
        1e3 * s.spring_deflection_rear,
        1e3 * s.tyre_deflection_front,
        1e3 * s.tyre_deflection_rear
    );
    let _ = writeln!(
        t,
        "    settled body: CG {:.2} mm, pitch {:.4} deg (nose down +)",
        1e3 * s.z_cg,
        s.pitch.to_degrees()
    );
    t
}

/// Item 1d text.
pub fn flat_text(f: &FlatStudy) -> String {
    let mut t = String::new();
    if f.preload {
        let _ = writeln!(
            t,
            "1d  flat road with preload: largest acceleration {}",
            crate::study::wording::largest_acceleration(f.max_acceleration)
        );
        return t;
    }
    let _ = writeln!(
        t,
        "1d  flat road without preload: the car settles under gravity ({} s)",
        f.duration
    );
    let _ = writeln!(t, "    {:<28} {:>12} {:>12}", "", "simulated", "hand calc.");
    let (s, h) = (&f.settled, &f.hand);
    for (name, sim, hand) in [
        (
            "front spring deflection [mm]",
            s.spring_deflection_front,
            h.spring_deflection_front,
        ),
        (
            "rear spring deflection [mm]",
            s.spring_deflection_rear,
            h.spring_deflection_rear,
        ),
        (
            "front tyre deflection [mm]",
            s.tyre_deflection_front,
            h.tyre_deflection_front,
        ),
        (
            "rear tyre deflection [mm]",
            s.tyre_deflection_rear,
            h.tyre_deflection_rear,
        ),
        ("CG position [mm]", s.z_cg, h.z_cg),
    ] {
        let _ = writeln!(t, "    {name:<28} {:>12.3} {:>12.3}", 1e3 * sim, 1e3 * hand);
    }
    let _ = writeln!(t, "    tyre forces settle to {:.1} / {:.1} N = (m_s,i + m_u,i) g; the hand calculation is F = m g, deflection = F/k", s.tyre_force_front, s.tyre_force_rear);
    t
}

/// Item 1e text.
pub fn step_text(s: &StepStudy) -> String {
    let o = &s.options;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "1e  {} m step at {} m, {} km/h ({:.2} m/s), {} tyre contact",
        o.height,
        o.at,
        o.speed_kmh,
        crate::units::kmh_to_ms(o.speed_kmh),
        if o.unilateral {
            "unilateral"
        } else {
            "linear (bilateral)"
        }
    );
    let f = |x: Option<f64>| x.unwrap_or(f64::NAN);
    let _ = writeln!(t, "    the step reaches the front tyre at t = {:.3} s (x = {:.2} m), the rear at t = {:.3} s (x = {:.2} m for the front axle): {}",
        f(s.front_first_change_s), crate::units::kmh_to_ms(f(s.front_first_change_s) * o.speed_kmh), f(s.rear_first_change_s), crate::units::kmh_to_ms(f(s.rear_first_change_s) * o.speed_kmh),
        if s.front_first { "front first" } else { "not front first" });
    let _ = writeln!(
        t,
        "    peak tyre forces {:.0} N front, {:.0} N rear",
        s.peak_tyre_force_front, s.peak_tyre_force_rear
    );
    if s.lift_off.is_empty() {
        let _ = writeln!(t, "    no lift-off");
    }
    for l in &s.lift_off {
        let _ = writeln!(
            t,
            "    {} tyre off the road from {:.3} to {:.3} s ({:.0} ms)",
            ["front", "rear"][l.wheel],
            l.from,
            l.to,
            1e3 * (l.to - l.from)
        );
    }
    t
}

/// Items 1g-1h text.
pub fn ride_text(r: &RideStudy) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "1g  ride over the left track of {}: {:.0} km/h, {} m, 1 ms output ({} samples)",
        r.file, r.options.speed_kmh, r.options.length_m, r.samples
    );
    let _ = writeln!(
        t,
        "    {:<34} {:>12} {:>12} {:>9}",
        "signal (dynamic part)", "peak", "RMS", "peak/RMS"
    );
    for row in &r.table {
        let _ = writeln!(
            t,
            "    {:<34} {:>12} {:>12} {:>9.2}   {}",
            row.signal,
            crate::report::text::sig(row.peak, 4),
            crate::report::text::sig(row.rms, 4),
            row.crest,
            row.unit
        );
    }
    let _ = writeln!(
        t,
        "    ISO 2631-1 Wk-weighted RMS of the body CG acceleration a_w = {:.4} m/s²",
        r.wk_rms
    );
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        t,
        "1h  spectra (Welch, {}-point Hann, {:.3} Hz bins): modes {}",
        r.psd_segment,
        r.psd_bin_hz,
        r.modes
            .iter()
            .map(|m| format!("{} {:.2} Hz", m.name, m.damped_hz))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        t,
        "    wheelbase filtering at {:.1} km/h: heave input cancels at {} Hz, pitch input at {} Hz",
        r.options.speed_kmh,
        list(&r.heave_notches_hz),
        list(&r.pitch_notches_hz)
    );
    let sp = &r.spectra;
    let _ = writeln!(
        t,
        "    measured: peaks CG {:.2} Hz, pitch {:.2} Hz (below {:.2} Hz), front unsprung {:.2} Hz, rear {:.2} Hz; at the first cancellation the CG spectrum is {:.0}% and the pitch spectrum {:.0}% of their level 15% to either side",
        sp.peak_hz[0],
        sp.peak_hz[1],
        sp.band_split_hz,
        sp.peak_hz[2],
        sp.peak_hz[3],
        100.0 * sp.notch_depth[0],
        100.0 * sp.notch_depth[1]
    );
    t
}

/// Modes text.
pub fn modes_text(ms: &[HalfCarMode], wheelbase: f64) -> String {
    let mut t = String::from("    mode              undamped [Hz]  damped [Hz]  damping ratio   shape (z_s, θ·L/2, z_u1, z_u2)\n");
    for m in ms {
        let l = wheelbase / 2.0;
        let _ = writeln!(
            t,
            "    {:<17} {:>13.3} {:>12.3} {:>14.3}   ({:+.3}, {:+.3}, {:+.3}, {:+.3})",
            m.name,
            m.undamped_hz,
            m.damped_hz,
            m.damping_ratio,
            m.shape[0],
            m.shape[1] * l,
            m.shape[2],
            m.shape[3]
        );
    }
    t
}

/// Item 1f text.
pub fn road_psd_text(r: &RoadPsdStudy) -> String {
    let mut t = format!(
        "1f  road {}: {:.1} m at {} m spacing\n",
        r.file, r.length_m, r.spacing_m
    );
    let (b0, b1) = r.band_cycles_per_m;
    for (tr, w) in r.tracks.iter().zip(&r.minus_two_slope) {
        let _ = writeln!(t, "    {:<5} slope {:+.3} ± {:.3} (95%, 1/3-octave bands {b0}-{b1} cycles/m): waviness {:.2}; Gd(n0) = {:.1}·10⁻⁶ m³ → ISO 8608 class {}; IRI {:.2} m/km; RMS {:.2} mm; {}",
            tr.track, tr.slope.slope, tr.slope.slope_ci95, -tr.slope.slope, tr.gd_n0 * 1e6, tr.class, tr.iri, tr.rms * 1e3, w.phrase());
    }
    let _ = writeln!(t, "    {}", crate::study::verdict::Waviness::rule());
    t
}

/// Damper optimisation text.
pub fn dampers_text(d: &DamperStudy) -> String {
    let o = &d.optimum;
    let mut text = String::new();
    for (name, p) in [("halfcar.toml", &o.baseline), ("optimum", &o.best)] {
        let _ = writeln!(text, "  {name:<13} front {:>7.0} N s/m, rear {:>7.0} N s/m: a_w {:.4} m/s², tyre-load RMS/static {:.1}% / {:.1}%", p.damper_front, p.damper_rear, p.comfort_aw, 100.0 * p.tyre_load_front, 100.0 * p.tyre_load_rear);
    }
    let _ = writeln!(
        text,
        "  Nelder-Mead (argmin), {} iterations; limit {:.0}%, {} ms steps, {:.0} m of road",
        o.evaluations,
        100.0 * d.options.limit,
        1e3 * d.options.step_s,
        d.length_used_m
    );
    let _ = writeln!(
        text,
        "  a_w here is from the optimisation's {} ms steps: at the {} ms step of `vdyn halfcar road` the dampers of halfcar.toml give a_w {:.4} m/s² ({:+.2}%, the step's discretisation)",
        1e3 * d.options.step_s,
        1e3 * crate::study::ride::OUTPUT_STEP,
        d.baseline_aw_ride_step,
        crate::study::percent_change(o.baseline.comfort_aw, d.baseline_aw_ride_step)
    );
    for w in &d.warnings {
        let _ = writeln!(text, "  warning: {w}");
    }
    text
}

/// Runs `vdyn halfcar`.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let folder = g.folder();
    let dir = g.results_dir.join("halfcar");
    let road_of = |f: Option<PathBuf>| {
        let path = f.unwrap_or_else(|| folder.road_path());
        road::load(&path).map(|r| (r, path.display().to_string()))
    };
    match a.what {
        What::Params => {
            let s = ride::statics(&folder.halfcar()?);
            Ok(Output {
                text: params_text(&s),
                json: to_json(&s.statics)?,
            })
        }
        What::Flat {
            no_preload,
            duration,
        } => {
            let s = ride::flat(&folder.halfcar()?, !no_preload, duration)?;
            plot::halfcar::flat(&s.trace, s.preload).save(&dir, g.png)?;
            Ok(Output {
                text: flat_text(&s),
                json: to_json(&s)?,
            })
        }
        What::Step {
            height,
            at,
            speed,
            linear,
        } => {
            let o = StepOptions {
                height,
                at,
                speed_kmh: speed.unwrap_or(StepOptions::default().speed_kmh),
                unilateral: !linear,
            };
            let s = ride::step(&folder.halfcar()?, o)?;
            if let Some(v) = speed {
                eprintln!("note: halfcar step --speed is in km/h since vdyn 0.2, as in every other command (it was m/s): {v} km/h = {:.2} m/s", crate::units::kmh_to_ms(v));
            }
            plot::halfcar::step(&s.trace, s.linear.as_ref(), s.arrival_expected_s, height)
                .save(&dir, g.png)?;
            Ok(Output {
                text: step_text(&s),
                json: to_json(&s)?,
            })
        }
        What::Road {
            road: f,
            speed,
            length,
        } => {
            let o = RideOptions {
                speed_kmh: speed,
                length_m: length,
            };
            let p = folder.halfcar()?;
            let (r, name) = road_of(f)?;
            let s = ride::ride(&p, &r, &name, o)?;
            plot::halfcar::ride(&s.trace, s.static_tyre_load[0], s.static_tyre_load[1])
                .save(&dir, g.png)?;
            plot::halfcar::spectra(
                &s.psd_f,
                &s.psd,
                &s.modes,
                &s.heave_notches_hz,
                &s.pitch_notches_hz,
                ride::SPECTRA_F_MAX,
            )
            .save(&dir, g.png)?;
            Ok(Output {
                text: ride_text(&s),
                json: to_json(&s)?,
            })
        }
        What::Modes => {
            let p = folder.halfcar()?;
            let ms = ride::half_car_modes(&p)?;
            Ok(Output {
                text: modes_text(&ms, p.wheelbase),
                json: to_json(&ms)?,
            })
        }
        What::Optimise {
            road: f,
            speed,
            limit,
        } => {
            let o = DamperOptions {
                speed_kmh: speed,
                limit,
                ..DamperOptions::default()
            };
            let p = folder.halfcar()?;
            let (r, _) = road_of(f)?;
            let d = ride::dampers(&p, &r, o)?;
            plot::halfcar::tradeoff(&d.optimum).save(&dir, g.png)?;
            Ok(Output {
                text: dampers_text(&d),
                json: to_json(&d)?,
            })
        }
    }
}

/// Runs `vdyn road`.
pub fn road_exec(g: &Globals, a: RoadArgs) -> Result<Output> {
    match a.what {
        RoadWhat::Psd { file } => {
            let path = file.unwrap_or_else(|| g.folder().road_path());
            let r = road::load(&path)?;
            let s = ride::road_psd(&r, &path.display().to_string())?;
            plot::halfcar::road_psd(&s.tracks).save(&g.results_dir.join("halfcar"), g.png)?;
            Ok(Output {
                text: road_psd_text(&s),
                json: to_json(&s)?,
            })
        }
    }
}
