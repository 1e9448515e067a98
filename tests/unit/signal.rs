//! The unit tests of `vdyn::signal` (src/signal/mod.rs).

use num_complex::Complex64;
use vdyn::signal::*;
use vdyn::synth::rng::Rng;

#[test]
fn white_noise_psd_is_flat_at_2_s2_over_fs() {
    let mut rng = Rng::new(7);
    let s = 0.7;
    let fs = 100.0;
    let x: Vec<f64> = (0..200_000).map(|_| s * rng.normal()).collect();
    let (f, p) = Welch::new(fs, 256).psd(&x, "noise").unwrap();
    let level = 2.0 * s * s / fs;
    // Interior bins averaged: the mean of ~128 bins of ~1500 segments each is within 1%.
    let inner: Vec<f64> = p[5..p.len() - 5].to_vec();
    let m = mean(&inner);
    assert!((m / level - 1.0).abs() < 0.01, "{m} vs {level}");
    assert_eq!(f.len(), 129);
}

#[test]
fn sine_amplitude_and_parseval() {
    let fs = 200.0;
    let a = 1.3;
    let f0 = 12.5; // on a bin of nperseg = 512 (df = 0.390625 Hz · 32)
    let x: Vec<f64> = (0..51200)
        .map(|i| a * (2.0 * std::f64::consts::PI * f0 * i as f64 / fs).sin())
        .collect();
    let w = Welch::new(fs, 512);
    let (f, p) = w.psd(&x, "sine").unwrap();
    let df = f[1] - f[0];
    // Power = Σ P df = a²/2 (Parseval), whatever the window spreads.
    let power: f64 = p.iter().sum::<f64>() * df;
    assert!((power / (a * a / 2.0) - 1.0).abs() < 1e-3, "power {power}");
    // Amplitude from the peak: Hann's equivalent noise bandwidth is 1.5 bins.
    let k = p
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.total_cmp(y.1))
        .unwrap()
        .0;
    assert!((f[k] - f0).abs() < 1e-9);
    let amp = (2.0 * p[k] * 1.5 * df).sqrt();
    assert!((amp / a - 1.0).abs() < 1e-3, "amp {amp}");
}

fn first_order_filter(x: &[f64], alpha: f64) -> Vec<f64> {
    // y[k] = alpha y[k-1] + (1 - alpha) x[k]; H(z) = (1-α) / (1 - α z⁻¹).
    let mut y = vec![0.0; x.len()];
    for k in 0..x.len() {
        y[k] = (1.0 - alpha) * x[k] + if k > 0 { alpha * y[k - 1] } else { 0.0 };
    }
    y
}

#[test]
fn h1_recovers_a_known_filter_and_coherence() {
    let mut rng = Rng::new(3);
    let fs = 100.0;
    let x: Vec<f64> = (0..100_000).map(|_| rng.normal()).collect();
    let alpha = 0.8;
    let y = first_order_filter(&x, alpha);
    // Leakage bias of H1 is of the order of the filter memory over the window length
    // (about 4/2048 here), well inside the 1% tolerance.
    let w = Welch::new(fs, 2048);
    let est = w.h1(&x, &y, "filter").unwrap();
    for k in 1..est.f.len() - 1 {
        let z = Complex64::from_polar(1.0, -2.0 * std::f64::consts::PI * est.f[k] / fs);
        let h = (1.0 - alpha) / (1.0 - alpha * z);
        assert!(
            (est.h[k] - h).norm() < 0.01 * h.norm(),
            "f = {}: {} vs {}",
            est.f[k],
            est.h[k],
            h
        );
        assert!(est.coherence[k] > 0.99, "coh {}", est.coherence[k]);
    }
    let noisy: Vec<f64> = y.iter().map(|v| v + 0.3 * rng.normal()).collect();
    let est2 = w.h1(&x, &noisy, "filter").unwrap();
    let mc = mean(&est2.coherence[1..est2.f.len() - 1]);
    assert!(mc < 0.9, "coherence with output noise {mc}");
    // H1 stays unbiased under output noise: the ratio to the true H averaged over 200
    // bins (random error ~6% per bin, ~0.5% in the mean) is 1 within 2%.
    let mut ratio = Complex64::new(0.0, 0.0);
    for k in 5..205 {
        let z = Complex64::from_polar(1.0, -2.0 * std::f64::consts::PI * est2.f[k] / fs);
        ratio += est2.h[k] / ((1.0 - alpha) / (1.0 - alpha * z)) / 200.0;
    }
    assert!((ratio - 1.0).norm() < 0.02, "mean ratio {ratio}");
}

#[test]
fn line_fit_exact_and_interval() {
    let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
    let y: Vec<f64> = x.iter().map(|v| 2.0 - 0.5 * v).collect();
    let l = line_fit(&x, &y).unwrap();
    assert!((l.slope + 0.5).abs() < 1e-12 && (l.intercept - 2.0).abs() < 1e-12);
    assert!(l.slope_ci95 < 1e-12);
}

#[test]
fn matches_scipy_welch_csd_and_coherence() {
    // Reference values from scipy 1.17: welch/csd/coherence(x[, y], fs=10, nperseg=64)
    // with the defaults (Hann, 50% overlap, constant detrend, density, one-sided).
    let x: Vec<f64> = (0..1000)
        .map(|i| {
            let n = i as f64;
            (0.3 * n).sin() + 0.5 * (1.7 * n).cos() + 0.001 * n
        })
        .collect();
    let y: Vec<f64> = (0..1000)
        .map(|i| 0.7 * x[(i + 1000 - 3) % 1000] + (0.05 * i as f64).sin())
        .collect();
    let w = Welch::new(10.0, 64);
    let (_, p) = w.psd(&x, "x").unwrap();
    let psd = [
        (0, 0.00114869285217435),
        (1, 0.0007362407285506821),
        (5, 0.0002244684395725358),
        (10, 3.188469975087527e-07),
        (20, 0.0001367492310221001),
        (32, 3.550255160307867e-09),
    ];
    for (k, v) in psd {
        assert!(
            (p[k] - v).abs() <= 1e-9 * v.abs(),
            "psd[{k}] {} vs {v}",
            p[k]
        );
    }
    let c = w.csd(&x, &y, "xy").unwrap();
    let csd = [
        (1, -0.0001037583411473192, 0.001117392444886351),
        (5, 9.949335600780995e-05, -0.0001226819679257358),
        (10, 1.194168544877486e-07, 1.533101163373495e-07),
        (20, 3.605152408473553e-05, 8.863352819038096e-05),
    ];
    for (k, re, im) in csd {
        let v = Complex64::new(re, im);
        assert!(
            (c.p[k] - v).norm() <= 1e-9 * v.norm(),
            "csd[{k}] {} vs {v}",
            c.p[k]
        );
    }
    let h = w.h1(&x, &y, "xy").unwrap();
    for (k, v) in [
        (1, 0.002578458089014803),
        (5, 0.7504946375266224),
        (10, 0.1808006315141089),
        (20, 0.9998712005763076),
    ] {
        assert!(
            (h.coherence[k] - v).abs() <= 1e-9,
            "coh[{k}] {} vs {v}",
            h.coherence[k]
        );
    }
}

#[test]
fn too_short_record_is_an_error() {
    let e = Welch::new(100.0, 256)
        .psd(&[0.0; 100], "x.mat")
        .unwrap_err();
    assert!(e.to_string().contains("shorter than one window"));
}
