//! Part 1 of the exercise, the half-car ride model: 1a statics, 1b-1c equations and block
//! diagram, 1d-1e flat road and step, 1f road spectrum, 1g ride, 1h spectra, 1+ dampers.

mod damper;
mod equations;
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

#[cfg(test)]
mod tests {
    use crate::report::text::fill;

    #[test]
    fn flat_road_template_has_exactly_its_placeholders() {
        let t = include_str!("flat_road.md");
        let names = [
            "hand_mm",
            "spring_front_mm",
            "preload_front",
            "spring_front",
            "spring_rear_mm",
            "preload_rear",
            "spring_rear",
            "tyre_front_mm",
            "tyre_rear_mm",
            "cg_moves",
            "cg_mm",
            "max_acc",
        ];
        for n in names {
            assert_eq!(t.matches(&format!("{{{n}}}")).count(), 1, "{n}");
        }
        let values: Vec<(&str, &str)> = names.iter().map(|n| (*n, "7")).collect();
        let p = fill(t, &values);
        assert!(!p.contains('{') && !p.contains('}'), "{p}");
        assert!(p.contains("the CG 7 7 mm"), "{p}");
    }
}
