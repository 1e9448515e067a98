//! `vdyn tyre ...`: the brush tyre model (exercise part 3) and `vdyn fit tyre`.

use super::{to_json, Globals, Output};
use crate::error::{Error, Result};
use crate::ident::tyre::Sweep;
use crate::plot;
use crate::study::tyre as study;
use serde::Serialize;
use std::fmt::Write;
use std::path::PathBuf;

/// Arguments of `vdyn tyre`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub what: What,
}

/// The tyre commands.
#[derive(clap::Subcommand, Debug)]
pub enum What {
    /// Contact half-length a(Fz) from the course sheets' empirical relation (3a): a table and
    /// results/tyre/fig_3a_contact_length.
    ContactLength {
        /// Largest load [N].
        #[arg(long, default_value_t = 10_000.0)]
        fz_max: f64,
        /// Load step of the table [N].
        #[arg(long, default_value_t = 1000.0)]
        step: f64,
    },
    /// Evaluate the brush model (3b) at a point or over lists/ranges: each of --kappa,
    /// --alpha (degrees) and --fz takes a value, a list "a,b,c" or a range "start:step:end".
    Brush {
        /// Longitudinal slip κ [-] (−1 = locked wheel).
        #[arg(long, allow_hyphen_values = true, default_value = "0", value_parser = values_parser("--kappa"))]
        kappa: Values,
        /// Side-slip angle α [deg].
        #[arg(long, allow_hyphen_values = true, default_value = "0", value_parser = values_parser("--alpha"))]
        alpha: Values,
        /// Vertical load Fz [N].
        #[arg(long, allow_hyphen_values = true, default_value = "4000", value_parser = values_parser("--fz"))]
        fz: Values,
        /// Print CSV instead of a table.
        #[arg(long, conflicts_with = "json")]
        csv: bool,
    },
    /// The figures of 3a, 3c and 3d into results/tyre/.
    Plots,
}

/// The values of one list-or-range option (one command-line value).
#[derive(Clone, Debug)]
pub struct Values(pub Vec<f64>);

/// A clap value parser of [`parse_values`] for the option `opt`, so that a bad list is a
/// usage error before any file is read.
fn values_parser(
    opt: &'static str,
) -> impl Fn(&str) -> std::result::Result<Values, String> + Clone {
    move |s: &str| parse_values(opt, s).map(Values).map_err(|e| e.to_string())
}

/// Parses "v", "a,b,c" or "start:step:end" (end included within a tenth of a step).
pub fn parse_values(opt: &str, spec: &str) -> Result<Vec<f64>> {
    let bad = |what: String| {
        Error::input(
            opt,
            what,
            "give a number, a list like 0,0.1,0.2 or a range like -1:0.01:1",
        )
    };
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("'{s}' is not a finite number")))
    };
    if spec.contains(':') {
        let parts: Vec<&str> = spec.split(':').collect();
        if parts.len() != 3 {
            return Err(bad(format!("range '{spec}' needs start:step:end")));
        }
        let (a, s, b) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
        if s == 0.0 || (b - a) / s < 0.0 {
            return Err(bad(format!("range '{spec}' is empty (step {s})")));
        }
        // Counted in floating point before anything is allocated: a count past the limit (or
        // one that would overflow an integer) is refused, never wrapped.
        let count = ((b - a) / s + 0.1).floor() + 1.0;
        if !(count.is_finite() && count <= 1e6) {
            return Err(bad(format!(
                "range '{spec}' has {} points (at most 1e6)",
                crate::plausible::num(count)
            )));
        }
        return Ok((0..count as usize).map(|i| a + i as f64 * s).collect());
    }
    spec.split(',').map(num).collect()
}

#[derive(Serialize)]
struct Points<'a> {
    points: &'a [study::BrushPoint],
}

#[derive(Serialize)]
struct Contact<'a> {
    contact_length: &'a [study::ContactRow],
}

#[derive(Serialize)]
struct FigureList {
    figures: Vec<String>,
}

/// Runs `vdyn tyre`.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let dir = g.results_dir.join("tyre");
    match a.what {
        What::ContactLength { fz_max, step } => {
            let p = g.folder().brush()?;
            let c = study::contact_length(&p, fz_max, step)?;
            let rows = c.rows;
            let mut text = String::from("3a  contact half-length a = 0.35 r_f (ρ/r_f + 2.25 √(ρ/r_f)), ρ = Fz/c_z\n     Fz [N]      a [mm]   C = 2 c_p a² [kN/rad]   θ [-]\n");
            for r in &rows {
                let _ = writeln!(
                    text,
                    "  {:>9.0}  {:>10.3}  {:>21.2}  {:>7.3}",
                    r.fz,
                    r.a_m * 1e3,
                    r.slip_stiffness / 1e3,
                    r.theta
                );
            }
            let fig = plot::tyre::contact_length(&c.curve);
            fig.save(&dir, g.png)?;
            let _ = writeln!(
                text,
                "  figure: {}",
                dir.join(format!("{}.svg", fig.stem)).display()
            );
            Ok(Output {
                text,
                json: to_json(&Contact {
                    contact_length: &rows,
                })?,
            })
        }
        What::Brush {
            kappa,
            alpha,
            fz,
            csv,
        } => {
            let (ks, al, fs) = (kappa.0, alpha.0, fz.0);
            // clap declares the conflict, but does not see a global --json given before the
            // subcommand; the same message then comes from here, still before any file.
            if csv && g.json {
                return Err(Error::Usage(
                    "the argument '--csv' cannot be used with '--json' — choose one output".into(),
                ));
            }
            let p = g.folder().brush()?;
            let rows = study::brush_table(&p, &ks, &al, &fs)?;
            let mut text = if csv {
                String::from("kappa,alpha_deg,fz_n,fx_n,fy_n,mz_nm\n")
            } else {
                String::from(
                    "     kappa   alpha [deg]     Fz [N]       Fx [N]       Fy [N]     Mz [N m]\n",
                )
            };
            for r in &rows {
                if csv {
                    let _ = writeln!(
                        text,
                        "{},{},{},{},{},{}",
                        r.kappa, r.alpha_deg, r.fz, r.fx, r.fy, r.mz
                    );
                } else {
                    let _ = writeln!(
                        text,
                        "{:>10.4}  {:>11.3}  {:>9.1}  {:>11.2}  {:>11.2}  {:>11.3}",
                        r.kappa, r.alpha_deg, r.fz, r.fx, r.fy, r.mz
                    );
                }
            }
            let json = if rows.len() == 1 {
                to_json(&rows[0])?
            } else {
                to_json(&Points { points: &rows })?
            };
            Ok(Output { text, json })
        }
        What::Plots => {
            let p = g.folder().brush()?;
            let figs = plot::tyre::figures(&study::curves(&p)).into_vec();
            let mut text = String::new();
            for f in &figs {
                f.save(&dir, g.png)?;
                let _ = writeln!(
                    text,
                    "{}: {}",
                    f.number,
                    dir.join(format!("{}.svg", f.stem)).display()
                );
            }
            Ok(Output {
                text,
                json: to_json(&FigureList {
                    figures: figs.iter().map(|f| f.stem.clone()).collect(),
                })?,
            })
        }
    }
}

/// The tyre models `vdyn fit tyre` fits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TyreModel {
    /// The brush model of part 3 (c_p, μ, optionally the contact-length scale).
    Brush,
}

/// Arguments of `vdyn fit tyre`.
#[derive(clap::Args, Debug)]
pub struct FitArgs {
    /// Tyre model to fit.
    #[arg(long, value_enum, default_value_t = TyreModel::Brush)]
    pub model: TyreModel,
    /// Pure side-slip sweep: CSV (header slip,force,fz[,mz]; slip = α in rad) or MAT
    /// (variables slip, force, fz[, mz]).
    #[arg(long, required_unless_present = "longitudinal")]
    pub lateral: Option<PathBuf>,
    /// Pure longitudinal-slip sweep: same layout, slip = κ, force = Fx.
    #[arg(long)]
    pub longitudinal: Option<PathBuf>,
    /// Also fit the contact-length scale (identifiable only with a measured Mz).
    #[arg(long)]
    pub fit_contact_scale: bool,
}

/// Runs `vdyn fit tyre`.
pub fn fit_exec(g: &Globals, a: FitArgs) -> Result<Output> {
    let TyreModel::Brush = a.model;
    let sweeps: Vec<(&std::path::Path, Sweep)> = [
        (&a.lateral, Sweep::Lateral),
        (&a.longitudinal, Sweep::Longitudinal),
    ]
    .into_iter()
    .filter_map(|(f, s)| f.as_deref().map(|p| (p, s)))
    .collect();
    let folder = g.folder();
    let r = study::fit(&folder, &sweeps, a.fit_contact_scale)?;
    let what = r
        .inputs
        .iter()
        .map(|i| i.name.clone())
        .collect::<Vec<_>>()
        .join(", ");
    let f = &r.fit;
    let mut text = format!("Brush tyre fit ({what}): {} points\n", f.n_points);
    for e in &f.fit.estimates {
        let _ = writeln!(
            text,
            "  {:<14} {:>14.6e}  95% [{:.6e}, {:.6e}]{}{}",
            e.name,
            e.value,
            e.ci95[0],
            e.ci95[1],
            crate::study::wording::undetermined_note(e.determination),
            if e.at_bound { "  (at bound)" } else { "" }
        );
    }
    let _ = writeln!(
        text,
        "  R² {:.5}, RMS force residual {:.2} N, dof {}, cond {:.2e}",
        f.r2_force, f.rms_force, f.fit.dof, f.fit.condition
    );
    if f.fit.correlation.len() > 1 {
        let _ = writeln!(text, "  correlation c_p-mu {:+.3}", f.fit.correlation[0][1]);
    }
    for w in &r.warnings {
        let _ = writeln!(text, "  warning: {w}");
    }
    let _ = writeln!(
        text,
        "  wrote {} ([brush])",
        study::fit_path(&folder).display()
    );
    Ok(Output {
        text,
        json: to_json(&r)?,
    })
}
