//! Octave's `save -hdf5` layout: each variable a group with a `type` string dataset and a
//! `value`, read by its `type` (see the parent module for the list).

use super::{corrupt, int_attr, listed, members, Walk, MAX_DEPTH};
use crate::array::{MatClass, Scanned};
use crate::error::{Error, Format, Result};
use crate::printable;
use hdf5_pure::{DType, Group};

/// The `type` of an Octave variable group (None: the group is not one). A group with a
/// `MATLAB_class` attribute is MATLAB's, whatever its members are called.
pub(super) fn type_of(g: &Group) -> Result<Option<String>> {
    let (datasets, groups) = members(g)?;
    let has_value = datasets.iter().chain(&groups).any(|m| m == "value");
    if !has_value || !datasets.iter().any(|m| m == "type") {
        return Ok(None);
    }
    if g.attrs().map_err(corrupt)?.contains_key("MATLAB_class") {
        return Ok(None);
    }
    let ds = g.dataset("type").map_err(corrupt)?;
    if !matches!(
        ds.dtype().map_err(corrupt)?,
        DType::String | DType::VariableLengthString
    ) {
        return Ok(None);
    }
    if ds.shape().map_err(corrupt)?.iter().product::<u64>() != 1 {
        return Ok(None);
    }
    let s = ds.read_string().map_err(corrupt)?;
    Ok(s.first()
        .map(|s| printable(s.trim_end_matches('\0').trim())))
}

/// The class of an Octave numeric `type` (`matrix`, `int16 scalar`, `bool matrix`, ...),
/// and whether it is complex.
fn numeric_class(ty: &str) -> Option<(MatClass, bool)> {
    use MatClass::*;
    let complex = ty.contains("complex");
    let base = ty
        .trim_end_matches(" matrix")
        .trim_end_matches(" scalar")
        .trim_end_matches("complex")
        .trim();
    let class = match (base, ty) {
        (_, "matrix" | "scalar" | "complex matrix" | "complex scalar" | "diagonal matrix") => {
            Double
        }
        ("float" | "float complex", _) => Single,
        ("bool", _) | (_, "bool") => Logical,
        ("int8", _) => Int8,
        ("uint8", _) => UInt8,
        ("int16", _) => Int16,
        ("uint16", _) => UInt16,
        ("int32", _) => Int32,
        ("uint32", _) => UInt32,
        ("int64", _) => Int64,
        ("uint64", _) => UInt64,
        _ => return None,
    };
    Some((class, complex))
}

/// Dimensions stored as an integer vector dataset (an empty matrix's `value`, a cell's
/// `dims`), at most 32 of them; `reverse` for the HDF5 order of a cell's `dims`.
fn dims_dataset(ds: &hdf5_pure::Dataset, reverse: bool) -> Result<Vec<usize>> {
    if ds.shape().map_err(corrupt)?.iter().product::<u64>() > 32 {
        return Err(corrupt("dimensions dataset too long"));
    }
    let mut d: Vec<usize> = ds
        .read_i64()
        .map_err(corrupt)?
        .into_iter()
        .map(|v| v.max(0) as usize)
        .collect();
    if reverse {
        d.reverse();
    }
    while d.len() < 2 {
        d.push(1);
    }
    Ok(d)
}

/// A scalar integer dataset (`nr`, `nc` of a sparse matrix).
fn scalar_int(g: &Group, name: &str) -> Result<usize> {
    let v = g
        .dataset(name)
        .map_err(corrupt)?
        .read_i64()
        .map_err(corrupt)?;
    match v.as_slice() {
        [x] => Ok((*x).max(0) as usize),
        _ => Err(corrupt(format!("sparse matrix '{name}' is not a scalar"))),
    }
}

impl Walk {
    /// One Octave variable group `g` of type `ty`, named `name`.
    pub(super) fn octave(
        &mut self,
        g: &Group,
        ty: &str,
        name: &str,
        depth: usize,
        out: &mut Vec<Scanned>,
    ) -> Result<()> {
        let attrs = g.attrs().map_err(corrupt)?;
        let empty = int_attr(&attrs, "OCTAVE_EMPTY_MATRIX") == Some(1);
        let value = || g.dataset("value").map_err(corrupt);
        let value_group = || g.group("value").map_err(corrupt);
        if let Some((class, complex)) = numeric_class(ty) {
            let ds = value()?;
            if empty {
                // The value holds the dimensions, in MATLAB's order.
                let mut s = listed(name, dims_dataset(&ds, false)?, class);
                s.data = (self.data && !complex).then(Vec::new);
                s.info.complex = complex;
                out.push(s);
                return Ok(());
            }
            out.push(self.dataset(&ds, name, Some(class))?);
            return Ok(());
        }
        match ty {
            "range" | "double_range" => out.push(self.range(&value()?, name)?),
            "string" | "sq_string" | "char matrix" => {
                let ds = value()?;
                let dims = if empty {
                    dims_dataset(&ds, false)?
                } else {
                    self.dataset(&ds, name, Some(MatClass::Char))?.info.dims
                };
                out.push(listed(name, dims, MatClass::Char));
            }
            "null_matrix" => {
                let mut s = listed(name, vec![0, 0], MatClass::Double);
                s.data = self.data.then(Vec::new);
                out.push(s);
            }
            "null_string" | "null_sq_string" => out.push(listed(name, vec![0, 0], MatClass::Char)),
            "cell" => {
                let dims = dims_dataset(&value_group()?.dataset("dims").map_err(corrupt)?, true)?;
                out.push(listed(name, dims, MatClass::Cell));
            }
            "scalar struct" => {
                let v = value_group()?;
                let (_, fields) = members(&v)?;
                let mut s = listed(name, vec![1, 1], MatClass::Struct);
                s.info.fields = fields.iter().map(|f| printable(f)).collect();
                out.push(s);
                if depth + 1 < MAX_DEPTH {
                    self.group(&v, &format!("{name}."), depth + 1, out)?;
                }
            }
            "struct" => {
                // A struct array: each field is a cell of the array's dimensions.
                let v = value_group()?;
                let (_, fields) = members(&v)?;
                let dims = match fields.first() {
                    Some(f) => {
                        let cell = v
                            .group(f)
                            .map_err(corrupt)?
                            .group("value")
                            .map_err(corrupt)?;
                        dims_dataset(&cell.dataset("dims").map_err(corrupt)?, true)?
                    }
                    None => vec![1, 1],
                };
                let mut s = listed(name, dims, MatClass::Struct);
                s.info.fields = fields.iter().map(|f| printable(f)).collect();
                out.push(s);
            }
            t if t.starts_with("sparse") => {
                let v = value_group()?;
                let dims = vec![scalar_int(&v, "nr")?, scalar_int(&v, "nc")?];
                let mut s = listed(name, dims, MatClass::Sparse);
                s.info.complex = t.contains("complex");
                out.push(s);
            }
            _ => out.push(listed(name, vec![1, 1], MatClass::Object)),
        }
        Ok(())
    }

    /// Octave's range object (`0:0.01:T`): base, limit and increment, expanded to the row
    /// vector Octave shows, element i = base + i·increment with the last one the range's
    /// final value (never beyond the limit). The element count is the stored
    /// `OCTAVE_RANGE_NELEM`, or (older files) floor((limit − base)/increment) + 1 with a
    /// relative tolerance of 3ε as Octave computes it; it is checked against the limits
    /// before anything is expanded.
    fn range(&mut self, ds: &hdf5_pure::Dataset, name: &str) -> Result<Scanned> {
        let fields = match ds.dtype().map_err(corrupt)? {
            DType::Compound(f) => f,
            other => {
                return Err(corrupt(format!(
                    "range '{name}' is stored as {other}, not base/limit/increment"
                )))
            }
        };
        let names: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
        let all_f64 = fields.iter().all(|(_, t)| matches!(t, DType::F64));
        let raw = ds.read_raw().map_err(corrupt)?;
        if names != ["base", "limit", "increment"] || !all_f64 || raw.len() != 24 {
            return Err(corrupt(format!(
                "range '{name}' is not three doubles base, limit, increment"
            )));
        }
        let f = |k: usize| f64::from_le_bytes(raw[8 * k..8 * k + 8].try_into().unwrap_or([0; 8]));
        let (base, limit, inc) = (f(0), f(1), f(2));
        let attrs = ds.attrs().map_err(corrupt)?;
        let n = match int_attr(&attrs, "OCTAVE_RANGE_NELEM") {
            Some(n) => n.max(0) as u64,
            None => range_count(base, limit, inc),
        };
        let dims = vec![1, n as usize];
        let numel = usize::try_from(n).ok();
        let numel = self
            .budget
            .charge(name, &dims, numel, |n| 8 * n as u64, Format::Hdf5)?;
        let mut s = listed(name, dims, MatClass::Double);
        if self.data {
            if !(base.is_finite() && inc.is_finite() && limit.is_finite()) {
                return Err(Error::Hdf5 {
                    message: format!("range '{name}' has a non-finite base, limit or increment"),
                });
            }
            let mut v: Vec<f64> = (0..numel).map(|i| base + i as f64 * inc).collect();
            if let Some(last) = v.last_mut() {
                if numel > 1 {
                    *last = if inc > 0.0 {
                        last.min(limit)
                    } else {
                        last.max(limit)
                    };
                }
            }
            s.data = Some(v);
        }
        Ok(s)
    }
}

/// Elements of a range without a stored count: floor((limit − base)/increment·(1 + 3ε)) + 1,
/// 0 for an empty or malformed one.
fn range_count(base: f64, limit: f64, inc: f64) -> u64 {
    let q = (limit - base) / inc;
    if !q.is_finite() || q < 0.0 || inc == 0.0 {
        return 0;
    }
    (q * (1.0 + 3.0 * f64::EPSILON)).floor() as u64 + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn octave_type_names_map_to_classes() {
        assert_eq!(numeric_class("matrix"), Some((MatClass::Double, false)));
        assert_eq!(numeric_class("scalar"), Some((MatClass::Double, false)));
        assert_eq!(
            numeric_class("complex matrix"),
            Some((MatClass::Double, true))
        );
        assert_eq!(
            numeric_class("float matrix"),
            Some((MatClass::Single, false))
        );
        assert_eq!(
            numeric_class("float complex scalar"),
            Some((MatClass::Single, true))
        );
        assert_eq!(
            numeric_class("bool matrix"),
            Some((MatClass::Logical, false))
        );
        assert_eq!(numeric_class("bool"), Some((MatClass::Logical, false)));
        assert_eq!(
            numeric_class("int16 matrix"),
            Some((MatClass::Int16, false))
        );
        assert_eq!(
            numeric_class("uint32 scalar"),
            Some((MatClass::UInt32, false))
        );
        assert_eq!(numeric_class("cell"), None);
        assert_eq!(numeric_class("sq_string"), None);
        assert_eq!(numeric_class("scalar struct"), None);
    }

    #[test]
    fn a_range_without_a_stored_count_counts_as_octave_does() {
        // 0:0.1:0.3 has 4 elements although (0.3 - 0)/0.1 is 2.9999999999999996.
        let (limit, inc) = (0.3f64, 0.1f64);
        assert!(limit / inc < 3.0);
        assert_eq!(range_count(0.0, 0.3, 0.1), 4);
        assert_eq!(range_count(0.0, 2.99, 0.01), 300);
        assert_eq!(range_count(5.0, 1.0, -1.0), 5);
        assert_eq!(range_count(1.0, 0.0, 1.0), 0);
        assert_eq!(range_count(0.0, 1.0, 0.0), 0);
        assert_eq!(range_count(0.0, f64::NAN, 1.0), 0);
    }
}
