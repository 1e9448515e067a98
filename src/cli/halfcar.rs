//! `vdyn halfcar ...` and `vdyn road psd`: exercise part 1.

use super::{Globals, Output};
use crate::error::{Error, Result};
use crate::io::config::HalfCarParams;
use crate::model::halfcar::{out, HalfCar};
use crate::plot;
use crate::ride::{self, StepTest};
use crate::road;
use serde_json::json;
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
        /// Forward speed [m/s].
        #[arg(long, default_value_t = 10.0)]
        speed: f64,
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

fn car(g: &Globals, preload: bool) -> Result<HalfCar> {
    Ok(HalfCar::new(
        HalfCarParams::load(&g.data_dir.join("halfcar.toml"))?,
        preload,
    ))
}

fn positive(opt: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::input(
            opt,
            format!("{v} must be a positive number"),
            "give a positive value",
        ))
    }
}

/// Item 1a text and JSON.
pub fn params_text(c: &HalfCar) -> (String, serde_json::Value) {
    let s = c.statics();
    let mut t = String::new();
    let _ = writeln!(
        t,
        "1a  sprung mass of the half car m_s = {:.1} kg (front {:.1} + rear {:.1} kg)",
        s.m_s, s.sprung_front, s.sprung_rear
    );
    let _ = writeln!(
        t,
        "    CG to front axle a = {:.4} m, to rear axle b = {:.4} m (L = {} m)",
        s.a, s.b, c.p.wheelbase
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
    (t, serde_json::to_value(s).unwrap_or_default())
}

/// Runs `vdyn halfcar`.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let dir = g.results_dir.join("halfcar");
    match a.what {
        What::Params => {
            let (text, json) = params_text(&car(g, true)?);
            Ok(Output { text, json })
        }
        What::Flat {
            no_preload,
            duration,
        } => {
            positive("--duration", duration)?;
            let c = car(g, !no_preload)?;
            let (text, json, fig) = flat_run(&c, duration);
            fig.save(&dir)?;
            Ok(Output { text, json })
        }
        What::Step {
            height,
            at,
            speed,
            linear,
        } => {
            positive("--speed", speed)?;
            positive("--at", at)?;
            if !height.is_finite() {
                return Err(Error::input(
                    "--height",
                    "not a finite number",
                    "e.g. --height 0.1",
                ));
            }
            let c = car(g, true)?;
            let (text, json, fig) = step_run(&c, height, at, speed, linear);
            fig.save(&dir)?;
            Ok(Output { text, json })
        }
        What::Road {
            road: f,
            speed,
            length,
        } => {
            positive("--speed", speed)?;
            positive("--length", length)?;
            let path = f.unwrap_or_else(|| g.data_dir.join("mroad.mat"));
            let r = road::load(&path)?;
            let c = car(g, true)?;
            let (text, json, figs) =
                road_run(&c, &r, speed / 3.6, length, &path.display().to_string())?;
            for f in figs {
                f.save(&dir)?;
            }
            Ok(Output { text, json })
        }
        What::Modes => {
            let c = car(g, true)?;
            let (text, json) = modes_text(&c);
            Ok(Output { text, json })
        }
        What::Optimise {
            road: f,
            speed,
            limit,
        } => {
            positive("--speed", speed)?;
            positive("--limit", limit)?;
            let path = f.unwrap_or_else(|| g.data_dir.join("mroad.mat"));
            let r = road::load(&path)?;
            let c = car(g, true)?;
            let o = ride::optimise_dampers(
                &c,
                &r.x,
                &r.left,
                speed / 3.6,
                500.0f64.min(r.x[r.x.len() - 1] - r.x[0] - c.p.wheelbase),
                2e-3,
                limit,
            )?;
            let mut text = String::new();
            for (name, p) in [("halfcar.toml", &o.baseline), ("optimum", &o.best)] {
                let _ = writeln!(text, "  {name:<13} front {:>7.0} N s/m, rear {:>7.0} N s/m: a_w {:.4} m/s², tyre-load RMS/static {:.1}% / {:.1}%", p.damper_front, p.damper_rear, p.comfort_aw, 100.0 * p.tyre_load_front, 100.0 * p.tyre_load_rear);
            }
            let _ = writeln!(
                text,
                "  Nelder-Mead (argmin), {} iterations; limit {:.0}%, 2 ms steps",
                o.evaluations,
                100.0 * limit
            );
            plot::halfcar::tradeoff(&o).save(&dir)?;
            Ok(Output {
                text,
                json: serde_json::to_value(&o).unwrap_or_default(),
            })
        }
    }
}

/// Item 1d.
pub fn flat_run(c: &HalfCar, duration: f64) -> (String, serde_json::Value, plot::Figure) {
    let tr = ride::flat(c, duration, 1e-3);
    let s = c.statics();
    let last = |o: usize| *tr.ch(o).last().unwrap_or(&f64::NAN);
    let maxacc = [out::ACC_CG, out::ACC_PITCH, out::ACC_U1, out::ACC_U2]
        .iter()
        .map(|o| tr.ch(*o).iter().fold(0.0f64, |m, v| m.max(v.abs())))
        .fold(0.0, f64::max);
    let mut t = String::new();
    if c.preload {
        let _ = writeln!(
            t,
            "1d  flat road with preload: largest acceleration {maxacc:.3e} (nothing moves)"
        );
    } else {
        let _ = writeln!(
            t,
            "1d  flat road without preload: the car settles under gravity ({duration} s)"
        );
        let _ = writeln!(t, "    {:<28} {:>12} {:>12}", "", "simulated", "hand calc.");
        for (name, sim, hand) in [
            (
                "front spring deflection [mm]",
                last(out::DEF_S1),
                s.spring_deflection_front,
            ),
            (
                "rear spring deflection [mm]",
                last(out::DEF_S2),
                s.spring_deflection_rear,
            ),
            (
                "front tyre deflection [mm]",
                last(out::DEF_T1),
                s.tyre_deflection_front,
            ),
            (
                "rear tyre deflection [mm]",
                last(out::DEF_T2),
                s.tyre_deflection_rear,
            ),
            ("CG position [mm]", last(out::Z_CG), s.z_cg),
        ] {
            let _ = writeln!(t, "    {name:<28} {:>12.3} {:>12.3}", 1e3 * sim, 1e3 * hand);
        }
        let _ = writeln!(t, "    tyre forces settle to {:.1} / {:.1} N = (m_s,i + m_u,i) g; the hand calculation is F = m g, deflection = F/k", last(out::FT1), last(out::FT2));
    }
    let json = json!({
        "preload": c.preload, "max_acceleration": maxacc,
        "settled": {"spring_deflection_front": last(out::DEF_S1), "spring_deflection_rear": last(out::DEF_S2),
            "tyre_deflection_front": last(out::DEF_T1), "tyre_deflection_rear": last(out::DEF_T2),
            "z_cg": last(out::Z_CG), "pitch": last(out::PITCH), "tyre_force_front": last(out::FT1), "tyre_force_rear": last(out::FT2)},
        "hand": s,
    });
    (t, json, plot::halfcar::flat(&tr, c.preload))
}

/// Item 1e.
pub fn step_run(
    c: &HalfCar,
    height: f64,
    at: f64,
    speed: f64,
    linear: bool,
) -> (String, serde_json::Value, plot::Figure) {
    let s = StepTest {
        height,
        at,
        speed,
        duration: (at + c.p.wheelbase) / speed + 2.0,
        dt: 1e-3,
    };
    let (tr, lift) = ride::step(c, &s, !linear, 10);
    let lin = if linear {
        None
    } else {
        Some(ride::step(c, &s, false, 1).0)
    };
    let arr = [s.arrival(0, c.p.wheelbase), s.arrival(1, c.p.wheelbase)];
    // The step reaches a tyre where its force jumps by a sizeable part of k_t·height
    // (the other axle's motion changes it only gradually).
    let jump = 0.25 * c.p.tyre_stiffness * height.abs();
    let first_change = |o: usize| {
        let f = tr.ch(o);
        (1..f.len())
            .find(|&k| (f[k] - f[k - 1]).abs() > jump)
            .map(|k| tr.t[k])
    };
    let peak = |o: usize| tr.ch(o).iter().fold(0.0f64, |m, v| m.max(*v));
    let mut t = String::new();
    let _ = writeln!(
        t,
        "1e  {height} m step at {at} m, {speed} m/s, {} tyre contact",
        if linear {
            "linear (bilateral)"
        } else {
            "unilateral"
        }
    );
    let _ = writeln!(t, "    the step reaches the front tyre at t = {:.3} s (x = {:.2} m), the rear at t = {:.3} s (x = {:.2} m for the front axle): front first", first_change(out::FT1).unwrap_or(f64::NAN), first_change(out::FT1).unwrap_or(f64::NAN) * speed, first_change(out::FT2).unwrap_or(f64::NAN), first_change(out::FT2).unwrap_or(f64::NAN) * speed);
    let _ = writeln!(
        t,
        "    peak tyre forces {:.0} N front, {:.0} N rear",
        peak(out::FT1),
        peak(out::FT2)
    );
    if lift.is_empty() {
        let _ = writeln!(t, "    no lift-off");
    }
    for l in &lift {
        let _ = writeln!(
            t,
            "    {} tyre off the road from {:.3} to {:.3} s ({:.0} ms)",
            ["front", "rear"][l.wheel],
            l.from,
            l.to,
            1e3 * (l.to - l.from)
        );
    }
    let json = json!({
        "height": height, "at": at, "speed": speed, "unilateral": !linear,
        "front_first_change_s": first_change(out::FT1), "rear_first_change_s": first_change(out::FT2),
        "peak_tyre_force_front": peak(out::FT1), "peak_tyre_force_rear": peak(out::FT2),
        "lift_off": lift,
    });
    (t, json, plot::halfcar::step(&tr, lin.as_ref(), arr, height))
}

/// Items 1g and 1h.
pub fn road_run(
    c: &HalfCar,
    r: &road::Road,
    speed: f64,
    length: f64,
    what: &str,
) -> Result<(String, serde_json::Value, Vec<plot::Figure>)> {
    let tr = ride::road_ride(c, &r.x, &r.left, speed, length, 1e-3, what)?;
    let (table, aw) = ride::ride_table(c, &tr);
    let mut t = String::new();
    let _ = writeln!(
        t,
        "1g  ride over the left track of {what}: {:.0} km/h, {length} m, 1 ms output ({} samples)",
        speed * 3.6,
        tr.t.len()
    );
    let _ = writeln!(
        t,
        "    {:<34} {:>12} {:>12} {:>9}",
        "signal (dynamic part)", "peak", "RMS", "peak/RMS"
    );
    for row in &table {
        let _ = writeln!(
            t,
            "    {:<34} {:>12.4} {:>12.4} {:>9.2}   {}",
            row.signal, row.peak, row.rms, row.crest, row.unit
        );
    }
    let _ = writeln!(
        t,
        "    ISO 2631-1 Wk-weighted RMS of the body CG acceleration a_w = {aw:.4} m/s²"
    );
    let modes = ride::modes(c);
    let (heave, pitch) = ride::wheelbase_filter(speed, c.p.wheelbase, 30.0);
    let (f, ps) = ride::spectra(&tr, 4096)?;
    let _ = writeln!(
        t,
        "1h  spectra (Welch, 4096-point Hann, {:.3} Hz bins): modes {}",
        f[1],
        modes
            .iter()
            .map(|m| format!("{} {:.2} Hz", m.name, m.damped_hz))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        t,
        "    wheelbase filtering at {:.1} km/h: heave input cancels at {} Hz, pitch input at {} Hz",
        speed * 3.6,
        heave
            .iter()
            .map(|v| format!("{v:.2}"))
            .collect::<Vec<_>>()
            .join(", "),
        pitch
            .iter()
            .map(|v| format!("{v:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let st = c.statics();
    let figs = vec![
        plot::halfcar::ride(&tr, st.tyre_preload_front, st.tyre_preload_rear),
        plot::halfcar::spectra(&f, &ps, &modes, &heave, &pitch, 30.0),
    ];
    let json = json!({"speed_kmh": speed * 3.6, "length_m": length, "samples": tr.t.len(), "table": table, "wk_rms": aw,
        "modes": modes, "heave_notches_hz": heave, "pitch_notches_hz": pitch, "psd_bin_hz": f[1]});
    Ok((t, json, figs))
}

/// Modes text.
pub fn modes_text(c: &HalfCar) -> (String, serde_json::Value) {
    let ms = ride::modes(c);
    let mut t = String::from("    mode              undamped [Hz]  damped [Hz]  damping ratio   shape (z_s, θ·L/2, z_u1, z_u2)\n");
    for m in &ms {
        let l = c.p.wheelbase / 2.0;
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
    (t, serde_json::to_value(&ms).unwrap_or_default())
}

/// Item 1f.
pub fn road_psd_run(path: &std::path::Path) -> Result<(String, serde_json::Value, plot::Figure)> {
    let r = road::load(path)?;
    let tracks = vec![
        road::analyse("left", &r.left, r.dx)?,
        road::analyse("right", &r.right, r.dx)?,
    ];
    let mut t = format!(
        "1f  road {}: {:.1} m at {} m spacing\n",
        path.display(),
        r.x[r.x.len() - 1] - r.x[0],
        r.dx
    );
    for tr in &tracks {
        let _ = writeln!(t, "    {:<5} slope {:+.3} ± {:.3} (95%, 1/3-octave bands {}-{} cycles/m): waviness {:.2}; Gd(n0) = {:.1}e-6 m³ → ISO 8608 class {}; IRI {:.2} m/km; RMS {:.2} mm",
            tr.track, tr.slope.slope, tr.slope.slope_ci95, road::BAND.0, road::BAND.1, -tr.slope.slope, tr.gd_n0 * 1e6, tr.class, tr.iri, tr.rms * 1e3);
    }
    let shows = tracks
        .iter()
        .all(|tr| (tr.slope.slope + 2.0).abs() <= tr.slope.slope_ci95.max(0.1));
    let _ = writeln!(
        t,
        "    the −2 slope {} (interval or ±0.1 around −2)",
        if shows { "shows" } else { "does not show" }
    );
    let fig = plot::halfcar::road_psd(&tracks);
    Ok((
        t,
        json!({"tracks": tracks, "minus_two_slope": shows, "band_cycles_per_m": road::BAND}),
        fig,
    ))
}

/// Runs `vdyn road`.
pub fn road_exec(g: &Globals, a: RoadArgs) -> Result<Output> {
    match a.what {
        RoadWhat::Psd { file } => {
            let path = file.unwrap_or_else(|| g.data_dir.join("mroad.mat"));
            let (text, json, fig) = road_psd_run(&path)?;
            fig.save(&g.results_dir.join("halfcar"))?;
            Ok(Output { text, json })
        }
    }
}
