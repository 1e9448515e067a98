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
        let bytes = crate::io::mat::read_bytes(path)?;
        // A byte-order mark (Excel's UTF-8 CSV) is not part of the first column's name.
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
        // The delimiter is the one of comma, semicolon or tab that the header line holds
        // (semicolons are the comma of locales with a decimal comma).
        let first = bytes
            .split(|&c| c == b'\n')
            .find(|l| !l.iter().all(u8::is_ascii_whitespace) && !l.starts_with(b"#"))
            .unwrap_or_default();
        let delimiter = [b',', b';', b'\t']
            .into_iter()
            .max_by_key(|d| first.iter().filter(|c| *c == d).count())
            .unwrap_or(b',');
        let mut rd = csv::ReaderBuilder::new()
            .delimiter(delimiter)
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .flexible(true)
            .from_reader(bytes);
        let bad_csv = |e: csv::Error| {
            Error::file(
                path,
                format!("not a readable CSV file ({e})"),
                "save it as CSV with a header slip,force,fz[,mz]",
            )
        };
        let header: Vec<String> = rd
            .headers()
            .map_err(bad_csv)?
            .iter()
            .map(|s| s.to_lowercase())
            .collect();
        if header.iter().all(|h| h.is_empty()) {
            return Err(Error::file(
                path,
                "empty file",
                "give a header slip,force,fz[,mz] and rows",
            ));
        }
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
        for (ln, rec) in rd.records().enumerate() {
            let rec = rec.map_err(bad_csv)?;
            if rec.iter().all(str::is_empty) {
                continue;
            }
            let get = |i: usize| {
                rec.get(i)
                    .and_then(|s| s.parse::<f64>().ok())
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        let row: Vec<&str> = rec.iter().collect();
                        Error::file(
                            path,
                            format!(
                                "data row {}: '{}' is not a finite number in every column",
                                ln + 1,
                                crate::io::mat::printable(
                                    &row.join(&(delimiter as char).to_string())
                                )
                            ),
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
