//! MATLAB v7.3 MAT files (`save -v7.3`, MATLAB's default for large data): HDF5 behind a
//! 512-byte MAT header, read with the pure-Rust `hdf5-pure` crate.
//!
//! MATLAB's layout: every variable is a dataset of the root group with a `MATLAB_class`
//! attribute (`double`, `single`, `int32`, …, `char`, `logical`, `cell`); a struct is a
//! group with `MATLAB_class = "struct"` whose members are its fields. HDF5 stores the
//! dimensions in C order, so MATLAB's N×1 column is the HDF5 shape [1, N]: the dimensions are
//! reversed and the data, read in HDF5's row-major order, is already MATLAB's column-major
//! order. Octave's `save -hdf5` layout (each variable a group holding `type` and `value`) is
//! read too: its `value` is the variable.
//!
//! Fields of a struct are listed and read as `struct.field` (nested structs as
//! `a.b.c`, at most [`MAX_DEPTH`] deep). The [`Limits`] apply to every dataset's declared
//! size (8 bytes per element) before it is read.

use crate::array::{MatClass, Scanned, VarInfo};
use crate::error::{Error, Format, Result};
use crate::limits::{Budget, Limits};
use crate::printable;
use hdf5_pure::{AttrValue, File, Group};

/// Deepest struct nesting read.
pub const MAX_DEPTH: usize = 4;

fn corrupt(e: impl std::fmt::Display) -> Error {
    Error::Hdf5 {
        message: printable(&e.to_string()),
    }
}

fn class_of(attrs: &std::collections::HashMap<String, AttrValue>) -> Option<String> {
    match attrs.get("MATLAB_class")? {
        AttrValue::String(s) | AttrValue::AsciiString(s) => Some(s.clone()),
        other => Some(format!("{other:?}")),
    }
}

fn matlab_class(name: &str) -> MatClass {
    use MatClass::*;
    match name {
        "double" => Double,
        "single" => Single,
        "int8" => Int8,
        "uint8" | "logical" => UInt8,
        "int16" => Int16,
        "uint16" => UInt16,
        "int32" => Int32,
        "uint32" => UInt32,
        "int64" => Int64,
        "uint64" => UInt64,
        "char" => Char,
        "cell" => Cell,
        "struct" => Struct,
        _ => Other(0),
    }
}

/// Lists (and with `data` reads) every variable of an HDF5 MAT file.
pub(crate) fn read(bytes: &[u8], data: bool, limits: &Limits) -> Result<Vec<Scanned>> {
    let file = File::from_bytes(bytes.to_vec()).map_err(corrupt)?;
    let mut out = Vec::new();
    let mut budget = Budget::new(limits);
    walk_group(&file.root(), "", data, 0, &mut budget, &mut out)?;
    Ok(out)
}

fn walk_group(
    g: &Group,
    prefix: &str,
    data: bool,
    depth: usize,
    budget: &mut Budget,
    out: &mut Vec<Scanned>,
) -> Result<()> {
    let mut datasets = g.datasets().map_err(corrupt)?;
    datasets.sort();
    let mut groups = g.groups().map_err(corrupt)?;
    groups.sort();
    // MATLAB keeps cell contents and references in "#refs#"; they are not variables.
    groups.retain(|n| !n.starts_with('#'));
    for name in &datasets {
        let ds = g.dataset(name).map_err(corrupt)?;
        let full = format!("{prefix}{}", printable(name));
        out.push(dataset(&ds, &full, data, budget)?);
    }
    for name in &groups {
        let sub = g.group(name).map_err(corrupt)?;
        let full = format!("{prefix}{}", printable(name));
        let attrs = sub.attrs().map_err(corrupt)?;
        let mut members = sub.datasets().map_err(corrupt)?;
        members.sort();
        // Octave's layout: a group with `type` and `value` is one variable.
        if class_of(&attrs).is_none()
            && members.iter().any(|m| m == "value")
            && members.iter().any(|m| m == "type")
        {
            let ds = sub.dataset("value").map_err(corrupt)?;
            let mut v = dataset(&ds, &full, data, budget)?;
            if v.info.class == MatClass::Other(0) {
                v.info.class = MatClass::Double;
            }
            out.push(v);
            continue;
        }
        let mut fields = members.clone();
        fields.extend(sub.groups().map_err(corrupt)?);
        fields.sort();
        let fields: Vec<String> = fields.iter().map(|f| printable(f)).collect();
        out.push(Scanned {
            info: VarInfo {
                name: full.clone(),
                dims: vec![1, 1],
                class: MatClass::Struct,
                complex: false,
                fields: fields.clone(),
            },
            data: None,
            fields: Vec::new(),
        });
        if depth + 1 < MAX_DEPTH {
            walk_group(&sub, &format!("{full}."), data, depth + 1, budget, out)?;
        }
    }
    Ok(())
}

fn dataset(
    ds: &hdf5_pure::Dataset,
    name: &str,
    data: bool,
    budget: &mut Budget,
) -> Result<Scanned> {
    let shape = ds.shape().map_err(corrupt)?;
    let attrs = ds.attrs().map_err(corrupt)?;
    let mut dims: Vec<usize> = shape.iter().rev().map(|&d| d as usize).collect();
    if dims.len() == 1 {
        dims.push(1);
    }
    if dims.is_empty() {
        dims = vec![1, 1];
    }
    let numel = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
    let numel = budget.charge(name, &dims, numel, |n| 8 * n as u64, Format::Hdf5)?;
    // A MATLAB empty array is stored as its dimensions with MATLAB_empty set.
    let empty = matches!(
        attrs.get("MATLAB_empty"),
        Some(AttrValue::U8(1) | AttrValue::U64(1) | AttrValue::I32(1) | AttrValue::U32(1))
    );
    let class_name = class_of(&attrs);
    let dtype = ds.dtype().map_err(corrupt)?;
    use hdf5_pure::DType;
    let numeric_dtype = matches!(
        dtype,
        DType::F32
            | DType::F64
            | DType::I8
            | DType::I16
            | DType::I32
            | DType::I64
            | DType::U8
            | DType::U16
            | DType::U32
            | DType::U64
    );
    let complex = matches!(dtype, DType::Compound(ref f) if f.iter().any(|(n, _)| n == "real" || n == "imag"));
    let class = match &class_name {
        Some(c) => matlab_class(c),
        None if numeric_dtype => MatClass::Double,
        None => MatClass::Other(0),
    };
    if empty {
        dims = vec![0, 0];
    }
    let values = if data && class.is_numeric() && numeric_dtype && !empty {
        let v = ds.read_f64().map_err(corrupt)?;
        if v.len() != numel {
            return Err(Error::ValueCount {
                name: name.to_string(),
                values: v.len(),
                declared: numel,
            });
        }
        Some(v)
    } else {
        None
    };
    Ok(Scanned {
        info: VarInfo {
            name: name.to_string(),
            dims,
            class,
            complex,
            fields: Vec::new(),
        },
        data: values,
        fields: Vec::new(),
    })
}
