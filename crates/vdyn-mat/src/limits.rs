//! What one file may make the reader allocate: a file is untrusted input, and a small
//! compressed file can declare (or inflate to) gigabytes.
//!
//! The limits are a value passed to every reading call; the crate keeps no state, so two
//! readers with different limits can run in one process at the same time.

use crate::error::{Error, Format, Result};

/// Limits on what one MAT file may make the reader read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Largest number of bytes one file may hold or inflate to, over all its variables.
    pub max_input_bytes: u64,
    /// Largest number of elements of one variable.
    pub max_samples: u64,
}

/// Default [`Limits::max_input_bytes`]: 2 GiB.
pub const DEFAULT_MAX_INPUT_BYTES: u64 = 2 << 30;
/// Default [`Limits::max_samples`]: 50 million (400 MB of doubles; 14 h at 1 kHz).
pub const DEFAULT_MAX_SAMPLES: u64 = 50_000_000;

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_input_bytes: DEFAULT_MAX_INPUT_BYTES,
            max_samples: DEFAULT_MAX_SAMPLES,
        }
    }
}

/// The bytes one file has left to spend, starting at [`Limits::max_input_bytes`], and the
/// limits it was started from.
pub(crate) struct Budget {
    pub(crate) limits: Limits,
    left: u64,
}

impl Budget {
    pub(crate) fn new(limits: &Limits) -> Self {
        Budget {
            limits: *limits,
            left: limits.max_input_bytes,
        }
    }

    /// Checks a variable of `numel` elements (None: the dimensions overflow) taking `bytes`
    /// against the limits, and charges the bytes; returns the number of elements.
    pub(crate) fn charge(
        &mut self,
        name: &str,
        dims: &[usize],
        numel: Option<usize>,
        bytes: impl FnOnce(usize) -> u64,
        format: Format,
    ) -> Result<usize> {
        let Some(numel) = numel else {
            return Err(Error::DimensionsOverflow {
                name: name.to_string(),
                dims: dims.to_vec(),
                format,
            });
        };
        if numel as u64 > self.limits.max_samples {
            return Err(Error::TooManyElements {
                name: name.to_string(),
                elements: numel as u64,
                limit: self.limits.max_samples,
                format,
            });
        }
        let bytes = bytes(numel);
        if bytes > self.left {
            return Err(Error::VariableTooLarge {
                name: name.to_string(),
                bytes,
                limit: self.limits.max_input_bytes,
                format,
            });
        }
        self.left -= bytes;
        Ok(numel)
    }
}

/// A byte count for messages: "1.6 GB", "512 MiB", "300 bytes".
pub fn bytes_text(n: u64) -> String {
    if n >= 1 << 30 && n.is_multiple_of(1 << 30) {
        format!("{} GiB", n >> 30)
    } else if n >= 1 << 20 && n.is_multiple_of(1 << 20) {
        format!("{} MiB", n >> 20)
    } else if n >= 1_000_000_000 {
        format!("{:.1} GB", n as f64 / 1e9)
    } else if n >= 1_000_000 {
        format!("{:.1} MB", n as f64 / 1e6)
    } else {
        format!("{n} bytes")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_counts_print_in_the_unit_they_were_given_in() {
        assert_eq!(bytes_text(2 << 30), "2 GiB");
        assert_eq!(bytes_text(512 << 20), "512 MiB");
        assert_eq!(bytes_text(1_600_000_000), "1.6 GB");
        assert_eq!(bytes_text(8_000_000), "8.0 MB");
        assert_eq!(bytes_text(999), "999 bytes");
    }

    #[test]
    fn a_budget_is_spent_across_variables_and_refuses_the_one_over_it() {
        let l = Limits {
            max_input_bytes: 100,
            max_samples: 10,
        };
        let mut b = Budget::new(&l);
        b.charge("a", &[8, 1], Some(8), |_| 60, Format::Level5)
            .unwrap();
        let e = b
            .charge("b", &[8, 1], Some(8), |_| 60, Format::Level5)
            .unwrap_err();
        assert!(
            matches!(e, Error::VariableTooLarge { ref name, bytes: 60, limit: 100, .. } if name == "b")
        );
        let e = b
            .charge("c", &[11, 1], Some(11), |_| 0, Format::Hdf5)
            .unwrap_err();
        assert!(matches!(
            e,
            Error::TooManyElements {
                elements: 11,
                limit: 10,
                format: Format::Hdf5,
                ..
            }
        ));
        let e = b
            .charge("d", &[usize::MAX, 2], None, |_| 0, Format::Level5)
            .unwrap_err();
        assert!(
            matches!(e, Error::DimensionsOverflow { ref dims, .. } if dims == &[usize::MAX, 2])
        );
        // Exactly at the limit is allowed.
        assert_eq!(
            b.charge("e", &[10, 1], Some(10), |_| 40, Format::Level5)
                .unwrap(),
            10
        );
    }
}
