//! Derived numbers and positive parameters with honest intervals: no interval of a positive
//! parameter reaches zero anywhere in the study's JSON (the form of summary.json), the
//! time-domain k the lane change barely determines is typed so, the sampled intervals of 2i
//! agree with the delta method and with a finite perturbation of the parameters where those
//! apply, and the response-time intervals of 2j contain their point values.

use crate::common;

use common::*;
use serde_json::Value;
use std::path::Path;
use vdyn::study::derived;
use vdyn::study::dynamics::{self, CaseModels};

/// Names of estimates (`{"name": …, "ci95": …}`) of physically positive parameters.
const POSITIVE_NAMES: [&str; 12] = [
    "Izz",
    "Izz (relaxation)",
    "Izz (roll model)",
    "k",
    "k (roll model)",
    "K_phi",
    "D_phi",
    "C1",
    "C2",
    "c_p",
    "mu",
    "tangent",
];

/// Keys whose value is an interval (or a set of intervals) of a positive parameter.
const POSITIVE_KEYS: [&str; 12] = [
    "c1",
    "c2",
    "izz",
    "k",
    "izz_u",
    "izz_relaxed_u",
    "k_u",
    "roll_izz_u",
    "roll_k_u",
    "tangent",
    "stiffness",
    "natural_frequency_hz",
];

/// Keys under a positive key that still hold its intervals.
const INHERIT: [&str; 5] = ["uncertain", "default", "noise", "resampled", "interval"];

/// Every interval of a positive parameter in `v`: (path, low, high).
fn positive_intervals(v: &Value, path: &str, positive: bool, out: &mut Vec<(String, f64, f64)>) {
    match v {
        Value::Object(m) => {
            let named = m
                .get("name")
                .and_then(Value::as_str)
                .is_some_and(|n| POSITIVE_NAMES.contains(&n));
            if let Some(Value::Array(ci)) = m.get("ci95") {
                if (positive || named) && ci.len() == 2 {
                    if let (Some(lo), Some(hi)) = (ci[0].as_f64(), ci[1].as_f64()) {
                        out.push((path.to_string(), lo, hi));
                    }
                }
            }
            for (k, x) in m {
                let p = POSITIVE_KEYS.contains(&k.as_str())
                    || (positive && INHERIT.contains(&k.as_str()));
                positive_intervals(x, &format!("{path}.{k}"), p, out);
            }
        }
        Value::Array(a) => {
            // An interval of a positive key written as a bare [low, high].
            if positive && a.len() == 2 && a.iter().all(Value::is_number) {
                let (lo, hi) = (a[0].as_f64().unwrap(), a[1].as_f64().unwrap());
                out.push((path.to_string(), lo, hi));
                return;
            }
            for (i, x) in a.iter().enumerate() {
                positive_intervals(x, &format!("{path}[{i}]"), false, out);
            }
        }
        _ => {}
    }
}

#[test]
fn no_interval_of_a_positive_parameter_reaches_zero_and_derived_intervals_hold_their_values() {
    let folder = bundled_folder();
    let study = vdyn::study::all::run(
        &folder,
        &vdyn::study::all::StudyOptions::default(),
        &mut |_, _| {},
    )
    .unwrap();
    let json = serde_json::to_value(&study).unwrap();
    let mut found = Vec::new();
    positive_intervals(&json, "", false, &mut found);
    // The walk sees the fits' parameters: C1, C2 (2c, small-signal), Izz, k (FRF, roll,
    // time domain), the axle and tyre parameters: well over a hundred intervals.
    assert!(found.len() > 100, "only {} intervals found", found.len());
    let bad: Vec<_> = found
        .iter()
        .filter(|(_, lo, hi)| !(*lo > 0.0 && lo <= hi))
        .collect();
    assert!(bad.is_empty(), "non-positive intervals: {bad:#?}");
    // The loaded car's lane change barely determines k (a Wald interval of about ±360%):
    // positive, and typed not determined by that test; the pseudo-random record determines it.
    let fits = &json["cases"][1]["timedomain"]["fits"];
    assert_eq!(fits[1]["test"], "double lane change");
    assert_eq!(fits[1]["k"]["determination"], "not_determined");
    assert_eq!(fits[2]["k"]["determination"], "determined");
    // The same typed flag on the FRF fits' Izz, k, and on the least-squares magnitudes by
    // their own (noise-only) interval: the lane change's k is determined by that one
    // (±4%), not by its default interval (serial correlation and model form, ±360%).
    let frf = &json["cases"][0]["frf"];
    for key in ["izz_u", "izz_relaxed_u", "k_u", "roll_izz_u"] {
        assert_eq!(
            frf[key]["determination"], "determined",
            "{key}: {}",
            frf[key]
        );
    }
    let k_lsq = &fits[1]["estimates"][1];
    assert_eq!(k_lsq["name"], "k", "{k_lsq}");
    assert_eq!(k_lsq["determination"], "determined", "{k_lsq}");
    // 2i: every mode's interval contains its value.
    let e = &study.eigen;
    assert_eq!(e.interval_method, derived::Method::Sampling);
    for r in &e.rows {
        assert_eq!(r.intervals.len(), r.modes.len());
        for (m, b) in r.modes.iter().zip(&r.intervals) {
            let [lo, hi] = b.natural_frequency_hz;
            assert!(
                lo <= m.natural_frequency_hz && m.natural_frequency_hz <= hi,
                "{r:?}"
            );
            assert!(lo > 0.0 && hi - lo < 0.5 * m.natural_frequency_hz, "{r:?}");
            if m.oscillatory {
                let [lo, hi] = b.damping_ratio;
                assert!(lo <= m.damping_ratio && m.damping_ratio <= hi, "{r:?}");
            }
        }
    }
    // 2j: every response time's interval contains it and stays positive.
    for c in &study.cases {
        assert_eq!(c.jturn.response_times.len(), 3);
        for row in &c.jturn.response_times {
            for (rt, ci) in [
                (row.ay.response_time, row.response_time_ci95[0]),
                (row.r.response_time, row.response_time_ci95[1]),
            ] {
                let (rt, [lo, hi]) = (rt.unwrap(), ci.unwrap());
                assert!(
                    0.0 < lo && lo <= rt && rt <= hi,
                    "{}: {rt} {lo} {hi}",
                    row.source
                );
                // Wider than nothing, narrower than the response time itself.
                assert!(hi - lo > 0.0 && hi - lo < rt, "{}: {lo} {hi}", row.source);
            }
        }
    }
}

/// The committed unloaded fit (the models 2i runs).
fn unloaded() -> CaseModels {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("fits/unloaded.toml");
    CaseModels::from_fit(&p, "unloaded").unwrap()
}

/// The 2-state model's yaw mode at 100 km/h with C1, C2, ln Izz of `p`.
fn rigid_mode(m: &CaseModels, p: &[f64]) -> vdyn::lti::Mode {
    let mut q = m.rigid;
    q.c1 = p[0];
    q.c2 = p[1];
    q.izz = p[2].exp();
    dynamics::yaw_mode(&q.state_space(vdyn::units::kmh_to_ms(100.0)).modes()).unwrap()
}

#[test]
fn sampled_mode_intervals_agree_with_the_delta_method_where_both_apply() {
    // At 100 km/h the 2-state yaw mode is a well-separated complex pair and C1, C2, Izz are
    // known to about ±1-5%: the map is close to linear and the delta method applies. This
    // checks the independent draws of a fit file without joints (the joint draws are
    // checked against the delta method of their covariance below).
    let mut m = unloaded();
    m.joint_rigid = None;
    m.joint_relaxed = None;
    let p = [m.rigid.c1, m.rigid.c2, m.rigid.izz.ln()];
    let s = m.spread.izz_rigid;
    assert!(s > 0.005, "the fit file gives Izz a spread: {s}");
    let c = m.c_cov;
    let cov = vec![
        vec![c[0][0], c[0][1], 0.0],
        vec![c[1][0], c[1][1], 0.0],
        vec![0.0, 0.0, s * s],
    ];
    let sampled = dynamics::mode_intervals(&m, false, 100.0);
    let at = m.rigid.state_space(vdyn::units::kmh_to_ms(100.0)).modes();
    let j = (0..at.len())
        .min_by(|a, b| {
            at[*a]
                .natural_frequency_hz
                .total_cmp(&at[*b].natural_frequency_hz)
        })
        .unwrap();
    for (what, f, band) in [
        (
            "f_n",
            (|q: &[f64], m: &CaseModels| rigid_mode(m, q).natural_frequency_hz)
                as fn(&[f64], &CaseModels) -> f64,
            sampled[j].natural_frequency_hz,
        ),
        (
            "ζ",
            |q: &[f64], m: &CaseModels| rigid_mode(m, q).damping_ratio,
            sampled[j].damping_ratio,
        ),
    ] {
        let d = derived::delta(&p, &cov, |q| f(q, &m)).unwrap();
        let half_delta = 0.5 * (d.ci95[1] - d.ci95[0]);
        let half_sampled = 0.5 * (band[1] - band[0]);
        let centre = 0.5 * (band[0] + band[1]);
        // 1000 draws: each sampled end scatters by about 4% of the half-width (one standard
        // deviation), so the half-widths and centres agree within 12% of it (3 sd).
        assert!(
            (half_sampled / half_delta - 1.0).abs() < 0.12,
            "{what}: sampled ±{half_sampled}, delta ±{half_delta}"
        );
        // The centre also moves by the map's curvature, which the delta method leaves out:
        // for y = f + g·σz + ½f''σ²z² the ends at z = ±1.96 have their midpoint 1.96²·½f''σ²
        // above f; in three dimensions ½ Σ_ij H_ij Σ_ij (H by central differences) stands
        // for ½f''σ².
        let hs: Vec<f64> = (0..3).map(|i| 0.5 * cov[i][i].sqrt()).collect();
        let at = |di: usize, si: f64, dj: usize, sj: f64| {
            let mut q = p;
            q[di] += si * hs[di];
            q[dj] += sj * hs[dj];
            f(&q, &m)
        };
        let mut curvature = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                let h = (at(i, 1.0, j, 1.0) - at(i, 1.0, j, -1.0) - at(i, -1.0, j, 1.0)
                    + at(i, -1.0, j, -1.0))
                    / (4.0 * hs[i] * hs[j]);
                curvature += 0.5 * h * cov[i][j];
            }
        }
        let bend = 1.959_963_984_540_054_f64.powi(2) * curvature.abs();
        assert!(
            (centre - d.value).abs() < 0.12 * half_delta + bend,
            "{what}: sampled centre {centre}, value {}, curvature allowance {bend}",
            d.value
        );
    }
}

#[test]
fn a_sampled_interval_of_one_parameter_is_its_monotone_map_at_the_ends() {
    // Only Izz uncertain (C1, C2 exact): f_n of the 2-state model falls monotonically with
    // Izz, so the 95% interval of f_n is f_n at Izz·e^(±1.96 s), the ends of Izz's interval
    // (a finite perturbation of the parameter, no linearisation).
    let mut m = unloaded();
    m.c_cov = [[0.0; 2]; 2];
    m.spread.izz_rigid = 0.05;
    // The independent draws (a joint would bring its own C1, C2 spread back).
    m.joint_rigid = None;
    m.joint_relaxed = None;
    let sampled = dynamics::mode_intervals(&m, false, 100.0);
    let at = m.rigid.state_space(vdyn::units::kmh_to_ms(100.0)).modes();
    let j = (0..at.len())
        .min_by(|a, b| {
            at[*a]
                .natural_frequency_hz
                .total_cmp(&at[*b].natural_frequency_hz)
        })
        .unwrap();
    let p = |z: f64| [m.rigid.c1, m.rigid.c2, m.rigid.izz.ln() + z * 0.05];
    let z = 1.959_963_984_540_054;
    let (hi, lo) = (
        rigid_mode(&m, &p(-z)).natural_frequency_hz,
        rigid_mode(&m, &p(z)).natural_frequency_hz,
    );
    assert!(hi > lo);
    let band = sampled[j].natural_frequency_hz;
    // The sample quantiles of 1000 normal draws lie within about 0.085 sd of ±1.96 (one
    // standard deviation), i.e. 4% of the half-width: 12% is three of them.
    let half = 0.5 * (hi - lo);
    assert!(
        (band[0] - lo).abs() < 0.12 * half,
        "{band:?} against [{lo}, {hi}]"
    );
    assert!(
        (band[1] - hi).abs() < 0.12 * half,
        "{band:?} against [{lo}, {hi}]"
    );
    // And a wider spread of Izz gives a wider interval (the test can fail).
    m.spread.izz_rigid = 0.10;
    let wider = dynamics::mode_intervals(&m, false, 100.0)[j].natural_frequency_hz;
    assert!(
        wider[1] - wider[0] > 1.8 * (band[1] - band[0]),
        "{wider:?} {band:?}"
    );
}

#[test]
fn positive_intervals_keep_the_wald_width_to_first_order_and_flag_a_decade() {
    let iv = |v: f64, h: f64| vdyn::stats::Interval {
        value: v,
        ci95: [v - h, v + h],
    };
    // ±2%: ln(high/x) is the Wald half-width relative to x.
    let p = derived::positive(&iv(2000.0, 40.0)).unwrap();
    assert!(((p.interval.ci95[1] / 2000.0).ln() - 0.02).abs() < 1e-12);
    assert!(p.determination.determined());
    // The lane change's k of the loaded car: a Wald interval of ±360% becomes a positive one
    // spanning e^(2·3.6), far more than a decade: not determined.
    let p = derived::positive(&iv(179_369.0, 3.606 * 179_369.0)).unwrap();
    assert!(p.interval.ci95[0] > 0.0);
    assert_eq!(
        p.determination,
        derived::Determination::NotDetermined,
        "{p:?}"
    );
    assert_eq!(p.determination.to_string(), "not determined by this test");
    // Just below a decade: determined (ratio e^(2s) = 9.9).
    let s = 0.5 * 9.9f64.ln();
    let p = derived::positive(&iv(1.0, s)).unwrap();
    assert!(p.determination.determined(), "{p:?}");
}

/// A joint distribution of `names` with standard deviations `sd` and correlation `rho`.
fn joint(names: &[&str], sd: &[f64], rho: &[&[f64]]) -> vdyn::ident::frf_uncertainty::Joint {
    let j = vdyn::ident::frf_uncertainty::Joint {
        parameters: names.iter().map(|s| s.to_string()).collect(),
        std_dev: sd.to_vec(),
        correlation: rho.iter().map(|r| r.to_vec()).collect(),
    };
    assert_eq!(j.problem(names), None, "{j:?}");
    j
}

/// The covariance, in the coordinates the draws perturb (C1, C2 linear, the positive fitted
/// parameters `log[i]` on the log scale), of joint `j` at the values `x`.
fn draw_covariance(
    j: &vdyn::ident::frf_uncertainty::Joint,
    x: &[f64],
    log: &[bool],
) -> Vec<Vec<f64>> {
    let s: Vec<f64> = (0..x.len())
        .map(|i| {
            if log[i] {
                j.std_dev[i] / x[i]
            } else {
                j.std_dev[i]
            }
        })
        .collect();
    (0..x.len())
        .map(|a| {
            (0..x.len())
                .map(|b| s[a] * s[b] * j.correlation[a][b])
                .collect()
        })
        .collect()
}

/// The half-width of an interval.
fn half(b: [f64; 2]) -> f64 {
    0.5 * (b[1] - b[0])
}

#[test]
fn joint_draws_of_c_and_izz_agree_with_the_delta_method_of_their_covariance() {
    // C1, C2 ±4%, Izz ±4%, Izz correlated with C1 and C2 (0.7 each): the fit moves Izz with
    // the C it holds. The delta method with the full covariance is the reference; the same
    // spreads drawn independently give a clearly wider interval of f_n, so the test sees
    // whether the draws use the correlation.
    let mut m = unloaded();
    let p = m.rigid;
    let sd = [0.04 * p.c1, 0.04 * p.c2, 0.04 * p.izz];
    let rho: [&[f64]; 3] = [&[1.0, 0.5, 0.7], &[0.5, 1.0, 0.7], &[0.7, 0.7, 1.0]];
    let names = ["c1_n_per_rad", "c2_n_per_rad", "izz_kgm2"];
    m.joint_rigid = Some(joint(&names, &sd, &rho));
    let x = [p.c1, p.c2, p.izz.ln()];
    let cov = draw_covariance(
        m.joint_rigid.as_ref().unwrap(),
        &[p.c1, p.c2, p.izz],
        &[false, false, true],
    );
    let mut independent = cov.clone();
    for (a, b) in [(0, 2), (2, 0), (1, 2), (2, 1)] {
        independent[a][b] = 0.0;
    }
    let sampled = dynamics::mode_intervals(&m, false, 100.0);
    let at = p.state_space(vdyn::units::kmh_to_ms(100.0)).modes();
    let j = (0..at.len())
        .min_by(|a, b| {
            at[*a]
                .natural_frequency_hz
                .total_cmp(&at[*b].natural_frequency_hz)
        })
        .unwrap();
    let fnat = |q: &[f64]| rigid_mode(&m, q).natural_frequency_hz;
    let zeta = |q: &[f64]| rigid_mode(&m, q).damping_ratio;
    for (what, f, band) in [
        (
            "f_n",
            &fnat as &dyn Fn(&[f64]) -> f64,
            sampled[j].natural_frequency_hz,
        ),
        ("ζ", &zeta, sampled[j].damping_ratio),
    ] {
        let d = derived::delta(&x, &cov, f).unwrap();
        let d0 = derived::delta(&x, &independent, f).unwrap();
        let (h, h0, hs) = (half(d.ci95), half(d0.ci95), half(band));
        // 1000 draws: each sampled end scatters by about 4% of the half-width (one standard
        // deviation): 12% is three; ±4% parameters keep the map close to linear.
        assert!(
            (hs / h - 1.0).abs() < 0.12,
            "{what}: sampled ±{hs}, delta ±{h}"
        );
        // f_n ∝ √(C/Izz) to first order: Izz moving with C narrows its interval.
        if what == "f_n" {
            // (Independent draws would also fail the sampled-against-delta check above.)
            assert!(
                h < 0.9 * h0,
                "the correlation should narrow f_n's interval: ±{h} against ±{h0} independent"
            );
        }
    }
}

/// The mode of roll model `rm` at `u` nearest in the complex plane to `to`.
fn nearest_mode(
    rm: &vdyn::model::single_track_roll::RollModel,
    u: f64,
    to: &vdyn::lti::Mode,
) -> vdyn::lti::Mode {
    let ms = rm.state_space(u).modes();
    let dist = |x: &vdyn::lti::Mode| (x.re - to.re).hypot(x.im - to.im);
    ms.into_iter()
        .min_by(|a, b| dist(a).total_cmp(&dist(b)))
        .unwrap()
}

#[test]
fn the_roll_models_modes_get_intervals_that_agree_with_the_delta_method() {
    // The committed roll + relaxation model of the unloaded car with a joint distribution of
    // C1, C2, Izz, k, K_φ, D_φ, e1 (±1% each, e1 ±700 N/rad, correlated): the roll mode's
    // and the yaw mode's sampled f_n and ζ at 100 km/h against the delta method. The two
    // modes lie close (1.3 and 1.5 Hz) and couple, so f_n is markedly nonlinear in the
    // parameters: at ±3% the sampled interval of the roll mode is 12% wider than the delta
    // method's (that is why 2i samples); at ±1% the map is close to linear.
    let mut m = unloaded();
    let rm = m.roll.unwrap();
    let k = rm.k.expect("roll + relaxation");
    let q = rm.roll;
    let x0 = [rm.p.c1, rm.p.c2, rm.p.izz, k, q.k_phi, q.d_phi, q.e1];
    let sd: Vec<f64> = x0.iter().take(6).map(|v| 0.01 * v).chain([700.0]).collect();
    let rho: [&[f64]; 7] = [
        &[1.0, 0.3, 0.6, 0.0, 0.0, 0.0, 0.0],
        &[0.3, 1.0, 0.2, 0.0, 0.0, 0.0, 0.0],
        &[0.6, 0.2, 1.0, 0.2, 0.5, 0.0, 0.0],
        &[0.0, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0],
        &[0.0, 0.0, 0.5, 0.0, 1.0, -0.4, 0.1],
        &[0.0, 0.0, 0.0, 0.0, -0.4, 1.0, 0.0],
        &[0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 1.0],
    ];
    let names = [
        "c1_n_per_rad",
        "c2_n_per_rad",
        "izz_kgm2",
        "k_n_per_m",
        "k_phi_nm_per_rad",
        "d_phi_nms_per_rad",
        "e1_n_per_rad",
    ];
    m.roll_joint = Some(joint(&names, &sd, &rho));
    m.roll_chosen = true;
    let log = [false, false, true, true, true, true, false];
    let cov = draw_covariance(m.roll_joint.as_ref().unwrap(), &x0, &log);
    let x: Vec<f64> = x0
        .iter()
        .zip(log)
        .map(|(v, l)| if l { v.ln() } else { *v })
        .collect();
    let model = |p: &[f64]| {
        let mut r = rm;
        (r.p.c1, r.p.c2, r.p.izz) = (p[0], p[1], p[2].exp());
        r.k = Some(p[3].exp());
        (r.roll.k_phi, r.roll.d_phi, r.roll.e1) = (p[4].exp(), p[5].exp(), p[6]);
        r
    };
    let u = vdyn::units::kmh_to_ms(100.0);
    let e = dynamics::eigen(&[m.clone()], &[100.0]).unwrap();
    let row = &e.roll_rows[0];
    assert_eq!(row.intervals.len(), row.modes.len());
    let roll = row.roll_mode.clone().unwrap();
    let yaw = dynamics::yaw_mode(&row.modes).unwrap();
    for (name, mode) in [("roll", roll), ("yaw", yaw)] {
        let j = row.modes.iter().position(|x| *x == mode).unwrap();
        let b = row.intervals[j];
        assert!(
            mode.oscillatory && b.oscillatory_share == 1.0,
            "{name}: {b:?}"
        );
        let fnat = |p: &[f64]| nearest_mode(&model(p), u, &mode).natural_frequency_hz;
        let zeta = |p: &[f64]| nearest_mode(&model(p), u, &mode).damping_ratio;
        for (what, f, band) in [
            (
                "f_n",
                &fnat as &dyn Fn(&[f64]) -> f64,
                b.natural_frequency_hz,
            ),
            ("ζ", &zeta, b.damping_ratio),
        ] {
            let d = derived::delta(&x, &cov, f).unwrap();
            let (h, hs) = (half(d.ci95), half(band));
            // As above: 12% is three standard deviations of the sampled ends.
            assert!(
                (hs / h - 1.0).abs() < 0.12,
                "{name} {what}: sampled ±{hs}, delta ±{h}"
            );
            assert!(band[0] <= d.value && d.value <= band[1], "{name} {what}");
        }
    }
    // Without a joint (a fit file of older vdyn) the roll rows carry no intervals.
    m.roll_joint = None;
    let e = dynamics::eigen(&[m], &[100.0]).unwrap();
    assert!(e.roll_rows[0].intervals.is_empty());
}

#[test]
fn the_joint_of_a_real_fit_holds_how_a_refit_moves_the_parameters_with_c() {
    // The unloaded car's random-steer fits. The joint says cov(θ, C1)/σ1 = ρ(θ, C1)·s_θ: the
    // change of θ when C moves to its expectation given C1 + σ1 (C1 + σ1, C2 + Σ12/σ1), here
    // scaled to half of it. The reference is that refit itself, at a finite step (the joint
    // was made from central differences of 1e-3 of C): 5% of the predicted change covers the
    // map's curvature over the step.
    let folder = bundled_folder();
    let vf = vdyn::io::config::VehicleFile::load(&data_dir().join("vehicle.toml")).unwrap();
    let veh = vf
        .case(&data_dir().join("vehicle.toml"), "unloaded")
        .unwrap();
    let cs = vdyn::study::cornering::run(&folder, &vf, &veh, Default::default()).unwrap();
    let s = vdyn::study::frf::after_cornering(&folder, &vf, &cs, Default::default()).unwrap();
    let c = s.c_covariance;
    let s1 = c[0][0].sqrt();
    // Half a standard deviation: the roll model's K_φ bends over a whole one (6% off the
    // linear prediction on the mounted-sensor data).
    let step = 0.5;
    let mut b = s.base;
    b.c1 += step * s1;
    b.c2 += step * c[1][0] / s1;
    let (u, idx) = (s.speed_ms, &s.result.band_idx);
    let predicted = |j: &vdyn::ident::frf_uncertainty::Joint, key: &str| {
        step * j.rho(key, "c1_n_per_rad") * j.std_dev[j.index(key).unwrap()]
    };
    let check = |what: &str, moved: f64, at: f64, pred: f64| {
        assert!(
            ((moved - at) - pred).abs() < 0.05 * pred.abs() + 1e-9 * at.abs(),
            "{what}: refit moves {} against the joint's {pred}",
            moved - at
        );
        assert!(pred.abs() > 1e-5 * at.abs(), "{what}: C moves it: {pred}");
    };
    let y0 = s.result.yaw.values();
    let y = vdyn::ident::frf::refit(&s.data, b, u, idx, &y0, false, "t").unwrap();
    check("Izz", y[0], y0[0], predicted(&s.joint_rigid, "izz_kgm2"));
    let r0 = s.result.relax.values();
    let r = vdyn::ident::frf::refit(&s.data, b, u, idx, &r0, true, "t").unwrap();
    check(
        "Izz (relaxation)",
        r[0],
        r0[0],
        predicted(&s.joint_relaxed, "izz_kgm2"),
    );
    check("k", r[1], r0[1], predicted(&s.joint_relaxed, "k_n_per_m"));
    // The roll model that goes with the data's choice: K_φ.
    let which = s.roll_model_for(s.chosen);
    let rf = s.roll_fit(which).unwrap();
    let nested: Vec<f64> = rf
        .fit
        .values()
        .into_iter()
        .take(1 + usize::from(rf.relaxation))
        .collect();
    let moved = vdyn::ident::frf_roll::fit_roll(
        &s.data,
        idx,
        b,
        s.roll_given,
        u,
        rf.relaxation,
        vdyn::ident::frf_roll::WarmStart {
            nested: &nested,
            roll: Some(rf),
        },
        "t",
    )
    .unwrap();
    check(
        "K_φ",
        moved.model.roll.k_phi,
        rf.model.roll.k_phi,
        predicted(&s.roll_joint, "k_phi_nm_per_rad"),
    );
    // The own spread: ±1.96 standard deviations span each printed (log-scale) interval.
    for (j, key, iv) in [
        (&s.joint_rigid, "izz_kgm2", s.izz()),
        (&s.joint_relaxed, "k_n_per_m", s.k()),
    ] {
        let sd = j.std_dev[j.index(key).unwrap()];
        let h = iv.value * (iv.ci95[1] / iv.value).ln() / 1.959_963_984_540_054;
        assert!((sd / h - 1.0).abs() < 1e-9, "{key}: {sd} against {h}");
    }
}

#[test]
fn the_fit_file_keeps_the_joint_eigen_draws_from_it_and_a_broken_one_is_refused() {
    let w = crate::common::tempdir().unwrap();
    let data = w.path().join("data");
    std::fs::create_dir_all(&data).unwrap();
    for f in std::fs::read_dir(data_dir()).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, data.join(f.file_name().unwrap())).unwrap();
    }
    let run = |a: &[&str]| vdyn(w.path(), a);
    for a in [
        &["fit", "cornering", "--case", "unloaded", "--no-figures"][..],
        &[
            "fit",
            "frf",
            "--case",
            "unloaded",
            "--relaxation",
            "--no-figures",
        ][..],
    ] {
        let r = run(a);
        assert_eq!(r.code, 0, "{a:?}: {}", r.stderr);
    }
    let fit = w.path().join("fits/unloaded.toml");
    let text = std::fs::read_to_string(&fit).unwrap();
    for t in ["[yaw_inertia.joint]", "[relaxation.joint]"] {
        assert!(text.contains(t), "{t} missing:\n{text}");
    }
    let eigen = |extra: &[&str]| {
        let mut a = vec![
            "eigen",
            "--case",
            "unloaded",
            "--no-figures",
            "--speeds",
            "100",
        ];
        a.extend(extra);
        run(&a)
    };
    let r = eigen(&[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("joint draws") && !r.stdout.contains("independent"),
        "{}",
        r.stdout
    );
    // An asymmetric correlation matrix: refused naming the table and the fix.
    let table: toml::Table = toml::from_str(&text).unwrap();
    let rho = table["relaxation"]["joint"]["correlation"][0][2]
        .as_float()
        .unwrap();
    let line = |r: f64| format!("{r:?}");
    let edited = text.replacen(&line(rho), "0.999", 1);
    assert_ne!(edited, text);
    std::fs::write(&fit, &edited).unwrap();
    let r = eigen(&[]);
    assert_input_error(&r, "[relaxation.joint]");
    assert!(r.stderr.contains("symmetric"), "{}", r.stderr);
    // Without the tables (a file of older vdyn): read, and drawn independently, said so.
    let older: String = {
        let mut t: toml::Table = toml::from_str(&text).unwrap();
        for s in ["yaw_inertia", "relaxation"] {
            t[s].as_table_mut().unwrap().remove("joint");
        }
        toml::to_string(&t).unwrap()
    };
    std::fs::write(&fit, older).unwrap();
    let r = eigen(&[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("independent of C1, C2"), "{}", r.stdout);
}

/// y = a x + b with unit-weighted residuals, a a magnitude (positive bounds), b an offset.
struct Line {
    x: Vec<f64>,
    y: Vec<f64>,
    sigma: f64,
}

impl vdyn::ident::lsq::Problem for Line {
    fn names(&self) -> Vec<String> {
        vec!["a".into(), "b".into()]
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        self.x
            .iter()
            .zip(&self.y)
            .map(|(x, y)| (y - p[0] * x - p[1]) / self.sigma)
            .collect()
    }
}

#[test]
fn every_least_squares_magnitude_carries_the_not_determined_flag_of_the_one_rule() {
    // The same line, y = 2x + 1 with a ±σ alternating error, on a wide and on a narrow
    // range of x: the slope's standard error is σ/√Σ(x − x̄)² (closed form), so the narrow
    // range leaves the slope undetermined (its log interval spans far more than a decade)
    // and the wide one determines it. The offset b may be negative: it carries no flag.
    let fit = |span: f64, sigma: f64| {
        let x: Vec<f64> = (0..40).map(|i| span * i as f64 / 39.0).collect();
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, x)| 2.0 * x + 1.0 + if i % 2 == 0 { sigma } else { -sigma })
            .collect();
        let p = Line { x, y, sigma };
        vdyn::ident::lsq::solve(&p, &[1.0, 0.0], &[(1e-3, 1e3), (-100.0, 100.0)], "line").unwrap()
    };
    let wide = fit(10.0, 0.01);
    let narrow = fit(0.1, 0.5);
    use vdyn::stats::Determination::{Determined, NotDetermined};
    assert_eq!(
        wide.estimates[0].determination,
        Some(Determined),
        "{wide:?}"
    );
    assert_eq!(
        narrow.estimates[0].determination,
        Some(NotDetermined),
        "{narrow:?}"
    );
    for f in [&wide, &narrow] {
        assert_eq!(f.estimates[1].determination, None);
        let e = &f.estimates[0];
        let iv = vdyn::stats::Interval {
            value: e.value,
            ci95: e.ci95,
        };
        assert_eq!(e.determination, Some(derived::Determination::of(&iv)));
    }
    // The wording the CLI and the report append.
    assert_eq!(
        vdyn::study::wording::undetermined_note(narrow.estimates[0].determination),
        ", not determined by this test"
    );
    assert_eq!(
        vdyn::study::wording::undetermined_note(Some(Determined)),
        ""
    );
}
