//! The series the figures draw, computed in study/, against independent references: the
//! brush model's closed-form limits for the part 3 curves, and for the steady-state figures
//! the residuals recomputed from the plotted model line, and the yaw-velocity gain from its
//! closed form u / (i_s (l + η u²)) with η = m/l (b/C1 − a/C2).

use crate::common;

use vdyn::model::brush;
use vdyn::study::tyre;

#[test]
fn tyre_curves_meet_the_brush_models_limits() {
    let p = brush::exercise_params();
    let c = tyre::curves(&p);
    // Friction circle: radius μ·Fz at the 3d load, to rounding.
    let r = p.mu * c.combined_fz;
    for (x, y) in c.friction_circle_fx.iter().zip(&c.friction_circle_fy) {
        assert!(((x * x + y * y).sqrt() / r - 1.0).abs() < 1e-12);
    }
    for s in &c.pure_slip {
        let mu_fz = p.mu * s.fz;
        // κ = −1 (first point, α = 0): full sliding backwards, Fx = −μFz.
        assert!(
            (s.fx[0] + mu_fz).abs() < 1e-9 * mu_fz,
            "{} at {}",
            s.fx[0],
            s.fz
        );
        // α = 30° is beyond full sliding atan(1/θ) at these loads: Fy = −μFz, Mz = 0.
        assert!((s.alpha_deg[0] + 30.0).abs() < 1e-12);
        assert!((1.0 / brush::theta(s.fz, &p)).atan().to_degrees() < 30.0);
        assert!((s.fy[0] - mu_fz).abs() < 1e-9 * mu_fz || (s.fy[0] + mu_fz).abs() < 1e-9 * mu_fz);
        assert!(s.mz[0].abs() < 1e-9 * mu_fz);
        // Chord from α = 0 to h = 0.25° against the closed form of the adhesion range:
        // |Fy(h)|/h = C·(tan h/h)·(1 − x + x²/3), x = θ·tan h, C = 2·c_p·a² = 3·μ·Fz·θ.
        let i0 = s.alpha_deg.iter().position(|a| a.abs() < 1e-12).unwrap();
        assert_eq!(s.fy[i0], 0.0);
        let h = s.alpha_deg[i0 + 1].to_radians();
        let x = brush::theta(s.fz, &p) * h.tan();
        let c_alpha = brush::slip_stiffness(s.fz, &p);
        let want = c_alpha * h.tan() / h * (1.0 - x + x * x / 3.0);
        let chord = s.fy[i0 + 1].abs() / h;
        assert!((chord / want - 1.0).abs() < 1e-9, "{chord} vs {want}");
    }
    // Contact half-length: the curve is the model's a(Fz), 0 at no load.
    assert_eq!(c.contact_length.a_m[0], 0.0);
    let k = c
        .contact_length
        .fz
        .iter()
        .position(|f| *f == 4000.0)
        .unwrap();
    assert_eq!(
        c.contact_length.a_m[k],
        brush::contact_half_length(4000.0, &p)
    );
}

#[test]
fn steady_state_series_agree_with_the_closed_forms() {
    let folder = common::bundled_folder();
    let (vf, cases) = folder.cases(&[], true).unwrap();
    for case in &cases {
        let s = vdyn::study::cornering::run(&folder, &vf, case, Default::default()).unwrap();
        let res = &s.result;
        let is = s.vehicle.steering_ratio;
        let line = &s.series.steer.free;
        // The model line is affine in |a_y|: interpolating it at a left-turn run's |a_y| and
        // subtracting from the run's mean gives the residual of figure 2c.3 (1e-9 deg).
        let at = |x: f64| {
            let k = line
                .x
                .windows(2)
                .position(|w| w[0] <= x && x <= w[1])
                .unwrap();
            let t = (x - line.x[k]) / (line.x[k + 1] - line.x[k]);
            line.y[k] + t * (line.y[k + 1] - line.y[k])
        };
        let mut checked = 0;
        for (i, run) in res.runs.iter().enumerate() {
            if run.direction() > 0.0 {
                let want = run.delta_s.to_degrees() - at(run.ay.abs());
                let got = s.series.residuals.steer_deg[i];
                assert!((got - want).abs() < 1e-9, "{}: {got} vs {want}", s.case);
                checked += 1;
            }
        }
        assert!(checked > 0, "{}: no left-turn run", s.case);
        // Yaw-velocity gain from its closed form with the free-intercept C1, C2 (1e-12).
        let l = res.a + res.b;
        let eta = res.mass / l * (res.b / res.free.c1.value - res.a / res.free.c2.value);
        for (kmh, g) in s
            .series
            .yaw_gain
            .model
            .x
            .iter()
            .zip(&s.series.yaw_gain.model.y)
        {
            let u = kmh / 3.6;
            let want = u / (is * (l + eta * u * u));
            assert!((g / want - 1.0).abs() < 1e-12, "{}: {kmh} km/h", s.case);
        }
    }
}
