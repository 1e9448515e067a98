//! Measured tyre curves for `vdyn fit tyre`: a CSV file with a header `slip,force,fz[,mz]`
//! (slip = α in rad for a lateral sweep, κ for a longitudinal one; forces in N, moments in
//! N m) or a MAT file with variables `slip`, `force`, `fz` and optionally `mz`.

use crate::error::{Error, Result};
use crate::ident::tyre::{Sweep, TyrePoint};
use crate::io::mat;
use std::path::Path;

/// Reads one sweep.
pub fn read(path: &Path, sweep: Sweep) -> Result<Vec<TyrePoint>> {
    let cols: Vec<Vec<f64>>;
    let has_mz;
    if path.extension().and_then(|e| e.to_str()) == Some("mat") {
        let c = mat::read(path)?;
        let mut v = Vec::new();
        for n in ["slip", "force", "fz"] {
            v.push(c.get(n)?.data.clone());
        }
        has_mz = c.vars.iter().any(|x| x.name == "mz");
        if has_mz {
            v.push(c.get("mz")?.data.clone());
        }
        cols = v;
    } else {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::file(path, format!("cannot read ({e})"), "check the path"))?;
        let mut lines = text
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| {
                Error::file(
                    path,
                    "empty file",
                    "give a header slip,force,fz[,mz] and rows",
                )
            })?
            .split(',')
            .map(|s| s.trim().to_lowercase())
            .collect();
        let idx = |n: &str| header.iter().position(|h| h == n);
        let (Some(is), Some(ifo), Some(ifz)) = (idx("slip"), idx("force"), idx("fz")) else {
            return Err(Error::file(
                path,
                format!("header '{}' lacks slip, force or fz", header.join(",")),
                "name the columns slip,force,fz[,mz]",
            ));
        };
        let imz = idx("mz");
        has_mz = imz.is_some();
        let mut v = vec![Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        for (ln, l) in lines.enumerate() {
            let f: Vec<&str> = l.split(',').collect();
            let get = |i: usize| {
                f.get(i)
                    .and_then(|s| s.trim().parse::<f64>().ok())
                    .ok_or_else(|| {
                        Error::file(
                            path,
                            format!("data row {}: '{l}' is not numeric in every column", ln + 1),
                            "fix or remove the row",
                        )
                    })
            };
            v[0].push(get(is)?);
            v[1].push(get(ifo)?);
            v[2].push(get(ifz)?);
            if let Some(i) = imz {
                v[3].push(get(i)?);
            }
        }
        cols = v;
    }
    let n = cols[0].len();
    if cols.iter().take(3).any(|c| c.len() != n) || has_mz && cols[3].len() != n {
        return Err(Error::file(
            path,
            "columns of unequal length",
            "save slip, force, fz (and mz) of equal length",
        ));
    }
    Ok((0..n)
        .map(|i| TyrePoint {
            sweep,
            slip: cols[0][i],
            force: cols[1][i],
            fz: cols[2][i],
            mz: has_mz.then(|| cols[3][i]),
        })
        .collect())
}
