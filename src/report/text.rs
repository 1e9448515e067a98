//! Number and list formatting of the report's sentences and tables: a value with `p`
//! decimals ([`f`]), a 95% interval ([`ci`], [`iv`]), a list of values ([`list`]) and "a, b
//! and c" ([`and_list`]). Comparisons at the printed precision are decided in
//! `study::verdict`.

use crate::stats::Interval;

/// `x` with `p` decimals.
pub fn f(x: f64, p: usize) -> String {
    format!("{x:.p$}")
}

/// An interval `[lo, hi]` with `p` decimals.
pub fn ci(v: [f64; 2], p: usize) -> String {
    format!("[{:.p$}, {:.p$}]", v[0], v[1])
}

/// A value and its 95% interval, `value [lo, hi]`, with `p` decimals.
pub fn iv(v: &Interval, p: usize) -> String {
    format!("{:.p$} {}", v.value, ci(v.ci95, p))
}

/// Values with `p` decimals, comma-separated.
pub fn list(v: &[f64], p: usize) -> String {
    v.iter().map(|x| f(*x, p)).collect::<Vec<_>>().join(", ")
}

/// "a, b and c".
pub fn and_list(items: &[String]) -> String {
    match items.len() {
        0 => String::new(),
        1 => items[0].clone(),
        n => format!("{} and {}", items[..n - 1].join(", "), items[n - 1]),
    }
}
