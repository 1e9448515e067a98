//! Measured road profiles (`mroad.mat`, exercise 1f-1g): an N×3 matrix of distance [m] and
//! the left and right track heights [m], uniformly spaced.

use crate::error::{Error, Result};
use crate::io::mat;
use crate::signal::road::NPERSEG;
use std::path::Path;

/// A measured road: distance and the two tracks.
#[derive(Clone, Debug)]
pub struct Road {
    /// Distance [m], uniform.
    pub x: Vec<f64>,
    /// Left track height [m].
    pub left: Vec<f64>,
    /// Right track height [m].
    pub right: Vec<f64>,
    /// Spacing [m].
    pub dx: f64,
}

/// Reads `mroad` (N×3: x, left, right) from a MAT file, validated.
pub fn load(path: &Path) -> Result<Road> {
    let c = mat::read(path)?;
    let m = c.get("mroad")?;
    let (n, k) = m.shape();
    if k != 3 {
        return Err(Error::file(
            path,
            format!("mroad is {n}x{k}, not N×3"),
            "save [x, z_left, z_right] as an N×3 matrix",
        ));
    }
    if n < 2 * NPERSEG {
        return Err(Error::file(
            path,
            format!(
                "mroad has {n} points, fewer than {} for the spectra",
                2 * NPERSEG
            ),
            "use a longer profile",
        ));
    }
    for j in 0..3 {
        if let Some(i) = m.col(j).iter().position(|v| !v.is_finite()) {
            return Err(Error::file(
                path,
                format!("mroad column {} has a NaN/Inf at row {}", j + 1, i + 1),
                "remove or interpolate the gap",
            ));
        }
    }
    let x = m.col(0).to_vec();
    let dx = (x[n - 1] - x[0]) / (n - 1) as f64;
    if let Some(i) = x
        .windows(2)
        .position(|w| ((w[1] - w[0]) - dx).abs() > 0.01 * dx.abs() || w[1] <= w[0])
    {
        return Err(Error::file(
            path,
            format!("distance not uniformly increasing at row {}", i + 2),
            "resample the profile to a constant spacing",
        ));
    }
    Ok(Road {
        x,
        left: m.col(1).to_vec(),
        right: m.col(2).to_vec(),
        dx,
    })
}
