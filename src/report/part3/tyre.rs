//! Part 3 of the exercise, the brush tyre: 3a contact length, 3b the model function and
//! its listing, 3c pure slip, 3d combined slip.

use crate::error::Result;
use crate::report::document::{fig, Document, Section};
use crate::report::text::{f, fill};
use crate::study::tyre::TyreStudy;

/// `brush::forces` with its doc comment: the file the model includes, so the listing of
/// item 3b is the compiled function itself.
const BRUSH_FORCES: &str = include_str!("../../model/brush/forces.rs");

/// The listing of `brush::forces` (item 3b).
pub fn brush_listing() -> String {
    BRUSH_FORCES.trim_end().to_string()
}

/// Appends the sections of part 3.
pub fn part3(t: &TyreStudy, doc: &mut Document) -> Result<()> {
    let bp = &t.params;
    let fz = t.options.fz;
    let figs = crate::plot::tyre::figures(&t.curves);
    let mut s3a = Section::new("3a", "Contact length");
    s3a.eq(
        "ρ = Fz/c_z,   a = 0.35·r_f·(ρ/r_f + 2.25·√(ρ/r_f))   (VD sheets p. 181)",
        r"\rho = \frac{F_z}{c_z}, \quad a = 0.35\, r_f \left(\frac{\rho}{r_f} + 2.25 \sqrt{\frac{\rho}{r_f}}\right)",
    );
    s3a.p(format!(
        "With r_f = {} m and c_z = {} N/m, at {} N: ρ = {} mm, a = {} mm. The half-length grows steeply at small loads (the √ term) and almost linearly beyond.",
        bp.r_f,
        bp.c_z,
        fz,
        f(1e3 * t.rho_m, 1),
        f(1e3 * t.a_m, 2)
    ));
    fig(&mut s3a, figs.contact_length)?;
    let mut s3b = Section::new("3b", "The brush model function");
    s3b.eq(
        "σx = κ/(1+κ),   σy = tan α/(1+κ),   σ = √(σx² + σy²),   θ = 2·c_p·a²/(3·μ·Fz)",
        r"\sigma_x = \frac{\kappa}{1+\kappa}, \quad \sigma_y = \frac{\tan\alpha}{1+\kappa}, \quad \sigma = \sqrt{\sigma_x^2 + \sigma_y^2}, \quad \theta = \frac{2 c_p a^2}{3 \mu F_z}",
    );
    s3b.eq(
        "θσ < 1: F = μFz·(1 − λ³), λ = 1 − θσ;   θσ ≥ 1: F = μFz;   Fx = F·σx/σ, Fy = F·σy/σ,   Mz = −a·λ³(1−λ)/(1−λ³)·Fy",
        r"F = \mu F_z (1 - \lambda^3),\ \lambda = 1 - \theta\sigma\ (\theta\sigma < 1); \quad F = \mu F_z\ (\theta\sigma \geq 1); \quad F_x = F \frac{\sigma_x}{\sigma}, \quad F_y = F \frac{\sigma_y}{\sigma}, \quad M_z = -a \frac{\lambda^3 (1-\lambda)}{1-\lambda^3} F_y",
    );
    s3b.p(
        "Listing of the function (src/model/brush.rs, taken from the source when vdyn is built):",
    );
    s3b.pre(brush_listing());
    s3b.p(fill(
        include_str!("wheel_lock.md"),
        &[
            ("alpha_deg", &t.options.lock_alpha_deg.to_string()),
            ("fz", &fz.to_string()),
            ("fx", &f(t.lock.fx, 0)),
            ("fy", &f(t.lock.fy, 0)),
            ("mz", &f(t.lock.mz, 1)),
        ],
    ));
    let mut s3c = Section::new("3c", "Pure slip characteristics");
    s3c.p(fill(
        include_str!("pure_slip.md"),
        &[
            ("c_p_kn", &f(bp.c_p / 1e3, 0)),
            ("mu", &bp.mu.to_string()),
            ("fz", &fz.to_string()),
            ("slip_stiffness_kn", &f(t.slip_stiffness / 1e3, 1)),
            ("theta", &f(t.theta, 3)),
            ("alpha_sliding_deg", &f(t.alpha_full_sliding_deg, 2)),
            ("kappa_sliding", &f(t.kappa_full_sliding_braking, 3)),
            ("trail_mm", &f(1e3 * t.initial_trail_m, 1)),
        ],
    ));
    for x in [figs.pure_fx_kappa, figs.pure_fy_alpha, figs.pure_mz_alpha] {
        fig(&mut s3c, x)?;
    }
    let mut s3d = Section::new("3d", "Combined slip characteristics");
    for x in [
        figs.combined_fx_kappa,
        figs.combined_fy_kappa,
        figs.combined_mz_kappa,
        figs.friction_circle,
    ] {
        fig(&mut s3d, x)?;
    }
    let a90 = &t.at_90_deg;
    s3d.p(fill(
        include_str!("at_90_deg.md"),
        &[
            ("kappa", &t.options.kappa_at_90.to_string()),
            ("fx", &f(a90.fx, 0)),
            ("fy", &f(a90.fy, 0)),
            ("mu_fz", &f(t.mu_fz, 0)),
            ("mz", &f(a90.mz, 1)),
        ],
    ));
    doc.sections.extend([s3a, s3b, s3c, s3d]);
    Ok(())
}
