//! Part 2 of the exercise, the single-track handling model, for every case: 2s the sensor
//! mounting and the corrections of the handling records, 2a-2b centre of
//! gravity and corner radius, 2c-2e steady-state cornering, 2f-2h frequency responses and
//! tyre relaxation, 2i eigenvalues, 2j-2k manoeuvres, and beyond the exercise 2l axle
//! characteristics, 2m time-domain fits, 2+ the synthetic data's truth; `2all` every case
//! side by side.

pub mod cases;
mod cg_radius;
mod cornering;
mod eigen;
mod frf;
mod manoeuvres;
mod mounting;
mod nonlinear;
mod timedomain;
mod truth;

pub use cases::case_table;

use crate::error::Result;
use crate::report::document::Document;
use crate::study::all::{CaseStudy, Study};

/// What part 2 is rendered from: every case of the study (the single page), or one case
/// (its page in a campaign), with the study-wide items part 2 refers to.
pub struct Part2<'a> {
    /// The cases, in order.
    pub cases: &'a [CaseStudy],
    /// 2d: every case against the first (empty on a case page).
    pub case_changes: &'a [crate::study::cornering::CaseChange],
    /// 2i of these cases.
    pub eigen: &'a crate::study::dynamics::EigenStudy,
    /// The study's options.
    pub options: &'a crate::study::all::StudyOptions,
    /// The data folder's declaration (truth and coverage of synthetic data).
    pub provenance: &'a crate::study::Provenance,
}

impl Part2<'_> {
    /// Case names in order.
    pub fn case_names(&self) -> Vec<String> {
        self.cases
            .iter()
            .map(|c| c.cornering.case.clone())
            .collect()
    }
}

impl Study {
    /// The part-2 view of the whole study.
    pub fn part2(&self) -> Part2<'_> {
        Part2 {
            cases: &self.cases,
            case_changes: &self.case_changes,
            eigen: &self.eigen,
            options: &self.options,
            provenance: &self.provenance,
        }
    }
}

/// A row of a table: a label and one cell per case.
fn row(label: &str, cases: &[CaseStudy], cell: impl Fn(&CaseStudy) -> String) -> Vec<String> {
    std::iter::once(label.to_string())
        .chain(cases.iter().map(cell))
        .collect()
}

/// Appends the sections of part 2 of `s`'s cases.
pub fn part2(s: &Part2, doc: &mut Document) -> Result<()> {
    let names = s.case_names();
    let mut head = vec!["quantity"];
    head.extend(names.iter().map(|n| n.as_str()));
    doc.sections.push(mounting::mounting(s));
    doc.sections.push(cg_radius::cg(s, &head));
    doc.sections.push(cg_radius::radius(s, &head)?);
    doc.sections.push(cornering::stiffness(s, &head)?);
    doc.sections.push(cornering::understeer(s, &head));
    doc.sections.push(cornering::yaw_gain(s)?);
    doc.sections.extend(frf::frf(s, &head)?);
    doc.sections.push(eigen::eigen(s)?);
    doc.sections.extend(manoeuvres::manoeuvres(s)?);
    doc.sections.push(nonlinear::nonlinear(s, &head)?);
    doc.sections.push(timedomain::timedomain(s));
    if s.provenance.synthetic {
        doc.sections.push(truth::truth(s));
    }
    Ok(())
}
