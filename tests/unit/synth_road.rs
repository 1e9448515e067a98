//! The unit tests of `vdyn::synth::road` (src/synth/road.rs).

use vdyn::signal::{iso8608, Welch};
use vdyn::synth::rng::Rng;
use vdyn::synth::road::*;

#[test]
fn generated_roads_are_classified_right_for_classes_a_to_e() {
    for (i, c) in ['A', 'B', 'C', 'D', 'E'].iter().enumerate() {
        let gd = iso8608::class_mean(i);
        let mut rng = Rng::new(100 + i as u64);
        let (zl, zr) = generate(gd, 2.0, 12000, 0.05, &mut rng);
        for z in [&zl, &zr] {
            let (f, p) = Welch::new(20.0, 2048).psd(z, "road").unwrap();
            let cl = iso8608::estimate(&f, &p, 0.02, 2.83, 2.0).unwrap();
            assert_eq!(cl.class, *c, "Gd {} vs {}", cl.gd_n0, gd);
            // Estimate within 25% of the target (a class spans a factor of 4).
            assert!((cl.gd_n0 / gd - 1.0).abs() < 0.25, "{} vs {gd}", cl.gd_n0);
        }
    }
}

#[test]
fn track_coherence_follows_the_model() {
    let mut rng = Rng::new(9);
    let (zl, zr) = generate(64e-6, 2.0, 100_000, 0.05, &mut rng);
    let est = Welch::new(20.0, 1024).h1(&zl, &zr, "road").unwrap();
    // Averaged over bands: a single bin's estimate from ~195 segments scatters by ~0.05.
    for (lo, hi) in [(0.03, 0.1), (0.1, 0.25), (0.25, 0.6), (0.6, 2.0)] {
        let (mut got, mut model, mut n) = (0.0, 0.0, 0.0);
        for (f, c) in est.f.iter().zip(&est.coherence) {
            if *f >= lo && *f < hi {
                got += c;
                model += coherence_amplitude(*f).powi(2);
                n += 1.0;
            }
        }
        let (got, model) = (got / n, model / n);
        assert!((got - model).abs() < 0.05, "{lo}-{hi}: {got} vs {model}");
    }
}
