//! 2m, beyond the exercise: Izz and k fitted by output error to each test's time histories,
//! which test determines which parameter, and the cross-validation between tests.

use super::Part2;
use crate::report::document::Section;
use crate::report::text::{f, fill};

/// Section 2m.
pub fn timedomain(s: &Part2) -> Section {
    let mut sec = Section::new(
        "2m",
        "Beyond the exercise: time-domain grey-box fits and cross-validation",
    );
    sec.p(fill(
        include_str!("timedomain_method.md"),
        &[
            (
                "max_samples",
                &crate::study::timedomain::MAX_SAMPLES.to_string(),
            ),
            ("held_c", &super::cornering::held_c(s.cases)),
            (
                "prefilter_hz",
                &crate::study::timedomain::PREFILTER_HZ.to_string(),
            ),
        ],
    ));
    let mut rows = Vec::new();
    // Plain numbers rounded at two significant digits of the half-width; k in kN/m.
    let iv = |u: &crate::ident::Uncertain, kilo: bool| {
        crate::report::text::ivr(&u.default, if kilo { 1e-3 } else { 1.0 })
    };
    // A parameter the test barely constrains says so beside its (log-scale) interval.
    let undetermined = |cell: String, e: &crate::study::timedomain::TdEstimate| {
        if e.determination.determined() {
            cell
        } else {
            format!("{cell}, {}", e.determination)
        }
    };
    for c in s.cases {
        for fit in &c.timedomain.fits {
            rows.push(vec![
                c.cornering.case.clone(),
                fit.test.clone(),
                undetermined(iv(&fit.izz.uncertain, false), &fit.izz),
                undetermined(iv(&fit.k.uncertain, true), &fit.k),
                match fit.zeroed_on_lead_in {
                    Some(t) => format!("zeroed on {} s lead-in", f(t, 2)),
                    None => "fitted".into(),
                },
                format!("{}", fit.sandwich_lag),
            ]);
        }
    }
    sec.table(
        "Table 2m.1: Izz and k from each test's time histories, with 95% intervals",
        &[
            "case",
            "test",
            "Izz [kg m²]",
            "k [kN/m]",
            "sensor offsets",
            "sandwich bandwidth [samples]",
        ],
        rows,
    );
    // Which test determines which parameter: the narrowest relative interval of each.
    for c in s.cases {
        let td = &c.timedomain;
        let mut parts = Vec::new();
        type Pick =
            fn(&crate::study::timedomain::TimeDomainFit) -> &crate::study::timedomain::TdEstimate;
        let picks: [(&Option<_>, &str, Pick); 2] = [
            (&td.izz_determined_by, "Izz", |f| &f.izz),
            (&td.k_determined_by, "k", |f| &f.k),
        ];
        for (bw, name, pick) in picks {
            if let Some(bw) = bw {
                let worst_determined = td
                    .fits
                    .iter()
                    .find(|x| x.test == bw.worst)
                    .is_none_or(|x| pick(x).determination.determined());
                let worst = if worst_determined {
                    format!("worst by the {} (±{}%)", bw.worst, f(bw.worst_score, 1))
                } else {
                    format!("is not determined by the {}", bw.worst)
                };
                parts.push(format!(
                    "{name} is determined best by the {} (±{}%) and {worst}",
                    bw.best,
                    f(bw.best_score, 1),
                ));
            }
        }
        if !parts.is_empty() {
            sec.p(format!("{}: {}.", c.cornering.case, parts.join("; ")));
        }
    }
    let mut rows = Vec::new();
    for c in s.cases {
        for p in &c.timedomain.cross_validation {
            rows.push(vec![
                c.cornering.case.clone(),
                p.parameters_from.clone(),
                p.test.clone(),
                format!("{} / {}", f(p.fit_percent[0], 1), f(p.fit_percent[1], 1)),
            ]);
        }
    }
    sec.table(
        "Table 2m.2: cross-validation, fit % a_y / r of every parameter set on every test",
        &["case", "parameters from", "test predicted", "fit % a_y / r"],
        rows,
    );
    // Which test's parameters predict the other tests best, from the numbers.
    for c in s.cases {
        if let Some(bw) = &c.timedomain.predicts {
            sec.p(format!(
                "{}: on the tests they were not fitted to, the parameters from {} predict best and those from {} worst.",
                c.cornering.case, bw.best, bw.worst
            ));
        }
    }
    sec
}
