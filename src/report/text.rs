//! Number and list formatting of the report's sentences and tables: a value with `p`
//! decimals ([`f`]), a 95% interval ([`ci`], [`iv`]), a list of values ([`list`]) and "a, b
//! and c" ([`and_list`]). Comparisons at the printed precision are decided in
//! `study::verdict`.
//!
//! Tables print plain numbers, never e-notation: a value with an interval is rounded where
//! two significant digits of the interval's half-width end ([`ivr`], the rule of
//! `study::derived::decimals`), a value without one to a number of significant digits
//! ([`sig`]), and a large force per unit in kN (`scale` 1e-3 with the unit in the header).
//! A p value prints with three decimals, or as "< 0.001" ([`p_value`]).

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

/// `x` in plain notation rounded at decimal place `d` (negative: to tens, hundreds, …); a
/// value that rounds to zero prints without a minus sign.
pub fn plain(x: f64, d: i32) -> String {
    let s = crate::study::derived::rounded(x, d);
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// The decimal place of `n` significant digits of `x` (n − 1 decimals for zero or a
/// non-finite value).
pub fn sig_decimals(x: f64, n: i32) -> i32 {
    if x == 0.0 || !x.is_finite() {
        return n - 1;
    }
    n - 1 - x.abs().log10().floor() as i32
}

/// `x` with `n` significant digits in plain notation.
pub fn sig(x: f64, n: i32) -> String {
    plain(x, sig_decimals(x, n))
}

/// The decimal place of a value with this 95% interval: two significant digits of the
/// half-width; four significant digits of `value` when the interval has no width.
pub fn interval_decimals(value: f64, ci95: [f64; 2]) -> i32 {
    crate::study::derived::decimals(0.5 * (ci95[1] - ci95[0]).abs(), sig_decimals(value, 4))
}

/// A value and its 95% interval, `value [lo, hi]`, times `scale` (1e-3 for kN), in plain
/// notation rounded at two significant digits of the half-width (of each side's distance
/// for an asymmetric, log-scale interval: [`crate::study::derived::interval_places`]).
pub fn ivr(v: &Interval, scale: f64) -> String {
    let (x, lo, hi) = (v.value * scale, v.ci95[0] * scale, v.ci95[1] * scale);
    let [dv, dl, dh] = crate::study::derived::interval_places(x, [lo, hi], sig_decimals(x, 4));
    format!("{} [{}, {}]", plain(x, dv), plain(lo, dl), plain(hi, dh))
}

/// `x` with at most `n` significant digits in plain notation, trailing zeros dropped and an
/// exact zero as `0`: a given or held value, "1234.5", "0.125", "123457".
pub fn short(x: f64, n: i32) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    without_trailing_zeros(sig(x, n))
}

/// A plain number without the zeros that end its decimals (and without a bare point).
pub fn without_trailing_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A matrix as text, one `  [a  b  c]` line a row: every entry with five significant digits
/// in plain notation ([`short`]), columns right-aligned.
pub fn matrix(m: &[Vec<f64>]) -> String {
    let cell = |x: f64| short(x, 5);
    let cells: Vec<Vec<String>> = m
        .iter()
        .map(|r| r.iter().map(|&x| cell(x)).collect())
        .collect();
    let cols = cells.iter().map(Vec::len).max().unwrap_or(0);
    let width: Vec<usize> = (0..cols)
        .map(|j| {
            cells
                .iter()
                .filter_map(|r| r.get(j))
                .map(|c| c.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    cells
        .iter()
        .map(|r| {
            let row: Vec<String> = r
                .iter()
                .zip(&width)
                .map(|(c, w)| format!("{c:>w$}"))
                .collect();
            format!("  [{}]\n", row.join("  "))
        })
        .collect()
}

/// Scientific notation without "e", shared with the CLI's sentences.
pub use crate::study::wording::sci;

/// A p value: three decimals, or "< 0.001" below that.
pub fn p_value(p: f64) -> String {
    if p < 0.001 {
        "< 0.001".into()
    } else {
        f(p, 3)
    }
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

/// A paragraph template (a file next to the part that uses it, included at build time) with
/// every `{name}` replaced by its value; the file's final newline is not part of the text.
/// A placeholder with no value stays as it is, so a test of the rendered text sees it.
pub fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut out = template.trim_end_matches('\n').to_string();
    for (name, value) in values {
        out = out.replace(&format!("{{{name}}}"), value);
    }
    out
}
