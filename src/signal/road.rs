//! Road spectra (exercise 1f): displacement PSD of each track, the fitted waviness
//! (log-log slope) with its 95% interval, Gd(n0) and the ISO 8608 class, and the IRI.
//!
//! The PSD is Welch's (Hann, 50% overlap, 2048-point segments = 102.4 m at 0.05 m spacing,
//! so 0.0098 cycles/m resolution). The slope is fitted on one-third-octave band averages
//! over 0.02-2.83 cycles/m (the upper half of the ISO 8608 range, where 500 m of profile
//! gives several segments per band): raw Welch bins are correlated by the window and the
//! overlap, and there are ever more of them per decade, so a fit to them would weight high
//! frequencies and understate the interval. Gd(n0) is the fit with the waviness fixed at 2.

use crate::error::{Error, Result};
use crate::signal::{self, iri, iso8608, LineFit, Welch};
use serde::Serialize;

/// Band of the slope fit and classification [cycles/m].
pub const BAND: (f64, f64) = (0.02, 2.83);
/// Welch segment length [samples].
pub const NPERSEG: usize = 2048;
/// Smallest half-width of the band around −2 within which a fitted slope is said to show the
/// ISO 8608 waviness of 2 (when its own 95% interval is narrower); the verdict is
/// `study::verdict::Waviness`.
pub const SLOPE_TOLERANCE: f64 = 0.1;

/// Analysis of one track.
#[derive(Clone, Debug, Serialize)]
pub struct TrackAnalysis {
    /// "left" or "right".
    pub track: String,
    /// Spatial frequencies [cycles/m].
    #[serde(skip)]
    pub n: Vec<f64>,
    /// Displacement PSD [m³].
    #[serde(skip)]
    pub psd: Vec<f64>,
    /// One-third-octave bands used in the fit: (mean log-frequency of the band's bins
    /// [cycles/m], geometric-mean PSD [m³]).
    pub bands: Vec<(f64, f64)>,
    /// Fitted log-log slope (−waviness) with its 95% interval.
    pub slope: LineFit,
    /// Gd(n0) with waviness 2 [m³].
    pub gd_n0: f64,
    /// ISO 8608 class.
    pub class: char,
    /// International Roughness Index [m/km].
    pub iri: f64,
    /// Height RMS [m].
    pub rms: f64,
}

/// Analyses one track.
pub fn analyse(name: &str, z: &[f64], dx: f64) -> Result<TrackAnalysis> {
    let (n, p) = Welch::new(1.0 / dx, NPERSEG).psd(z, name)?;
    let mut bands = Vec::new();
    let mut c = BAND.0 * 2f64.powf(1.0 / 6.0);
    while c < BAND.1 {
        let (lo, hi) = (c / 2f64.powf(1.0 / 6.0), c * 2f64.powf(1.0 / 6.0));
        let (fs, v): (Vec<f64>, Vec<f64>) = n
            .iter()
            .zip(&p)
            .filter(|(f, _)| **f >= lo && **f < hi)
            .map(|(f, v)| (*f, *v))
            .unzip();
        if !v.is_empty() {
            // Placed at the bins' mean log-frequency: at low n a band holds one or two bins,
            // not centred in it.
            let x = 10f64.powf(fs.iter().map(|f| f.log10()).sum::<f64>() / fs.len() as f64);
            // Geometric mean: each bin's log has the same (χ²) bias whatever the number of
            // bins in the band, so the slope stays unbiased.
            let y = 10f64.powf(v.iter().map(|p| p.log10()).sum::<f64>() / v.len() as f64);
            bands.push((x, y));
        }
        c *= 2f64.powf(1.0 / 3.0);
    }
    let slope = signal::line_fit(
        &bands.iter().map(|b| b.0.log10()).collect::<Vec<_>>(),
        &bands.iter().map(|b| b.1.log10()).collect::<Vec<_>>(),
    )
    .ok_or_else(|| {
        Error::input(
            name,
            "too few spectral bands for a slope",
            "use a longer profile",
        )
    })?;
    let cl = iso8608::estimate(&n, &p, BAND.0, BAND.1, 2.0).ok_or_else(|| {
        Error::input(
            name,
            "no spectral bins in the ISO band",
            "use a longer profile",
        )
    })?;
    Ok(TrackAnalysis {
        track: name.into(),
        n,
        psd: p,
        bands,
        slope,
        gd_n0: cl.gd_n0,
        class: cl.class,
        iri: iri::iri(z, dx),
        rms: signal::stats(z).rms,
    })
}
