//! 1f: the measured road's displacement spectrum, its slope against ISO 8608's −2 and its
//! class.

use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{and_list, f};
use crate::study::all::Part1;
use crate::study::verdict::Waviness;

/// Section 1f.
pub fn road_psd(p1: &Part1) -> Result<Section> {
    let rd = &p1.road;
    let mut s1f = Section::new("1f", "Road spectrum and ISO 8608 class");
    s1f.eq(
        "Gd(n) = Gd(n0)·(n/n0)^(−w),   n0 = 0.1 cycles/m,   w = 2",
        r"G_d(n) = G_d(n_0) \left(\frac{n}{n_0}\right)^{-w}, \quad n_0 = 0.1\ \text{cycles/m}, \quad w = 2",
    );
    let (b0, b1) = rd.band_cycles_per_m;
    s1f.table(
        "Table 1f.1: road tracks",
        &[
            "track",
            "slope, 95%",
            "−2 slope",
            "Gd(n0) [10⁻⁶ m³]",
            "ISO 8608 class",
            "IRI [m/km]",
            "RMS [mm]",
        ],
        rd.tracks
            .iter()
            .zip(&rd.minus_two_slope)
            .map(|(t, sh)| {
                vec![
                    t.track.clone(),
                    format!("{} ± {}", f(t.slope.slope, 3), f(t.slope.slope_ci95, 3)),
                    match sh {
                        Waviness::WithinInterval => "shows (within the 95% interval)",
                        Waviness::WithinTolerance => "shows (within the tolerance)",
                        Waviness::Departs => "does not show",
                    }
                    .into(),
                    f(t.gd_n0 * 1e6, 1),
                    t.class.to_string(),
                    f(t.iri, 2),
                    f(t.rms * 1e3, 2),
                ]
            })
            .collect(),
    );
    let slopes: Vec<String> = rd
        .tracks
        .iter()
        .zip(&rd.minus_two_slope)
        .map(|(t, sh)| {
            format!(
                "the {} track falls with a slope of {} ± {}, which {} −2",
                t.track,
                f(t.slope.slope, 2),
                f(t.slope.slope_ci95, 2),
                match sh {
                    Waviness::WithinInterval => "is consistent with",
                    Waviness::WithinTolerance => "is, within the tolerance, consistent with",
                    Waviness::Departs => "departs from",
                }
            )
        })
        .collect();
    let class = if rd.same_class {
        format!(
            "Both tracks fall in ISO 8608 class {} (Gd(n0) = {} and {}·10⁻⁶ m³; class limits drawn in the figure).",
            rd.tracks[0].class,
            f(rd.tracks[0].gd_n0 * 1e6, 1),
            f(rd.tracks[1].gd_n0 * 1e6, 1)
        )
    } else {
        format!(
            "The tracks fall in different ISO 8608 classes: {}.",
            and_list(
                &rd.tracks
                    .iter()
                    .map(|t| format!(
                        "{} {} (Gd(n0) = {}·10⁻⁶ m³)",
                        t.track,
                        t.class,
                        f(t.gd_n0 * 1e6, 1)
                    ))
                    .collect::<Vec<_>>()
            )
        )
    };
    s1f.p(format!(
        "On log-log axes over {b0}-{b1} cycles/m (one-third-octave bands), {}. {} {class}",
        and_list(&slopes),
        Waviness::rule()
    ));
    fig(&mut s1f, plot::halfcar::road_psd(&rd.tracks))?;
    Ok(s1f)
}
