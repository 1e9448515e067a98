//! Signal processing: Welch spectra, H1 frequency-response estimates, statistics, log-log
//! slopes and the ISO 8608 road classification.
//!
//! Welch's method (scipy.signal.welch conventions, so numbers compare one to one): segments of
//! `nperseg` samples overlapping by `noverlap`, each mean-detrended and multiplied by a
//! periodic Hann window w, transformed X_k = Σ w_n x_n e^{−2πikn/N}; the one-sided density is
//!
//! ```text
//!   P_xy(f_k) = 2 · mean_segments(conj(X_k) Y_k) / (fs · Σ w_n²)     (0 < f_k < fs/2)
//! ```
//!
//! (no doubling at DC and, for even `nperseg`, at Nyquist). With it the H1 estimator and the
//! ordinary coherence are H1 = P_xy / P_xx and γ² = |P_xy|² / (P_xx P_yy).

pub mod compare;
pub mod filter;
pub mod iri;
pub mod iso2631;
pub mod iso7401;
pub mod iso8608;
pub mod mounting;
pub mod road;

use crate::error::{Error, Result};
use num_complex::Complex64;
use realfft::RealFftPlanner;
use serde::Serialize;

/// Welch parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Welch {
    /// Sample rate [Hz] (or samples per metre for spatial signals).
    pub fs: f64,
    /// Segment length [samples].
    pub nperseg: usize,
    /// Overlap [samples], < nperseg.
    pub noverlap: usize,
}

/// A one-sided cross-spectral density estimate.
#[derive(Clone, Debug)]
pub struct Spectrum {
    /// Frequencies [Hz] (or cycles/m).
    pub f: Vec<f64>,
    /// Density values.
    pub p: Vec<Complex64>,
    /// Number of segments averaged.
    pub segments: usize,
}

/// An H1 frequency-response estimate with coherence.
#[derive(Clone, Debug)]
pub struct FrfEstimate {
    /// Frequencies [Hz].
    pub f: Vec<f64>,
    /// H1 = P_xy / P_xx.
    pub h: Vec<Complex64>,
    /// Ordinary coherence γ² in [0, 1].
    pub coherence: Vec<f64>,
    /// Number of segments averaged.
    pub segments: usize,
}

/// Unscaled auto- and cross-spectra of every Welch segment: the H1 estimate and the
/// coherence of any subset of segments follow from their sums (the scale factors cancel).
#[derive(Clone, Debug)]
pub struct SegmentSpectra {
    /// Frequencies [Hz].
    pub f: Vec<f64>,
    /// |X_j(f)|² per segment j.
    pub pxx: Vec<Vec<f64>>,
    /// |Y_oj(f)|² per output o and segment j.
    pub pyy: Vec<Vec<Vec<f64>>>,
    /// conj(X_j) Y_oj per output o and segment j.
    pub pxy: Vec<Vec<Vec<Complex64>>>,
}

impl SegmentSpectra {
    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.pxx.len()
    }

    /// H1 and coherence of every output from all segments but `skip` (None: all).
    pub fn h1(&self, skip: Option<usize>) -> Vec<FrfEstimate> {
        let nf = self.f.len();
        let used = |j: usize| Some(j) != skip;
        let nseg = (0..self.segments()).filter(|&j| used(j)).count();
        let mut pxx = vec![0.0; nf];
        for (j, s) in self.pxx.iter().enumerate().filter(|(j, _)| used(*j)) {
            let _ = j;
            for k in 0..nf {
                pxx[k] += s[k];
            }
        }
        (0..self.pyy.len())
            .map(|o| {
                let mut pyy = vec![0.0; nf];
                let mut pxy = vec![Complex64::new(0.0, 0.0); nf];
                for j in (0..self.segments()).filter(|&j| used(j)) {
                    for k in 0..nf {
                        pyy[k] += self.pyy[o][j][k];
                        pxy[k] += self.pxy[o][j][k];
                    }
                }
                let (mut h, mut coh) = (Vec::with_capacity(nf), Vec::with_capacity(nf));
                for k in 0..nf {
                    if pxx[k] > 0.0 && pyy[k] > 0.0 {
                        h.push(pxy[k] / pxx[k]);
                        coh.push((pxy[k].norm_sqr() / (pxx[k] * pyy[k])).clamp(0.0, 1.0));
                    } else {
                        h.push(Complex64::new(0.0, 0.0));
                        coh.push(0.0);
                    }
                }
                FrfEstimate {
                    f: self.f.clone(),
                    h,
                    coherence: coh,
                    segments: nseg,
                }
            })
            .collect()
    }
}

/// Equivalent noise bandwidth of the Hann window in bins: neighbouring bins of a Hann-
/// windowed spectrum are correlated, so n bins carry the information of about n/1.5
/// independent ones.
pub const HANN_ENBW_BINS: f64 = 1.5;

impl Welch {
    /// Half-overlapping segments of `nperseg` samples.
    pub fn new(fs: f64, nperseg: usize) -> Self {
        Welch {
            fs,
            nperseg,
            noverlap: nperseg / 2,
        }
    }

    fn check(&self, n: usize, what: &str) -> Result<()> {
        if self.nperseg < 4 || self.noverlap >= self.nperseg || self.fs.is_nan() || self.fs <= 0.0 {
            return Err(Error::input(
                what,
                format!(
                    "invalid Welch settings: nperseg {} (≥ 4), overlap {} (< nperseg), fs {}",
                    self.nperseg, self.noverlap, self.fs
                ),
                "choose a window of at least 4 samples and an overlap below it",
            ));
        }
        if n < self.nperseg {
            return Err(Error::input(
                what,
                format!(
                    "record of {n} samples is shorter than one window of {} samples",
                    self.nperseg
                ),
                "use a shorter window (--window) or a longer record",
            ));
        }
        Ok(())
    }

    /// Periodic Hann window, as scipy's get_window('hann', N).
    pub fn window(&self) -> Vec<f64> {
        let n = self.nperseg as f64;
        (0..self.nperseg)
            .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n).cos())
            .collect()
    }

    /// Frequencies of the one-sided spectrum.
    pub fn freqs(&self) -> Vec<f64> {
        (0..=self.nperseg / 2)
            .map(|k| k as f64 * self.fs / self.nperseg as f64)
            .collect()
    }

    /// Cross-spectral density P_xy = E[conj(X) Y] (one-sided). `what` names the signal in
    /// errors.
    pub fn csd(&self, x: &[f64], y: &[f64], what: &str) -> Result<Spectrum> {
        self.check(x.len().min(y.len()), what)?;
        let specs = self.segment_spectra(&[x, y]);
        let nf = self.nperseg / 2 + 1;
        let mut p = vec![Complex64::new(0.0, 0.0); nf];
        for seg in &specs {
            for k in 0..nf {
                p[k] += seg[0][k].conj() * seg[1][k];
            }
        }
        let scale = self.density_scale() / specs.len() as f64;
        for (k, v) in p.iter_mut().enumerate() {
            *v *= scale * self.one_sided_factor(k);
        }
        Ok(Spectrum {
            f: self.freqs(),
            p,
            segments: specs.len(),
        })
    }

    /// Power spectral density of `x` (real, one-sided).
    pub fn psd(&self, x: &[f64], what: &str) -> Result<(Vec<f64>, Vec<f64>)> {
        let s = self.csd(x, x, what)?;
        Ok((s.f, s.p.iter().map(|c| c.re).collect()))
    }

    /// H1 FRF estimate from input `x` to output `y`, with coherence.
    pub fn h1(&self, x: &[f64], y: &[f64], what: &str) -> Result<FrfEstimate> {
        self.check(x.len().min(y.len()), what)?;
        let specs = self.segment_spectra(&[x, y]);
        let nf = self.nperseg / 2 + 1;
        let mut pxx = vec![0.0; nf];
        let mut pyy = vec![0.0; nf];
        let mut pxy = vec![Complex64::new(0.0, 0.0); nf];
        for seg in &specs {
            for k in 0..nf {
                pxx[k] += seg[0][k].norm_sqr();
                pyy[k] += seg[1][k].norm_sqr();
                pxy[k] += seg[0][k].conj() * seg[1][k];
            }
        }
        let mut h = Vec::with_capacity(nf);
        let mut coh = Vec::with_capacity(nf);
        for k in 0..nf {
            if pxx[k] > 0.0 && pyy[k] > 0.0 {
                h.push(pxy[k] / pxx[k]);
                coh.push((pxy[k].norm_sqr() / (pxx[k] * pyy[k])).clamp(0.0, 1.0));
            } else {
                h.push(Complex64::new(0.0, 0.0));
                coh.push(0.0);
            }
        }
        Ok(FrfEstimate {
            f: self.freqs(),
            h,
            coherence: coh,
            segments: specs.len(),
        })
    }

    /// The per-segment spectra of an input `x` and outputs `ys`, for estimates that leave
    /// segments out (the jackknife over segments).
    pub fn segments(&self, x: &[f64], ys: &[&[f64]], what: &str) -> Result<SegmentSpectra> {
        let n = ys.iter().map(|y| y.len()).fold(x.len(), usize::min);
        self.check(n, what)?;
        let mut sigs: Vec<&[f64]> = vec![x];
        sigs.extend_from_slice(ys);
        let specs = self.segment_spectra(&sigs);
        let nf = self.nperseg / 2 + 1;
        let mut out = SegmentSpectra {
            f: self.freqs(),
            pxx: Vec::with_capacity(specs.len()),
            pyy: vec![Vec::with_capacity(specs.len()); ys.len()],
            pxy: vec![Vec::with_capacity(specs.len()); ys.len()],
        };
        for seg in &specs {
            out.pxx
                .push((0..nf).map(|k| seg[0][k].norm_sqr()).collect());
            for o in 0..ys.len() {
                out.pyy[o].push((0..nf).map(|k| seg[o + 1][k].norm_sqr()).collect());
                out.pxy[o].push((0..nf).map(|k| seg[0][k].conj() * seg[o + 1][k]).collect());
            }
        }
        Ok(out)
    }

    fn density_scale(&self) -> f64 {
        let w = self.window();
        1.0 / (self.fs * w.iter().map(|v| v * v).sum::<f64>())
    }

    fn one_sided_factor(&self, k: usize) -> f64 {
        if k == 0 || (self.nperseg.is_multiple_of(2) && k == self.nperseg / 2) {
            1.0
        } else {
            2.0
        }
    }

    /// FFTs of each windowed, mean-detrended segment of each signal.
    fn segment_spectra(&self, sigs: &[&[f64]]) -> Vec<Vec<Vec<Complex64>>> {
        let n = sigs.iter().map(|s| s.len()).min().unwrap_or(0);
        let step = self.nperseg - self.noverlap;
        let w = self.window();
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(self.nperseg);
        let mut input = fft.make_input_vec();
        let mut out = Vec::new();
        let mut start = 0;
        while start + self.nperseg <= n {
            let mut per = Vec::with_capacity(sigs.len());
            for s in sigs {
                let seg = &s[start..start + self.nperseg];
                let mean = seg.iter().sum::<f64>() / self.nperseg as f64;
                for (i, v) in seg.iter().enumerate() {
                    input[i] = (v - mean) * w[i];
                }
                let mut spec = fft.make_output_vec();
                // The lengths come from the same plan, so processing cannot fail.
                let _ = fft.process(&mut input, &mut spec);
                per.push(spec);
            }
            out.push(per);
            start += step;
        }
        out
    }
}

/// Peak (largest absolute value), RMS and crest factor of a signal.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stats {
    /// max |x|.
    pub peak: f64,
    /// sqrt(mean x²).
    pub rms: f64,
    /// peak / rms.
    pub crest: f64,
}

/// Peak, RMS and crest factor.
pub fn stats(x: &[f64]) -> Stats {
    let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt();
    Stats {
        peak,
        rms,
        crest: if rms > 0.0 { peak / rms } else { f64::NAN },
    }
}

/// Mean of a slice.
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

/// Sample standard deviation of a slice.
pub fn std_dev(x: &[f64]) -> f64 {
    let m = mean(x);
    let n = x.len();
    if n < 2 {
        return 0.0;
    }
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
}

/// A straight-line fit y = intercept + slope·x with the slope's 95% interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LineFit {
    /// Slope.
    pub slope: f64,
    /// Intercept.
    pub intercept: f64,
    /// Half-width of the 95% interval of the slope (Student t, n − 2 dof).
    pub slope_ci95: f64,
    /// Points used.
    pub n: usize,
}

/// Least-squares line through (x, y) with the slope's 95% interval.
pub fn line_fit(x: &[f64], y: &[f64]) -> Option<LineFit> {
    let n = x.len().min(y.len());
    if n < 3 {
        return None;
    }
    let mx = mean(&x[..n]);
    let my = mean(&y[..n]);
    let sxx: f64 = x[..n].iter().map(|v| (v - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = (0..n).map(|i| (x[i] - mx) * (y[i] - my)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let ssr: f64 = (0..n)
        .map(|i| (y[i] - intercept - slope * x[i]).powi(2))
        .sum();
    let s2 = ssr / (n - 2) as f64;
    let se = (s2 / sxx).sqrt();
    Some(LineFit {
        slope,
        intercept,
        slope_ci95: crate::stats::t_quantile_975(n - 2) * se,
        n,
    })
}

/// Slope of log10(p) against log10(f) over [f_lo, f_hi], with its 95% interval.
pub fn loglog_slope(f: &[f64], p: &[f64], f_lo: f64, f_hi: f64) -> Option<LineFit> {
    let (lx, ly): (Vec<f64>, Vec<f64>) = f
        .iter()
        .zip(p)
        .filter(|(fi, pi)| **fi >= f_lo && **fi <= f_hi && **pi > 0.0)
        .map(|(fi, pi)| (fi.log10(), pi.log10()))
        .unzip();
    line_fit(&lx, &ly)
}
