//! Figures of the brush tyre model (exercise 3a, 3c, 3d), drawn from the series of
//! [`crate::study::tyre::TyreCurves`] (forces in kN, lengths in mm on the axes).

use super::{Figure, Panel, Series, Style};
use crate::study::tyre::{ContactCurve, TyreCurves};

/// The figures of part 3, by name.
#[derive(Clone, Debug)]
pub struct TyreFigures {
    /// Figure 3a.1: contact half-length against load.
    pub contact_length: Figure,
    /// Figure 3c.1: pure longitudinal slip, Fx(κ).
    pub pure_fx_kappa: Figure,
    /// Figure 3c.2: pure side slip, Fy(α).
    pub pure_fy_alpha: Figure,
    /// Figure 3c.3: pure side slip, Mz(α).
    pub pure_mz_alpha: Figure,
    /// Figure 3d.1: combined slip, Fx(κ).
    pub combined_fx_kappa: Figure,
    /// Figure 3d.2: combined slip, Fy(κ).
    pub combined_fy_kappa: Figure,
    /// Figure 3d.3: combined slip, Mz(κ).
    pub combined_mz_kappa: Figure,
    /// Figure 3d.4: combined slip, Fy against Fx with the friction circle.
    pub friction_circle: Figure,
}

impl TyreFigures {
    /// Every figure, in the order of their numbers (3a, 3c, 3d).
    pub fn into_vec(self) -> Vec<Figure> {
        vec![
            self.contact_length,
            self.pure_fx_kappa,
            self.pure_fy_alpha,
            self.pure_mz_alpha,
            self.combined_fx_kappa,
            self.combined_fy_kappa,
            self.combined_mz_kappa,
            self.friction_circle,
        ]
    }
}

fn kn(v: &[f64]) -> Vec<f64> {
    v.iter().map(|f| f / 1e3).collect()
}

/// Figure 3a: contact half-length against load, 0-10 kN.
pub fn contact_length(c: &ContactCurve) -> Figure {
    let mut pan = Panel::new("vertical load Fz [kN]", "contact half-length a [mm]");
    pan.line(
        "a = 0.35 r_f (ρ/r_f + 2.25 √(ρ/r_f)), ρ = Fz/c_z",
        kn(&c.fz),
        c.a_m.iter().map(|a| 1e3 * a).collect(),
    );
    pan.legend_left = true;
    Figure::new(
        "fig_3a_contact_length",
        "Figure 3a.1",
        "contact half-length against vertical load",
        vec![pan],
    )
}

/// Every figure of part 3.
pub fn figures(c: &TyreCurves) -> TyreFigures {
    let mut fx = Panel::new("longitudinal slip κ [-]", "longitudinal force Fx [kN]");
    let mut fy = Panel::new("side-slip angle α [deg]", "lateral force Fy [kN]");
    let mut mz = Panel::new("side-slip angle α [deg]", "aligning moment Mz [N m]");
    for s in &c.pure_slip {
        let lab = format!("Fz = {:.0} N", s.fz);
        fx.line(&lab, s.kappa.clone(), kn(&s.fx));
        fy.line(&lab, s.alpha_deg.clone(), kn(&s.fy));
        mz.line(&lab, s.alpha_deg.clone(), s.mz.clone());
    }
    fx.legend_left = true;
    fy.legend_left = true;
    let mut cfx = Panel::new("longitudinal slip κ [-]", "longitudinal force Fx [kN]");
    let mut cfy = Panel::new("longitudinal slip κ [-]", "lateral force Fy [kN]");
    let mut cmz = Panel::new("longitudinal slip κ [-]", "aligning moment Mz [N m]");
    let mut circ = Panel::new("longitudinal force Fx [kN]", "lateral force Fy [kN]");
    let kappa = &c.combined_kappa;
    for s in &c.combined {
        let lab = format!("α = {:.0}°", s.alpha_deg);
        cfx.line(&lab, kappa.clone(), kn(&s.fx));
        cfy.line(&lab, kappa.clone(), kn(&s.fy));
        cmz.line(&lab, kappa.clone(), s.mz.clone());
        circ.line(&lab, kn(&s.fx), kn(&s.fy));
    }
    circ.add(Series::new(
        "μ Fz",
        kn(&c.friction_circle_fx),
        kn(&c.friction_circle_fy),
        Style::Dotted,
        7,
    ));
    cfx.legend_left = true;
    let fz = c.combined_fz;
    let fig =
        |stem: &str, num: &str, title: String, p: Panel| Figure::new(stem, num, &title, vec![p]);
    TyreFigures {
        contact_length: contact_length(&c.contact_length),
        pure_fx_kappa: fig(
            "fig_3c_fx_kappa",
            "Figure 3c.1",
            "pure longitudinal slip: Fx against κ".into(),
            fx,
        ),
        pure_fy_alpha: fig(
            "fig_3c_fy_alpha",
            "Figure 3c.2",
            "pure side slip: Fy against α".into(),
            fy,
        ),
        pure_mz_alpha: fig(
            "fig_3c_mz_alpha",
            "Figure 3c.3",
            "pure side slip: Mz against α".into(),
            mz,
        ),
        combined_fx_kappa: fig(
            "fig_3d_fx_kappa",
            "Figure 3d.1",
            format!("combined slip at Fz = {fz:.0} N: Fx against κ"),
            cfx,
        ),
        combined_fy_kappa: fig(
            "fig_3d_fy_kappa",
            "Figure 3d.2",
            format!("combined slip at Fz = {fz:.0} N: Fy against κ"),
            cfy,
        ),
        combined_mz_kappa: fig(
            "fig_3d_mz_kappa",
            "Figure 3d.3",
            format!("combined slip at Fz = {fz:.0} N: Mz against κ"),
            cmz,
        ),
        friction_circle: fig(
            "fig_3d_friction_circle",
            "Figure 3d.4",
            format!("combined slip at Fz = {fz:.0} N: Fy against Fx (κ from −1 to 1)"),
            circ,
        ),
    }
}
