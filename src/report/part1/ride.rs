//! 1g: the ride over the measured road, peak, RMS and crest factor of every signal.

use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::f;
use crate::study::all::Part1;
use crate::study::verdict::CrestFactor;

/// Section 1g.
pub fn ride(p1: &Part1) -> Result<Section> {
    let rr = &p1.ride;
    let mut s1g = Section::new(
        "1g",
        &format!(
            "Ride over the measured road at {} km/h",
            f(rr.options.speed_kmh, 0)
        ),
    );
    s1g.table(
        &format!(
            "Table 1g.1: peak, RMS and peak/RMS (dynamic parts), {} m, {} ms output",
            f(rr.options.length_m, 0),
            f(1e3 * rr.output_step_s, 0)
        ),
        &["signal", "peak", "RMS", "peak/RMS"],
        rr.table
            .iter()
            .map(|x| {
                vec![
                    format!("{} [{}]", x.signal, x.unit),
                    format!("{:.4}", x.peak),
                    format!("{:.4}", x.rms),
                    format!("{:.2}", x.crest),
                ]
            })
            .collect(),
    );
    let (g0, g1) = rr.gaussian_crest;
    let [c0, c1] = rr.crest_range;
    let crest = match rr.crest {
        CrestFactor::Gaussian => format!("within the {g0}-{g1} of a Gaussian random response"),
        CrestFactor::IsolatedPeaks => format!("above the {g0}-{g1} of a Gaussian random response for some signals: their peaks come from isolated events of the road"),
        CrestFactor::NoPeaks => format!("below the {g0}-{g1} of a Gaussian random response for some signals: the record holds no isolated peaks"),
    };
    s1g.p(format!(
        "The peak/RMS ratio lies between {} and {}: {crest}. ISO 2631-1 Wk-weighted RMS of the body acceleration: a_w = {} m/s².",
        f(c0, 1),
        f(c1, 1),
        f(rr.wk_rms, 3)
    ));
    fig(
        &mut s1g,
        plot::halfcar::ride(&rr.trace, rr.static_tyre_load[0], rr.static_tyre_load[1]),
    )?;
    Ok(s1g)
}
