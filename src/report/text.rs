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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_lists_and_intervals() {
        assert_eq!(f(1.23456, 2), "1.23");
        assert_eq!(f(-0.5, 0), "-0");
        assert_eq!(ci([1.0, 2.25], 1), "[1.0, 2.2]");
        let v = Interval {
            value: 1.23456,
            ci95: [3.0, 3.3],
        };
        assert_eq!(iv(&v, 2), "1.23 [3.00, 3.30]");
        assert_eq!(list(&[1.0, 2.5], 1), "1.0, 2.5");
        assert_eq!(list(&[], 1), "");
    }

    #[test]
    fn and_list_joins_the_last_with_and() {
        let s = |v: &[&str]| and_list(&v.iter().map(|x| x.to_string()).collect::<Vec<_>>());
        assert_eq!(s(&[]), "");
        assert_eq!(s(&["a"]), "a");
        assert_eq!(s(&["a", "b"]), "a and b");
        assert_eq!(s(&["a", "b", "c"]), "a, b and c");
    }

    #[test]
    fn fill_replaces_named_placeholders_and_drops_the_final_newline() {
        let t = "From {a} to {b} m/s², {a} again; {missing} stays.\n";
        assert_eq!(
            fill(t, &[("a", "1"), ("b", "2.5")]),
            "From 1 to 2.5 m/s², 1 again; {missing} stays."
        );
        assert_eq!(fill("static\n", &[]), "static");
    }
}
