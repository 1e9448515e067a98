//! The unit tests of `vdyn::signal::mounting` (src/signal/mounting.rs).

use vdyn::measurement::HandlingData;
use vdyn::signal::mounting::*;

/// The corrections written as whole-record vectors, one step after another, as the
/// module doc states them: the reference the one-pass [`correct`] must reproduce.
fn correct_by_vectors(d: &mut HandlingData, m: &Mounting) -> Effects {
    let n0 = d.t.len();
    let (first, end) = if m.delays.iter().all(|x| *x == 0.0) {
        (0, n0)
    } else {
        kept(n0, 1.0 / d.fs, &m.delays)
    };
    let dt = 1.0 / d.fs;
    if (first, end) != (0, n0) {
        let sh = |x: &Vec<f64>, delay: f64| shift(x, delay, dt, first, end);
        d.delta_s = sh(&d.delta_s, m.delays[0]);
        d.ay = sh(&d.ay, m.delays[1]);
        d.r = sh(&d.r, m.delays[2]);
        d.beta = d.beta.as_ref().map(|b| sh(b, m.delays[3]));
        d.roll = d.roll.as_ref().map(|x| sh(x, m.delays[4]));
        d.vx = sh(&d.vx, m.delays[5]);
        d.t = d.t[first..end].to_vec();
    }
    let body_fixed = m.imu.is_some_and(|(_, b)| b);
    let (phi, roll) = match (&d.roll, m.roll_gradient) {
        (Some(x), _) => (Some(x.clone()), RollSource::Channel),
        (None, Some(k)) if body_fixed => {
            let s = 1.0 + m.g * k;
            let phi = d.ay.iter().map(|a| k * a / s).collect();
            (Some(phi), RollSource::Gradient(k))
        }
        (None, _) if body_fixed => (None, RollSource::Unknown),
        _ => (None, RollSource::NotNeeded),
    };
    let n = d.ay.len();
    let p = phi.as_ref().map_or(vec![0.0; n], |x| {
        derivative_cubic_over(x, d.fs, ROLL_HALF_WINDOW_S)
    });
    let p_dot = derivative_cubic_over(&p, d.fs, ROLL_HALF_WINDOW_S);
    let (mut lever, mut frame) = (vec![0.0; n], vec![0.0; n]);
    if let Some((rho, _)) = m.imu {
        let r_dot = derivative_cubic(&d.r, d.fs);
        for k in 0..n {
            let r = d.r[k];
            lever[k] = -r_dot[k] * rho[0] + p_dot[k] * rho[2] + (r * r + p[k] * p[k]) * rho[1];
            d.ay[k] += lever[k];
        }
    }
    if let (true, Some(phi)) = (body_fixed, &phi) {
        for k in 0..n {
            let (s, c) = phi[k].sin_cos();
            let a = (d.ay[k] - m.g * s) / c;
            frame[k] = a - d.ay[k];
            d.ay[k] = a;
            d.r[k] /= c;
        }
    }
    let mut beta = None;
    if let (Some(rho), Some(b)) = (m.slip, d.beta.as_mut()) {
        for k in 0..n {
            let (u, r) = (d.vx[k], d.r[k]);
            if u < MIN_SPEED {
                continue;
            }
            let cos_phi = phi.as_ref().map_or(1.0, |x| x[k].cos());
            let v = b[k].tan() * (u - r * rho[1]) / cos_phi - r * rho[0] + p[k] * rho[2];
            let new = (v / u).atan();
            if beta.is_none_or(|(rb, _, _): (f64, f64, f64)| r.abs() > rb.abs()) {
                beta = Some((r, u, new - b[k]));
            }
            b[k] = new;
        }
    }
    let k = (0..n)
        .max_by(|&i, &j| d.ay[i].abs().total_cmp(&d.ay[j].abs()))
        .unwrap_or(0);
    let at = |v: &[f64]| v.get(k).copied().unwrap_or(0.0);
    Effects {
        trimmed: (first, n0 - end),
        roll,
        ay: at(&d.ay),
        phi: phi.as_deref().map_or(0.0, at),
        lever: at(&lever),
        frame: at(&frame),
        beta,
    }
}

/// A random-steer-like record of `n` samples at 100 Hz with every channel.
fn record(n: usize) -> HandlingData {
    let t: Vec<f64> = (0..n).map(|k| k as f64 / 100.0).collect();
    let wave = |a: f64, f: f64, ph: f64| -> Vec<f64> {
        t.iter()
            .map(|t| a * ((f * t + ph).sin() + 0.3 * (2.7 * f * t).cos()))
            .collect()
    };
    HandlingData {
        path: "x.mat".into(),
        vx: t.iter().map(|t| 20.0 + 0.3 * t.sin()).collect(),
        ay: wave(4.0, 3.1, 0.2),
        r: wave(0.2, 3.0, 0.5),
        delta_s: wave(0.5, 2.9, 0.0),
        beta: Some(wave(0.01, 3.3, 0.9)),
        run: Some(t.iter().map(|t| (t * 0.5).floor()).collect()),
        roll: Some(wave(0.02, 3.05, 0.4)),
        fs: 100.0,
        t,
    }
}

#[test]
fn the_one_pass_correction_equals_the_step_by_step_vectors_bit_for_bit() {
    let imu = ([0.25, -0.05, -0.2], true);
    let cases = [
        (Some(imu), true, [0.02, 0.0, 0.0, -0.015, 0.01, 0.0]),
        (Some(imu), false, [0.0; 6]),
        (
            Some(([0.25, 0.0, -0.2], false)),
            true,
            [0.0, 0.005, 0.0, 0.0, 0.0, 0.0],
        ),
        (None, true, [0.0; 6]),
    ];
    for n in [0, 1, 9, 14, 15, 16, 40, 700] {
        for (imu, channel, delays) in cases {
            for gradient in [None, Some(0.004)] {
                let m = Mounting {
                    imu,
                    slip: Some([1.8, 0.0, -0.3]),
                    delays,
                    roll_gradient: gradient,
                    g: 9.81,
                };
                let mut a = record(n);
                if !channel {
                    a.roll = None;
                }
                let mut b = a.clone();
                let ea = correct(&mut a, &m);
                let eb = correct_by_vectors(&mut b, &m);
                let what = format!("n {n}, imu {imu:?}, roll {channel}, K {gradient:?}");
                assert_eq!(ea, eb, "{what}");
                for (x, y) in [(&a.ay, &b.ay), (&a.r, &b.r), (&a.t, &b.t), (&a.vx, &b.vx)] {
                    assert_eq!(x, y, "{what}");
                }
                assert_eq!(a.beta, b.beta, "{what}");
                assert_eq!(a.delta_s, b.delta_s, "{what}");
                assert_eq!(a.roll, b.roll, "{what}");
            }
        }
    }
}

#[test]
fn kept_samples_and_shift_read_each_channel_at_t_plus_its_delay() {
    // 10 samples at 0.01 s; a channel 0.02 s late loses the last 2, one 0.015 s early the
    // first 2 (1.5 samples, rounded up).
    assert_eq!(kept(10, 0.01, &[0.02, -0.015]), (2, 8));
    let x: Vec<f64> = (0..10).map(|k| 3.0 * k as f64).collect();
    assert_eq!(
        shift(&x, 0.02, 0.01, 0, 8),
        (2..10).map(|k| 3.0 * k as f64).collect::<Vec<_>>()
    );
    // A fractional delay of a linear signal is exact with linear interpolation.
    let y = shift(&x, 0.005, 0.01, 0, 9);
    for (k, v) in y.iter().enumerate() {
        assert!((v - 3.0 * (k as f64 + 0.5)).abs() < 1e-12);
    }
}

#[test]
fn the_slope_derivative_is_exact_on_a_quadratic_and_within_its_stated_gain_on_a_sine() {
    let fs = 100.0;
    let q: Vec<f64> = (0..200).map(|k| (k as f64 / fs).powi(2)).collect();
    let dq = derivative(&q, fs);
    for (k, v) in dq.iter().enumerate().take(197).skip(3) {
        assert!((v - 2.0 * k as f64 / fs).abs() < 1e-9, "{k}");
    }
    // 2 Hz: gain 1 − (ωT)² Σj⁴/(6Σj²) = 1 − 0.0158·98/84 = 0.9816 for M = 3.
    let w = 2.0 * std::f64::consts::PI * 2.0;
    let s: Vec<f64> = (0..400).map(|k| (w * k as f64 / fs).sin()).collect();
    let ds = derivative(&s, fs);
    let gain = ds[100] / (w * (w * 100.0 / fs).cos());
    let predicted = 1.0 - (w / fs).powi(2) * 98.0 / (6.0 * 14.0);
    assert!((gain - predicted).abs() < 2e-4, "{gain} {predicted}");
}

#[test]
fn the_cubic_derivative_is_exact_on_a_cubic_and_has_its_stated_gain_on_sines() {
    let fs = 100.0;
    let c: Vec<f64> = (0..200)
        .map(|k| {
            let t = k as f64 / fs;
            t * t * t - 0.5 * t * t + 2.0 * t
        })
        .collect();
    let dc = derivative_cubic(&c, fs);
    for (k, v) in dc.iter().enumerate().take(195).skip(5) {
        let t = k as f64 / fs;
        assert!((v - (3.0 * t * t - t + 2.0)).abs() < 1e-9, "{k}");
    }
    // The gain Σ 2 c_j sin(jωT)/ω of the module doc, computed here from the cubic's
    // normal equations for M = 5 (S2 = 110, S4 = 1958, S6 = 41030): 0.9996 at 2 Hz and
    // 0.9940 at 4 Hz, stated in the module doc to 0.01%.
    let (s2, s4, s6) = (110.0, 1958.0, 41030.0);
    for (f, stated) in [(2.0, 0.9996), (4.0, 0.9940)] {
        let w = 2.0 * std::f64::consts::PI * f;
        let s: Vec<f64> = (0..400).map(|k| (w * k as f64 / fs).sin()).collect();
        let ds = derivative_cubic(&s, fs);
        let gain = ds[100] / (w * (w * 100.0 / fs).cos());
        let closed: f64 = (1..=5)
            .map(|j| {
                let j = j as f64;
                2.0 * (s6 * j - s4 * j.powi(3)) / (s2 * s6 - s4 * s4) * (j * w / fs).sin()
            })
            .sum::<f64>()
            * fs
            / w;
        assert!((gain - closed).abs() < 1e-9, "{f} Hz: {gain} {closed}");
        assert!((gain - stated).abs() < 1e-4, "{f} Hz: {gain} {stated}");
    }
}
