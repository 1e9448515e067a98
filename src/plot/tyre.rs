//! Figures of the brush tyre model (exercise 3a, 3c, 3d).

use super::{Figure, Panel, Series, Style};
use crate::model::brush::{contact_half_length, forces, BrushParams, Forces};

/// Loads of the pure-slip comparison [N].
pub const LOADS: [f64; 3] = [2000.0, 4000.0, 6000.0];
/// Side-slip angles of the combined-slip figures [deg].
pub const COMBINED_ALPHAS: [f64; 4] = [0.0, 5.0, 20.0, 90.0];

fn eval(k: f64, a_deg: f64, fz: f64, p: &BrushParams) -> Forces {
    // Inputs on these grids are inside the model's domain.
    forces(k, a_deg.to_radians(), fz, p).unwrap_or(Forces {
        fx: f64::NAN,
        fy: f64::NAN,
        mz: f64::NAN,
    })
}

/// Figure 3a: contact half-length against load, 0-10 kN.
pub fn contact_length(p: &BrushParams) -> Figure {
    let fz: Vec<f64> = (0..=200).map(|i| i as f64 * 50.0).collect();
    let mut pan = Panel::new("vertical load Fz [kN]", "contact half-length a [mm]");
    pan.line(
        "a = 0.35 r_f (ρ/r_f + 2.25 √(ρ/r_f)), ρ = Fz/c_z",
        fz.iter().map(|f| f / 1e3).collect(),
        fz.iter()
            .map(|f| 1e3 * contact_half_length(*f, p))
            .collect(),
    );
    pan.legend_left = true;
    Figure::new(
        "fig_3a_contact_length",
        "Figure 3a.1",
        "contact half-length against vertical load",
        vec![pan],
    )
}

/// Figures 3c: pure-slip characteristics at 2000, 4000 and 6000 N.
pub fn pure_slip(p: &BrushParams) -> Vec<Figure> {
    let kappa: Vec<f64> = (0..=200).map(|i| -1.0 + i as f64 * 0.01).collect();
    let alpha: Vec<f64> = (0..=240).map(|i| -30.0 + i as f64 * 0.25).collect();
    let mut fx = Panel::new("longitudinal slip κ [-]", "longitudinal force Fx [kN]");
    let mut fy = Panel::new("side-slip angle α [deg]", "lateral force Fy [kN]");
    let mut mz = Panel::new("side-slip angle α [deg]", "aligning moment Mz [N m]");
    for fz in LOADS {
        let lab = format!("Fz = {fz:.0} N");
        fx.line(
            &lab,
            kappa.clone(),
            kappa
                .iter()
                .map(|k| eval(*k, 0.0, fz, p).fx / 1e3)
                .collect(),
        );
        fy.line(
            &lab,
            alpha.clone(),
            alpha
                .iter()
                .map(|a| eval(0.0, *a, fz, p).fy / 1e3)
                .collect(),
        );
        mz.line(
            &lab,
            alpha.clone(),
            alpha.iter().map(|a| eval(0.0, *a, fz, p).mz).collect(),
        );
    }
    fx.legend_left = true;
    fy.legend_left = true;
    vec![
        Figure::new(
            "fig_3c_fx_kappa",
            "Figure 3c.1",
            "pure longitudinal slip: Fx against κ",
            vec![fx],
        ),
        Figure::new(
            "fig_3c_fy_alpha",
            "Figure 3c.2",
            "pure side slip: Fy against α",
            vec![fy],
        ),
        Figure::new(
            "fig_3c_mz_alpha",
            "Figure 3c.3",
            "pure side slip: Mz against α",
            vec![mz],
        ),
    ]
}

/// Figures 3d: combined slip at 4000 N for α = 0, 5, 20, 90°, κ from −1 to 1, and the
/// friction-circle view Fy against Fx.
pub fn combined_slip(p: &BrushParams) -> Vec<Figure> {
    let fz = 4000.0;
    let kappa: Vec<f64> = (0..=400).map(|i| -1.0 + i as f64 * 0.005).collect();
    let mut fx = Panel::new("longitudinal slip κ [-]", "longitudinal force Fx [kN]");
    let mut fy = Panel::new("longitudinal slip κ [-]", "lateral force Fy [kN]");
    let mut mz = Panel::new("longitudinal slip κ [-]", "aligning moment Mz [N m]");
    let mut circ = Panel::new("longitudinal force Fx [kN]", "lateral force Fy [kN]");
    for a in COMBINED_ALPHAS {
        let lab = format!("α = {a:.0}°");
        let f: Vec<Forces> = kappa.iter().map(|k| eval(*k, a, fz, p)).collect();
        fx.line(&lab, kappa.clone(), f.iter().map(|v| v.fx / 1e3).collect());
        fy.line(&lab, kappa.clone(), f.iter().map(|v| v.fy / 1e3).collect());
        mz.line(&lab, kappa.clone(), f.iter().map(|v| v.mz).collect());
        circ.line(
            &lab,
            f.iter().map(|v| v.fx / 1e3).collect(),
            f.iter().map(|v| v.fy / 1e3).collect(),
        );
    }
    let lim = p.mu * fz / 1e3;
    let th: Vec<f64> = (0..=180)
        .map(|i| i as f64 * std::f64::consts::PI / 180.0)
        .collect();
    circ.add(Series::new(
        "μ Fz",
        th.iter().map(|t| lim * t.cos()).collect(),
        th.iter().map(|t| lim * t.sin()).collect(),
        Style::Dotted,
        7,
    ));
    fx.legend_left = true;
    vec![
        Figure::new(
            "fig_3d_fx_kappa",
            "Figure 3d.1",
            "combined slip at Fz = 4000 N: Fx against κ",
            vec![fx],
        ),
        Figure::new(
            "fig_3d_fy_kappa",
            "Figure 3d.2",
            "combined slip at Fz = 4000 N: Fy against κ",
            vec![fy],
        ),
        Figure::new(
            "fig_3d_mz_kappa",
            "Figure 3d.3",
            "combined slip at Fz = 4000 N: Mz against κ",
            vec![mz],
        ),
        Figure::new(
            "fig_3d_friction_circle",
            "Figure 3d.4",
            "combined slip at Fz = 4000 N: Fy against Fx (κ from −1 to 1)",
            vec![circ],
        ),
    ]
}

/// Every figure of part 3: 3a, the three of 3c, then those of 3d.
pub fn all(p: &BrushParams) -> Vec<Figure> {
    let mut figs = vec![contact_length(p)];
    figs.extend(pure_slip(p));
    figs.extend(combined_slip(p));
    figs
}
