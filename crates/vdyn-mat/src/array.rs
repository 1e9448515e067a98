//! What a file holds: the listing of its variables ([`VarInfo`]), the real numeric arrays
//! read from it ([`MatArray`]) and the two together ([`MatFile`]) with lookup by name.

use crate::error::{dims_text, Error, Result};

/// The MATLAB class of a variable, as stored in its array flags.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatClass {
    Cell,
    Struct,
    Object,
    Char,
    Sparse,
    Double,
    Single,
    /// MATLAB's logical (Level 5: uint8 with the logical flag; Octave's `bool`), read as 0/1.
    Logical,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Other(u8),
}

impl MatClass {
    pub(crate) fn from_code(c: u8) -> Self {
        use MatClass::*;
        match c {
            1 => Cell,
            2 => Struct,
            3 => Object,
            4 => Char,
            5 => Sparse,
            6 => Double,
            7 => Single,
            8 => Int8,
            9 => UInt8,
            10 => Int16,
            11 => UInt16,
            12 => Int32,
            13 => UInt32,
            14 => Int64,
            15 => UInt64,
            o => Other(o),
        }
    }

    /// MATLAB's name for the class (`double`, `struct`, ...).
    pub fn name(&self) -> String {
        use MatClass::*;
        match self {
            Cell => "cell".into(),
            Struct => "struct".into(),
            Object => "object".into(),
            Char => "char".into(),
            Sparse => "sparse".into(),
            Double => "double".into(),
            Single => "single".into(),
            Logical => "logical".into(),
            Int8 => "int8".into(),
            UInt8 => "uint8".into(),
            Int16 => "int16".into(),
            UInt16 => "uint16".into(),
            Int32 => "int32".into(),
            UInt32 => "uint32".into(),
            Int64 => "int64".into(),
            UInt64 => "uint64".into(),
            Other(c) => format!("class {c}"),
        }
    }

    /// True for the dense numeric classes read as f64.
    pub fn is_numeric(&self) -> bool {
        use MatClass::*;
        matches!(
            self,
            Double
                | Single
                | Logical
                | Int8
                | UInt8
                | Int16
                | UInt16
                | Int32
                | UInt32
                | Int64
                | UInt64
        )
    }
}

/// One variable as listed by [`crate::scan`].
#[derive(Clone, Debug, PartialEq)]
pub struct VarInfo {
    /// Variable name.
    pub name: String,
    /// Dimensions (rows, columns, ...).
    pub dims: Vec<usize>,
    /// MATLAB class.
    pub class: MatClass,
    /// Complex flag.
    pub complex: bool,
    /// Field names, for a struct variable.
    pub fields: Vec<String>,
}

impl VarInfo {
    /// Number of elements.
    pub fn numel(&self) -> usize {
        self.dims.iter().product()
    }

    /// `3000x1` style size string.
    pub fn size_string(&self) -> String {
        dims_text(&self.dims)
    }
}

/// A variable read as real f64 numbers (column-major, as MATLAB stores them).
#[derive(Clone, Debug, PartialEq)]
pub struct MatArray {
    /// Variable name.
    pub name: String,
    /// Dimensions (rows, columns, ...).
    pub dims: Vec<usize>,
    /// Values in column-major order.
    pub data: Vec<f64>,
}

impl MatArray {
    /// A column vector.
    pub fn column(name: &str, data: Vec<f64>) -> Self {
        MatArray {
            name: name.to_string(),
            dims: vec![data.len(), 1],
            data,
        }
    }

    /// A matrix from columns of equal length.
    pub fn from_columns(name: &str, cols: &[&[f64]]) -> Self {
        let rows = cols.first().map_or(0, |c| c.len());
        let mut data = Vec::with_capacity(rows * cols.len());
        for c in cols {
            data.extend_from_slice(c);
        }
        MatArray {
            name: name.to_string(),
            dims: vec![rows, cols.len()],
            data,
        }
    }

    /// Rows and columns of a 2-D array.
    pub fn shape(&self) -> (usize, usize) {
        (
            self.dims.first().copied().unwrap_or(0),
            self.dims.iter().skip(1).product(),
        )
    }

    /// Column `j` of a 2-D array.
    pub fn col(&self, j: usize) -> &[f64] {
        let (r, _) = self.shape();
        &self.data[j * r..(j + 1) * r]
    }

    /// True when one of the dimensions is 1 (a row or column vector).
    pub fn is_vector(&self) -> bool {
        let (r, c) = self.shape();
        r == 1 || c == 1
    }
}

/// A variable as a decoder found it: its listing, its numbers when read, and (Level 5
/// structs) its fields, each its own variable.
pub(crate) struct Scanned {
    pub(crate) info: VarInfo,
    pub(crate) data: Option<Vec<f64>>,
    pub(crate) fields: Vec<Scanned>,
}

impl Scanned {
    /// A variable followed by its struct fields (depth first), each as its own entry.
    pub(crate) fn flatten_into(mut self, out: &mut Vec<Scanned>) {
        let fields = std::mem::take(&mut self.fields);
        out.push(self);
        for f in fields {
            f.flatten_into(out);
        }
    }
}

/// Every variable of a file and the real numeric ones read as f64. Struct, cell, char,
/// sparse and complex variables are listed in [`vars`](Self::vars); asking for one by name
/// ([`get`](Self::get)) says why it is not readable.
#[derive(Clone, Debug)]
pub struct MatFile {
    /// All variables the file holds, readable or not, struct fields as `struct.field`.
    pub vars: Vec<VarInfo>,
    arrays: Vec<MatArray>,
}

impl MatFile {
    pub(crate) fn from_scanned(scanned: Vec<Scanned>) -> Self {
        let mut vars = Vec::with_capacity(scanned.len());
        let mut arrays = Vec::new();
        for s in scanned {
            if let Some(data) = s.data {
                arrays.push(MatArray {
                    name: s.info.name.clone(),
                    dims: s.info.dims.clone(),
                    data,
                });
            }
            vars.push(s.info);
        }
        MatFile { vars, arrays }
    }

    /// The numeric variable `name` (or the field `s.name` of the one top-level struct that
    /// has it, see [`resolve`](Self::resolve)), or why there is none: [`Error::Missing`],
    /// [`Error::Complex`], [`Error::NotNumeric`] or [`Error::Ambiguous`].
    pub fn get(&self, name: &str) -> Result<&MatArray> {
        match self.resolve(name)? {
            Some(var) => self.get_plain(&var),
            None => self.get_plain(name),
        }
    }

    /// The variable that holds `name`: `name` itself, or the field `s.name` of the file's one
    /// 1x1 struct `s` (at any depth: `data.meas.name`) that has such a field (MATLAB's and
    /// Octave's habit of saving a struct of channels). None: neither exists. Several
    /// structs with the field are [`Error::Ambiguous`]: the choice is the caller's, with a
    /// dotted name. A struct array with the field is [`Error::StructArray`].
    pub fn resolve(&self, name: &str) -> Result<Option<String>> {
        if self.vars.iter().any(|v| v.name == name) {
            return Ok(Some(name.to_string()));
        }
        let with_field =
            |v: &&VarInfo| v.class == MatClass::Struct && v.fields.iter().any(|f| f == name);
        let holders: Vec<String> = self
            .vars
            .iter()
            .filter(with_field)
            .filter(|v| v.numel() == 1)
            .map(|v| format!("{}.{name}", v.name))
            .collect();
        match holders.len() {
            0 => match self.vars.iter().filter(with_field).find(|v| v.numel() != 1) {
                Some(v) => Err(Error::StructArray {
                    name: v.name.clone(),
                    dims: v.dims.clone(),
                }),
                None => Ok(None),
            },
            1 => Ok(holders.into_iter().next()),
            _ => Err(Error::Ambiguous {
                name: name.to_string(),
                holders,
            }),
        }
    }

    /// A variable whose name differs from `name` only in letter case (`AY` for `ay`), or
    /// whose last dotted part does (`meas.AY`): what the user probably meant.
    pub fn similar(&self, name: &str) -> Option<&str> {
        let last = |n: &str| n.rsplit('.').next().unwrap_or(n).to_string();
        self.vars
            .iter()
            .filter(|v| v.class != MatClass::Struct)
            .find(|v| {
                v.name.eq_ignore_ascii_case(name) || last(&v.name).eq_ignore_ascii_case(&last(name))
            })
            .map(|v| v.name.as_str())
    }

    /// [`get`](Self::get) without the struct lookup.
    fn get_plain(&self, name: &str) -> Result<&MatArray> {
        if let Some(a) = self.arrays.iter().find(|a| a.name == name) {
            return Ok(a);
        }
        let name = name.to_string();
        // `meas.t` of a struct array `meas`.
        let array_of = self.vars.iter().find(|v| {
            v.class == MatClass::Struct
                && v.numel() != 1
                && name.starts_with(&format!("{}.", v.name))
        });
        if let Some(v) = array_of {
            return Err(Error::StructArray {
                name: v.name.clone(),
                dims: v.dims.clone(),
            });
        }
        Err(match self.vars.iter().find(|v| v.name == name) {
            Some(v) if v.complex => Error::Complex { name },
            Some(v) if v.class == MatClass::Struct && v.numel() != 1 => Error::StructArray {
                name,
                dims: v.dims.clone(),
            },
            Some(v) => Error::NotNumeric {
                name,
                dims: v.dims.clone(),
                class: v.class,
            },
            None => Error::Missing {
                name,
                available: self.vars.clone(),
            },
        })
    }

    /// The readable numeric arrays, in the file's order.
    pub fn arrays(&self) -> &[MatArray] {
        &self.arrays
    }

    /// Takes the numbers of the numeric variable `name` out (leaving it empty), so that a
    /// reader keeps one copy of them.
    pub fn take(&mut self, name: &str) -> Option<Vec<f64>> {
        self.arrays
            .iter_mut()
            .find(|a| a.name == name)
            .map(|a| std::mem::take(&mut a.data))
    }
}

/// Describes variables in one line: `t 3000x1 double, ay 3000x1 double` (or `no variables`).
pub fn describe(vars: &[VarInfo]) -> String {
    if vars.is_empty() {
        return "no variables".into();
    }
    vars.iter()
        .map(|v| format!("{} {} {}", v.name, v.size_string(), v.class.name()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A name from a file as it may be printed: control characters (a newline in a corrupt
/// name would break a one-line message) become `?`.
pub fn printable(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { '?' } else { c })
        .collect()
}
