//! Part 1 of the exercise, the half-car ride model: 1a statics, 1b-1c equations and block
//! diagram, 1d-1e flat road and step, 1f road spectrum, 1g ride, 1h spectra, 1+ dampers.

mod damper;
pub mod equations;
mod flat_step;
mod ride;
mod road;
mod spectra;
mod statics;

use crate::error::Result;
use crate::report::document::Document;
use crate::study::all::Study;

/// Appends the sections of part 1.
pub fn part1(s: &Study, doc: &mut Document) -> Result<()> {
    let p1 = &s.part1;
    doc.sections.push(statics::mass_cg(p1));
    doc.sections.push(equations::equations());
    doc.sections.push(equations::block_diagram());
    doc.sections.push(flat_step::flat_road(p1)?);
    doc.sections.push(flat_step::road_step(p1)?);
    doc.sections.push(road::road_psd(p1)?);
    doc.sections.push(ride::ride(p1)?);
    doc.sections.push(spectra::spectra(p1)?);
    doc.sections.push(damper::dampers(p1)?);
    Ok(())
}
