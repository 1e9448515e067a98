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
    // known to about ±1-5%: the map is close to linear and the delta method applies.
    let m = unloaded();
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
        assert!(
            (centre - d.value).abs() < 0.12 * half_delta,
            "{what}: sampled centre {centre}, value {}",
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
