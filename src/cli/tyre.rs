//! `vdyn tyre ...`: the brush tyre model (exercise part 3) and `vdyn fit tyre`.

use super::{Globals, Output};
use crate::error::{Error, Result};
use crate::ident::tyre::{self as tfit, Sweep, TyrePoint};
use crate::io::config::BrushParams;
use crate::io::{fitfile, mat};
use crate::model::brush;
use crate::plot;
use serde_json::json;
use std::fmt::Write;
use std::path::{Path, PathBuf};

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
        #[arg(long, allow_hyphen_values = true, default_value = "0")]
        kappa: String,
        /// Side-slip angle α [deg].
        #[arg(long, allow_hyphen_values = true, default_value = "0")]
        alpha: String,
        /// Vertical load Fz [N].
        #[arg(long, allow_hyphen_values = true, default_value = "4000")]
        fz: String,
        /// Print CSV instead of a table.
        #[arg(long)]
        csv: bool,
    },
    /// The figures of 3a, 3c and 3d into results/tyre/.
    Plots,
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
        let n = ((b - a) / s + 0.1).floor() as usize + 1;
        if n > 1_000_000 {
            return Err(bad(format!("range '{spec}' has {n} points (at most 1e6)")));
        }
        return Ok((0..n).map(|i| a + i as f64 * s).collect());
    }
    spec.split(',').map(num).collect()
}

fn params(g: &Globals) -> Result<BrushParams> {
    BrushParams::load(&g.data_dir.join("brush.toml"))
}

/// Runs `vdyn tyre`.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let p = params(g)?;
    let dir = g.results_dir.join("tyre");
    match a.what {
        What::ContactLength { fz_max, step } => {
            if !(fz_max > 0.0 && step > 0.0 && fz_max.is_finite() && step.is_finite()) {
                return Err(Error::input(
                    "--fz-max/--step",
                    "must be positive",
                    "e.g. --fz-max 10000 --step 1000",
                ));
            }
            let mut text = String::from("3a  contact half-length a = 0.35 r_f (ρ/r_f + 2.25 √(ρ/r_f)), ρ = Fz/c_z\n     Fz [N]      a [mm]   C = 2 c_p a² [kN/rad]   θ [-]\n");
            let mut rows = Vec::new();
            let n = (fz_max / step).floor() as usize;
            for i in 0..=n {
                let fz = i as f64 * step;
                let al = brush::contact_half_length(fz, &p);
                let c = brush::slip_stiffness(fz, &p);
                let th = brush::theta(fz, &p);
                let _ = writeln!(
                    text,
                    "  {fz:>9.0}  {:>10.3}  {:>21.2}  {th:>7.3}",
                    al * 1e3,
                    c / 1e3
                );
                rows.push(json!({"fz": fz, "a_m": al, "slip_stiffness": c, "theta": th}));
            }
            let fig = plot::tyre::contact_length(&p);
            fig.save(&dir)?;
            let _ = writeln!(
                text,
                "  figure: {}",
                dir.join(format!("{}.svg", fig.stem)).display()
            );
            Ok(Output {
                text,
                json: json!({"contact_length": rows}),
            })
        }
        What::Brush {
            kappa,
            alpha,
            fz,
            csv,
        } => {
            let ks = parse_values("--kappa", &kappa)?;
            let al = parse_values("--alpha", &alpha)?;
            let fs = parse_values("--fz", &fz)?;
            let total = ks.len() * al.len() * fs.len();
            if total > 1_000_000 {
                return Err(Error::input(
                    "--kappa/--alpha/--fz",
                    format!("{total} points (at most 1e6)"),
                    "use coarser ranges",
                ));
            }
            let mut text = if csv {
                String::from("kappa,alpha_deg,fz_n,fx_n,fy_n,mz_nm\n")
            } else {
                String::from(
                    "     kappa   alpha [deg]     Fz [N]       Fx [N]       Fy [N]     Mz [N m]\n",
                )
            };
            let mut rows = Vec::with_capacity(total);
            for &f in &fs {
                for &a_deg in &al {
                    for &k in &ks {
                        let r = brush::forces(k, a_deg.to_radians(), f, &p).map_err(|e| {
                            Error::input(
                                "--kappa/--alpha/--fz",
                                e.to_string(),
                                "use κ ≥ −1, |α| ≤ 90°, Fz ≥ 0",
                            )
                        })?;
                        if csv {
                            let _ = writeln!(text, "{k},{a_deg},{f},{},{},{}", r.fx, r.fy, r.mz);
                        } else {
                            let _ = writeln!(
                                text,
                                "{k:>10.4}  {a_deg:>11.3}  {f:>9.1}  {:>11.2}  {:>11.2}  {:>11.3}",
                                r.fx, r.fy, r.mz
                            );
                        }
                        rows.push(json!({"kappa": k, "alpha_deg": a_deg, "fz": f, "fx": r.fx, "fy": r.fy, "mz": r.mz}));
                    }
                }
            }
            let json = if rows.len() == 1 {
                rows.remove(0)
            } else {
                json!({"points": rows})
            };
            Ok(Output { text, json })
        }
        What::Plots => {
            let figs = all_figures(&p);
            let mut text = String::new();
            for f in &figs {
                f.save(&dir)?;
                let _ = writeln!(
                    text,
                    "{}: {}",
                    f.number,
                    dir.join(format!("{}.svg", f.stem)).display()
                );
            }
            Ok(Output {
                text,
                json: json!({"figures": figs.iter().map(|f| f.stem.clone()).collect::<Vec<_>>()}),
            })
        }
    }
}

/// Every figure of part 3.
pub fn all_figures(p: &BrushParams) -> Vec<plot::Figure> {
    let mut figs = vec![plot::tyre::contact_length(p)];
    figs.extend(plot::tyre::pure_slip(p));
    figs.extend(plot::tyre::combined_slip(p));
    figs
}

/// Arguments of `vdyn fit tyre`.
#[derive(clap::Args, Debug)]
pub struct FitArgs {
    /// Tyre model to fit (only `brush`).
    #[arg(long, default_value = "brush")]
    pub model: String,
    /// Pure side-slip sweep: CSV (header slip,force,fz[,mz]; slip = α in rad) or MAT
    /// (variables slip, force, fz[, mz]).
    #[arg(long)]
    pub lateral: Option<PathBuf>,
    /// Pure longitudinal-slip sweep: same layout, slip = κ, force = Fx.
    #[arg(long)]
    pub longitudinal: Option<PathBuf>,
    /// Also fit the contact-length scale (identifiable only with a measured Mz).
    #[arg(long)]
    pub fit_contact_scale: bool,
}

fn read_curve(path: &Path, sweep: Sweep) -> Result<Vec<TyrePoint>> {
    let cols: Vec<Vec<f64>>;
    let has_mz;
    if path.extension().and_then(|e| e.to_str()) == Some("mat") {
        let c = mat::read(path)?;
        let mut v = Vec::new();
        for n in ["slip", "force", "fz"] {
            v.push(c.get(n)?.data.clone());
        }
        has_mz = c.vars.iter().any(|x| x.name == "mz");
        if has_mz {
            v.push(c.get("mz")?.data.clone());
        }
        cols = v;
    } else {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::file(path, format!("cannot read ({e})"), "check the path"))?;
        let mut lines = text
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| {
                Error::file(
                    path,
                    "empty file",
                    "give a header slip,force,fz[,mz] and rows",
                )
            })?
            .split(',')
            .map(|s| s.trim().to_lowercase())
            .collect();
        let idx = |n: &str| header.iter().position(|h| h == n);
        let (Some(is), Some(ifo), Some(ifz)) = (idx("slip"), idx("force"), idx("fz")) else {
            return Err(Error::file(
                path,
                format!("header '{}' lacks slip, force or fz", header.join(",")),
                "name the columns slip,force,fz[,mz]",
            ));
        };
        let imz = idx("mz");
        has_mz = imz.is_some();
        let mut v = vec![Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        for (ln, l) in lines.enumerate() {
            let f: Vec<&str> = l.split(',').collect();
            let get = |i: usize| {
                f.get(i)
                    .and_then(|s| s.trim().parse::<f64>().ok())
                    .ok_or_else(|| {
                        Error::file(
                            path,
                            format!("data row {}: '{l}' is not numeric in every column", ln + 1),
                            "fix or remove the row",
                        )
                    })
            };
            v[0].push(get(is)?);
            v[1].push(get(ifo)?);
            v[2].push(get(ifz)?);
            if let Some(i) = imz {
                v[3].push(get(i)?);
            }
        }
        cols = v;
    }
    let n = cols[0].len();
    if cols.iter().take(3).any(|c| c.len() != n) || has_mz && cols[3].len() != n {
        return Err(Error::file(
            path,
            "columns of unequal length",
            "save slip, force, fz (and mz) of equal length",
        ));
    }
    Ok((0..n)
        .map(|i| TyrePoint {
            sweep,
            slip: cols[0][i],
            force: cols[1][i],
            fz: cols[2][i],
            mz: has_mz.then(|| cols[3][i]),
        })
        .collect())
}

/// Runs `vdyn fit tyre`.
pub fn fit_exec(g: &Globals, a: FitArgs) -> Result<Output> {
    if a.model != "brush" {
        return Err(Error::input(
            "--model",
            format!("unknown tyre model '{}'", a.model),
            "use --model brush",
        ));
    }
    let mut pts = Vec::new();
    let mut inputs = Vec::new();
    for (f, s) in [
        (&a.lateral, Sweep::Lateral),
        (&a.longitudinal, Sweep::Longitudinal),
    ] {
        if let Some(p) = f {
            pts.extend(read_curve(p, s)?);
            inputs.push((p.display().to_string(), fitfile::sha256(p)?));
        }
    }
    if pts.is_empty() {
        return Err(Error::Usage(
            "no curve given — use --lateral FILE and/or --longitudinal FILE".into(),
        ));
    }
    let base = params(g)?;
    let what = inputs
        .iter()
        .map(|i| i.0.clone())
        .collect::<Vec<_>>()
        .join(", ");
    let r = tfit::fit(pts, base, a.fit_contact_scale, &what)?;
    let mut text = format!("Brush tyre fit ({what}): {} points\n", r.n_points);
    for e in &r.fit.estimates {
        let _ = writeln!(
            text,
            "  {:<14} {:>14.6e}  95% [{:.6e}, {:.6e}]{}",
            e.name,
            e.value,
            e.ci95[0],
            e.ci95[1],
            if e.at_bound { "  (at bound)" } else { "" }
        );
    }
    let _ = writeln!(
        text,
        "  R² {:.5}, RMS force residual {:.2} N, dof {}, cond {:.2e}",
        r.r2_force, r.rms_force, r.fit.dof, r.fit.condition
    );
    if r.fit.correlation.len() > 1 {
        let _ = writeln!(text, "  correlation c_p-mu {:+.3}", r.fit.correlation[0][1]);
    }
    for w in &r.fit.warnings {
        let _ = writeln!(text, "  warning: {w}");
    }
    let sec = fitfile::to_table(&json!({
        "model": "brush",
        "c_p": r.params.c_p, "mu": r.params.mu, "contact_scale": r.params.contact_scale,
        "r_f": r.params.r_f, "c_z": r.params.c_z,
        "estimates": r.fit.estimates, "r2": r.r2_force, "rms_force_n": r.rms_force,
        "points": r.n_points, "dof": r.fit.dof, "warnings": r.fit.warnings,
    }))?;
    let path = g.fits_dir.join("tyre.toml");
    fitfile::update(&path, "tyre", &inputs, vec![("brush".into(), sec)])?;
    let _ = writeln!(text, "  wrote {} ([brush])", path.display());
    Ok(Output {
        text,
        json: json!({"c_p": r.params.c_p, "mu": r.params.mu, "contact_scale": r.params.contact_scale,
            "estimates": r.fit.estimates, "r2": r.r2_force, "rms_force_n": r.rms_force,
            "correlation": r.fit.correlation, "warnings": r.fit.warnings}),
    })
}
