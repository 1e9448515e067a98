//! The captions of the report's figures: what each figure shows and how to read it, worded
//! once here and keyed by the figure's file stem (a per-case figure by its stem without the
//! case name, e.g. `fig_2j_jturn_`). The figure's title, drawn inside the figure, names it;
//! the caption under it keeps the figure's number (the one the text cites) and does not
//! repeat the title. No value of any data set is written here, so every caption is true for
//! every data folder; curves are named as their legends name them.

use crate::error::{Error, Result};
use crate::plot::Figure;

/// Stem prefix → how to read the figure.
pub const READINGS: [(&str, &str); 27] = [
    (
        "fig_1d_flat_no_preload",
        "The half car released on a flat road with its springs at their free length. Top to bottom: \
        body accelerations, unsprung-mass accelerations, suspension and tyre deflections \
        (compression positive) and tyre forces against time. The decay of the oscillation shows \
        the damping; the values it settles to are the static deflections that the text compares \
        with the hand calculation.",
    ),
    (
        "fig_1d_flat_preload",
        "The same flat road with the springs preloaded to the static loads, on the same panels: a flat line at its static value in every panel means the model starts in equilibrium; any motion would show an inconsistent preload.",
    ),
    (
        "fig_1e_step",
        "Tyre forces, suspension deflections, body CG height and pitch angle as first the front and \
        then the rear axle roll over the step (the two vertical lines). A tyre force that reaches \
        zero is a wheel leaving the road; the dotted curve, where drawn, is the front tyre force \
        of a linear tyre that could pull on the road, so the gap between the two is the lift-off.",
    ),
    (
        "fig_1f_road_psd",
        "Displacement PSD of each measured track against spatial frequency on log-log axes, with \
        each track's straight-line fit over the fitted band (long dashes; its slope is in the \
        legend) and the ISO 8608 class limits (dotted). A track belongs to the class between whose \
        limits its curve lies at n0 = 0.1 cycles/m; a slope of −2 runs parallel to the limits.",
    ),
    (
        "fig_1g_ride",
        "The half car driven over the measured left track at the study's speed: accelerations of \
        the body CG and the unsprung masses, the body's pitch acceleration, the suspension \
        deflections and the dynamic tyre forces (static load removed) against time. Table 1g.1 \
        gives the peaks and RMS values of this run.",
    ),
    (
        "fig_1h_spectra",
        "PSDs of the body CG, body pitch and front and rear unsprung accelerations over the \
        measured road on a logarithmic scale. Vertical lines mark the half car's damped mode \
        frequencies and the frequencies where the wheelbase filter cancels the heave or pitch \
        input: a peak at a mode line is a resonance, a dip at a notch line is the wheelbase \
        filter.",
    ),
    (
        "fig_1_opt_tradeoff",
        "Comfort (Wk-weighted body acceleration) against road holding (dynamic tyre-load RMS over \
        the static load on the worse axle) as the dampers are scaled: lower is better on both \
        axes. The cross marks halfcar.toml's dampers, the dot the optimum and the vertical line \
        the tyre-load limit the optimum must keep to.",
    ),
    (
        "fig_2b_radius_",
        "Each steady-state run's corner radius computed three ways (V/r, V²/a_y and a_y/r²) and their average (dashed line). The three agree when the speed, yaw-velocity and lateral-acceleration channels are consistent; a run whose three points spread apart has a channel error or was not steady.",
    ),
    (
        "fig_2c_steer_",
        "Steering-wheel angle against |a_y|, right turns mirrored onto left ones: the samples \
        inside the runs (faint; one in ten, or fewer for a long record, as the legend says), the run means with ±1σ bars and the two fitted linear models; the marked band is \
        the fit range. Within the band the slope is the understeer gradient times the steering \
        ratio; where the means leave the lines beyond it, the tyres have left their linear range.",
    ),
    (
        "fig_2c_beta_",
        "Side-slip angle against |a_y| in the same layout as the steering angle's figure. The slope within the fit range is −m·a/(l·C2), so it carries the rear cornering stiffness; the intercept carries the β sensor's offset.",
    ),
    (
        "fig_2c_residuals_",
        "Run means minus the default model (free intercepts) for δ_s (top) and β (bottom) against \
        signed a_y, the two turn directions on either side of zero; the marked bands are the fit \
        range. Residuals scattered about zero within the bands mean the linear model fits there; a \
        trend or a curve means it does not.",
    ),
    (
        "fig_2e_yaw_gain",
        "Steady-state yaw-velocity gain r/δ_s against speed: the model curve from the fitted C1, C2 and each steady-state run's mean. An understeering car's gain rises less than linearly and peaks at the characteristic speed; an oversteering car's grows without bound towards the critical speed.",
    ),
    (
        "fig_2f_bode_",
        "The measured frequency responses δ_s → a_y and δ_s → r (dots: H1 estimates in the fitted \
        band), gain and phase of each, with the model without relaxation at the rule-of-thumb Izz and at the \
        fitted Izz; the bottom panel is the coherence of both. Where the lines follow the dots in \
        gain and phase the model fits; a measured phase lag beyond the model's at the higher \
        frequencies is what 2h examines.",
    ),
    (
        "fig_2h_bode_",
        "The same measured responses with the four fitted models (legend: without and with tyre relaxation, with roll, with roll and relaxation). Compare the phase panels: the models that follow the measured phase across the band are the candidates; Table 2h.2 decides between them by the F-tests.",
    ),
    (
        "fig_2i_eigen_speed",
        "Natural frequency (top) and damping ratio (bottom) of each case's and model's \
        yaw/side-slip mode (and roll mode, where a roll model is selected) against forward speed, \
        each mode followed from speed to speed by continuity. Crosses mark speeds where the mode \
        is a pair of real eigenvalues, which has no damping ratio; vertical lines, where drawn, \
        mark the critical speed above which a model is unstable.",
    ),
    (
        "fig_2j_jturn_",
        "Lateral acceleration (top) and yaw velocity (bottom) against time: the measurement and the \
        two linear models driven by the measured steering. The rise after the steering step gives \
        the response times of Table 2j.2 and the plateau the steady-state gains; a model above the \
        measured plateau overestimates the gain.",
    ),
    (
        "fig_2k_lane_change_",
        "Lateral acceleration (top) and yaw velocity (bottom) through the double lane change: the \
        measurement and the two linear models driven by the measured steering, as in 2j. The \
        models are linear in the tyre slip: measured peaks below theirs point to tyres beyond \
        their linear range, which the text below checks against the fit range of 2c.",
    ),
    (
        "fig_2l_handling_",
        "The handling diagram: front-wheel steer angle minus l/R against |a_y| for the measured \
        runs, the linear model (a straight line whose slope is the understeer gradient) and the \
        nonlinear axle characteristics. Measured points bending up away from the line mean \
        understeer growing as the front axle saturates, bending down mean the rear axle saturating \
        first.",
    ),
    (
        "fig_2l_axles_",
        "Each axle's lateral force against its slip angle: the steady-state runs' points, the \
        fitted nonlinear characteristics (legend) and the tangent at α = 0, whose slope is the \
        small-signal cornering stiffness. The gap between tangent and curve at larger slip angles \
        is the saturation that the linear model leaves out.",
    ),
    (
        "fig_3a_contact_length",
        "How long the brush tyre's contact patch is at each wheel load, from the formula of 3a (a model curve, not a measurement): steep at small loads, where the square-root term dominates, and close to linear beyond.",
    ),
    (
        "fig_3c_fx_kappa",
        "Longitudinal force against longitudinal slip in pure slip, one curve per vertical load: the slope at κ = 0 is the slip stiffness, and from full sliding on the force stays at μ·Fz.",
    ),
    (
        "fig_3c_fy_alpha",
        "Lateral force against side-slip angle in pure side slip, one curve per vertical load: linear at small angles and flat at μ·Fz from the full-sliding angle on.",
    ),
    (
        "fig_3c_mz_alpha",
        "Aligning moment against side-slip angle, one curve per vertical load: it rises, peaks and falls back to zero at full sliding as the pneumatic trail shrinks.",
    ),
    (
        "fig_3d_fx_kappa",
        "Combined slip at one vertical load: longitudinal force against κ, one curve per side-slip angle (legend); the larger the angle, the less of the friction is left for Fx.",
    ),
    (
        "fig_3d_fy_kappa",
        "Lateral force against κ at the same side-slip angles: braking or driving slip takes lateral force away.",
    ),
    (
        "fig_3d_mz_kappa",
        "Aligning moment against κ at the same side-slip angles.",
    ),
    (
        "fig_3d_friction_circle",
        "Lateral against longitudinal force as κ sweeps from −1 to 1, one curve per side-slip angle, with the friction circle μ·Fz (dotted): every force pair stays inside the circle.",
    ),
];

/// How to read the figure with this stem: the reading of the key the stem starts with.
pub fn reading(stem: &str) -> Option<&'static str> {
    READINGS
        .iter()
        .find(|(k, _)| stem.starts_with(k))
        .map(|(_, r)| *r)
}

/// The caption under a figure: its number and how to read it.
pub fn caption(figure: &Figure) -> Result<String> {
    let r = reading(&figure.stem).ok_or_else(|| {
        Error::Internal(format!(
            "{}: no caption in report/document/captions.rs",
            figure.stem
        ))
    })?;
    Ok(format!("{}: {r}", figure.number))
}
