//! Part 3 of the exercise, the brush tyre: 3a contact length, 3b the model function and
//! its listing, 3c pure slip, 3d combined slip.

use crate::error::Result;
use crate::report::document::{fig, Document, Section};
use crate::report::text::f;
use crate::study::all::Study;

/// The brush model's source, for the listing of item 3b (taken at build time).
const BRUSH_SOURCE: &str = include_str!("../../model/brush.rs");

/// The listing of `brush::forces` from the source.
pub fn brush_listing() -> String {
    let start = BRUSH_SOURCE.find("pub fn forces(").unwrap_or(0);
    let doc_start = BRUSH_SOURCE[..start]
        .rfind("/// Fx, Fy, Mz")
        .unwrap_or(start);
    let rest = &BRUSH_SOURCE[start..];
    let end = rest
        .find("\n}\n")
        .map(|e| start + e + 2)
        .unwrap_or(BRUSH_SOURCE.len());
    BRUSH_SOURCE[doc_start..end].to_string()
}

/// Appends the sections of part 3.
pub fn part3(s: &Study, doc: &mut Document) -> Result<()> {
    let t = &s.tyre;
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
    s3b.p(format!("Complete wheel lock (κ = −1 exactly): 1 + κ = 0 makes the theoretical slips infinite, so the function takes the limit: full sliding, the force along the sliding velocity, whose direction is (κ·cos α, sin α) = (−cos α, sin α), and Mz = 0 (no adhesion region, no trail). At α = {}° and {} N that is Fx = {} N, Fy = {} N, Mz = {} N m; the values for κ → −1 tend to these (tested).",
        t.options.lock_alpha_deg, fz, f(t.lock.fx, 0), f(t.lock.fy, 0), f(t.lock.mz, 1)));
    let mut s3c = Section::new("3c", "Pure slip characteristics");
    s3c.p(format!("With c_p = {:.3e} N/m² and μ = {}, at {} N: slip stiffness 2·c_p·a² = {} kN (per rad and per unit slip alike), θ = {}, full sliding from α = {}° (tan α = 1/θ) and from κ = {} in braking; the initial pneumatic trail is a/3 = {} mm and Mz vanishes at full sliding. The curves at the other loads show the peak force scaling with μ·Fz and the slip stiffness with a².",
        bp.c_p, bp.mu, fz, f(t.slip_stiffness / 1e3, 1), f(t.theta, 3), f(t.alpha_full_sliding_deg, 2), f(t.kappa_full_sliding_braking, 3), f(1e3 * t.initial_trail_m, 1)));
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
    s3d.p(format!("Fy falls as |κ| grows (the force circle |F| ≤ μFz is shared), and Fx falls as α grows. At α = 90° the model gives, for κ = {}, Fx = {} N, Fy = {} N (μFz = {} N) and Mz = {} N m: everything slides sideways whatever κ. Is that realistic? No: at 90° the forward velocity V cos α is zero, so κ has lost its meaning; a real wheel that spins or is braked while sliding sideways has a circumferential sliding speed that does produce a longitudinal force, the friction coefficient drops at such sliding speeds, and the tread and carcass deformations are far from the brush's straight bristles. The 90° curves only show the limit 'everything slides sideways'.",
        t.options.kappa_at_90, f(a90.fx, 0), f(a90.fy, 0), f(t.mu_fz, 0), f(a90.mz, 1)));
    doc.sections.extend([s3a, s3b, s3c, s3d]);
    Ok(())
}
