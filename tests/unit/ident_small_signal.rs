//! The unit tests of `vdyn::ident::small_signal` (src/ident/small_signal.rs).

use vdyn::ident::small_signal::*;
use vdyn::units::G;

/// Points on α = α0 + F/C + p3 F³ with a deterministic ±σ pattern of residuals.
fn synthetic(c: f64, p3: f64, sigma: f64, forces: &[f64], wiggle: &[f64]) -> Vec<Point> {
    forces
        .iter()
        .enumerate()
        .map(|(j, &f)| Point {
            run: j + 1,
            ay: f / 1000.0,
            force: f,
            alpha: 1e-3 + f / c + p3 * f.powi(3) + sigma * wiggle[j % wiggle.len()],
            sigma,
            cov_other: 0.0,
        })
        .collect()
}

#[test]
fn an_exact_cubic_gives_its_tangent_and_passes_every_window() {
    let f: Vec<f64> = (1..=10).map(|k| 400.0 * k as f64).collect();
    let pts = synthetic(100e3, -2e-14, 1e-5, &f, &[0.0]);
    let s = estimate(&pts, "t").unwrap();
    assert!((s.stiffness.value / 100e3 - 1.0).abs() < 1e-9);
    assert_eq!(s.chosen.runs, 10);
    assert!(s.rule_held);
    // The same runs at twice the a_y: the window ends at |a_y| = WINDOW_AY_MAX, 5 runs,
    // raised to MIN_RUNS.
    let twice: Vec<Point> = pts
        .iter()
        .map(|p| Point {
            ay: 2.0 * p.ay,
            ..*p
        })
        .collect();
    assert_eq!(estimate(&twice, "t").unwrap().chosen.runs, MIN_RUNS);
    let f7: Vec<Point> = pts
        .iter()
        .map(|p| Point {
            ay: 1.375 * p.ay,
            ..*p
        })
        .collect();
    assert_eq!(estimate(&f7, "t").unwrap().chosen.runs, 7);
}

/// A compact car on a 40 m circle at 10 m/s (a_y = 2.5 m/s²) with a state of the
/// steady-state relations: δ = l/R + 0.01, β = b/R − 0.01.
fn circle(two_track: Option<TwoTrack>) -> (Geometry, [f64; 5]) {
    let (a, b, radius, u) = (1.0, 1.5, 40.0, 10.0);
    let g = Geometry {
        m: 1300.0,
        a,
        b,
        is: 17.0,
        offsets: (0.0, 0.0),
        compliance0: [1.0 / 110e3, 1.0 / 130e3],
        two_track,
    };
    let r = u / radius;
    (g, [u, (a + b) / radius + 0.01, b / radius - 0.01, r, u * r])
}

fn two_track(ackermann: f64, eps: f64, h: f64) -> TwoTrack {
    TwoTrack {
        track: [1.5, 1.5],
        cg_height: h,
        transfer: [300.0, 200.0],
        ackermann,
        load_sensitivity: eps,
        load_sensitivity_std: 0.0,
    }
}

#[test]
fn the_two_track_slip_difference_and_load_transfer_give_the_first_order_term() {
    // With ε = 0 and ε = 0.9 the equivalent front slip differs by ε (k a_y/Fz0) δα/2,
    // δα = (β + a/R) t/R the outer-minus-inner slip of parallel steering (closed form;
    // neglected: (r t/2u)² and the atan's curvature, both below 0.5%).
    let [u, delta, beta, r, ay] = circle(None).1;
    let at = |k: TwoTrack| {
        let (g, _) = circle(Some(k));
        axle_sample(&g, u, delta, beta, r, ay)
    };
    let (g, _) = circle(None);
    let radius = u / r;
    let fz0 = g.m * g.b / (g.a + g.b) * G / 2.0;
    let dalpha = (beta + g.a / radius) * 1.5 / radius;
    let expected = 0.9 * 300.0 * ay / fz0 * dalpha / 2.0;
    let got = at(two_track(0.0, 0.9, 0.0))[0][0] - at(two_track(0.0, 0.0, 0.0))[0][0];
    assert!((got / expected - 1.0).abs() < 0.01, "{got} {expected}");
    // The outer tyre's extra slip: the equivalent slip rises, the axle reads stiffer.
    assert!(got > 0.0);
    // The rear's δα = (β − b/R) t/R is 0.01·t/R here, a quarter of the front's.
    let rear = at(two_track(0.0, 0.9, 0.0))[0][1] - at(two_track(0.0, 0.0, 0.0))[0][1];
    let expected_rear =
        0.9 * 200.0 * ay / (g.m * g.a / 2.5 * G / 2.0) * (beta - g.b / radius) * 1.5 / radius / 2.0;
    assert!(
        (rear / expected_rear - 1.0).abs() < 0.01,
        "{rear} {expected_rear}"
    );
    // Full Ackermann at the kinematic state (β = b/R, δ = l/R) steers the inner wheel by
    // the slip difference: the term vanishes to first order.
    let (gk, _) = circle(Some(two_track(1.0, 0.9, 0.0)));
    let (g0, _) = circle(Some(two_track(1.0, 0.0, 0.0)));
    let kin = |g: &Geometry| axle_sample(g, u, 2.5 / radius, g.b / radius, r, ay)[0][0];
    assert!(
        (kin(&gk) - kin(&g0)).abs() < 0.05 * expected,
        "{}",
        kin(&gk) - kin(&g0)
    );
}

#[test]
fn the_two_track_sample_is_odd_in_the_turn_direction() {
    let [u, delta, beta, r, ay] = circle(None).1;
    for k in [None, Some(two_track(0.5, 0.9, 0.55))] {
        let (g, _) = circle(k);
        let left = axle_sample(&g, u, delta, beta, r, ay);
        let right = axle_sample(&g, u, -delta, -beta, -r, -ay);
        for (x, y) in left.iter().flatten().zip(right.iter().flatten()) {
            assert!((x + y).abs() <= 1e-12 * x.abs().max(1.0), "{x} {y}");
        }
    }
}

#[test]
fn the_roll_load_transfer_carries_the_whole_overturning_moment() {
    // Σ k_i t_i a_y = m a_y h + m g h' φ: the tyres carry the inertia force's moment
    // about the ground and that of the sprung CG's lateral shift in roll (closed form
    // of the steady-state roll balance K φ = m a_y h' + m g h' φ).
    let (m, a, b, h) = (1300.0, 1.0, 1.5, 0.55);
    let (k, rc, t) = ([38e3, 25e3], [0.05, 0.12], [1.48, 1.46]);
    let kt = TwoTrack::transfer_from_roll(m, [a, b], h, k, rc, t).unwrap();
    let arm = h - (rc[0] * b + rc[1] * a) / (a + b);
    let phi = m * arm / (k[0] + k[1] - m * G * arm);
    let total = kt[0] * t[0] + kt[1] * t[1];
    assert!((total / (m * h + m * G * arm * phi) - 1.0).abs() < 1e-12);
    // Roll stiffnesses below m g h' cannot hold the body.
    assert!(TwoTrack::transfer_from_roll(m, [a, b], h, [1e3, 1e3], rc, t).is_none());
    let s = TwoTrack::transfer_from_share(m, h, 0.6, t);
    assert!((s[0] * t[0] + s[1] * t[1] - m * h).abs() < 1e-9);
}

#[test]
fn chi2_tail_matches_the_table() {
    // χ²_{0.95}(3) = 7.815, χ²_{0.95}(10) = 18.307 (printed tables).
    assert!((chi2_sf(7.815, 3) - 0.05).abs() < 2e-4);
    assert!((chi2_sf(18.307, 10) - 0.05).abs() < 2e-4);
}

/// Seven points on an exact cubic and an eighth displaced by d·σ: the p-value of the
/// eight-run window falls with d; at the d where it crosses 0.05 the rule takes the
/// eighth run just below it and stops at seven just above it.
#[test]
fn the_window_stops_at_the_first_run_whose_chi2_test_fails() {
    let f: Vec<f64> = (1..=8).map(|k| 500.0 * k as f64).collect();
    let base = synthetic(100e3, -1e-14, 1e-5, &f, &[0.0]);
    let with = |d: f64| {
        let mut p = base.clone();
        p[7].alpha += d * 1e-5;
        p
    };
    let p8 = |d: f64| fit_window(&with(d), true).unwrap().p_value;
    // Bisection for p8(d*) = CHI2_P_MIN.
    let (mut lo, mut hi) = (0.0, 50.0);
    for _ in 0..80 {
        let m = 0.5 * (lo + hi);
        if p8(m) > CHI2_P_MIN {
            lo = m;
        } else {
            hi = m;
        }
    }
    let d = 0.5 * (lo + hi);
    assert!(d > 1.0 && d < 50.0, "{d}");
    let runs = |d: f64| {
        let (w, c) = window_rule(&with(d));
        w[c.unwrap()].runs
    };
    assert_eq!(runs(0.99 * d), 8);
    assert_eq!(runs(1.01 * d), 7);
    // A failing first window: the smallest one is used and the rule is said not to hold.
    let mut bad = base.clone();
    for (j, p) in bad.iter_mut().enumerate() {
        p.alpha += if j % 2 == 0 { 5e-5 } else { -5e-5 };
    }
    let s = estimate(&bad, "t").unwrap();
    assert!(!s.rule_held);
    assert_eq!(s.chosen.runs, MIN_RUNS);
}
