//! 2s, before the handling items: how the handling records were taken and what was done
//! about it before every fit of part 2. With a `[sensors]` table in vehicle.toml, each
//! record's corrections (delays and filter group delays removed, the IMU's lever arm, the
//! body-fixed accelerometer turned to the road frame with the roll channel or a roll gradient,
//! the slip sensor moved to the CG), each sized at the record's largest |a_y| (β at its
//! largest |r|), and the kinematic check of the corrected record; without one, the effects
//! left uncorrected with their size, as `vdyn inspect` prints them. The numbers and their
//! words come from [`crate::study::mounting`]; this file only lays them out.

use super::Part2;
use crate::report::document::Section;
use crate::study::mounting::CaseMounting;

/// The rows of Table 2s.1 for one case: (case, record, kind, what and how much).
fn rows(case: &str, m: &CaseMounting) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for r in &m.records {
        let file = r
            .test
            .map_or_else(|| "(record)".to_string(), |t| t.file_name(case));
        let mut push = |kind: &str, what: String| {
            out.push(vec![case.to_string(), file.clone(), kind.to_string(), what]);
        };
        for c in &r.corrections {
            push("corrected", c.to_string());
        }
        for u in &r.uncorrected {
            push("not corrected", u.to_string());
        }
        // Without a table a kinematic disagreement is already one of the uncorrected effects.
        if let (true, Some(k)) = (m.corrected(), &r.kinematics) {
            push("check of the corrected record", k.to_string());
        }
    }
    out
}

/// Section 2s.
pub fn mounting(s: &Part2) -> Section {
    let mut t = Section::new(
        "2s",
        "Sensor mounting: what was corrected in the handling records",
    );
    let Some(first) = s.cases.first() else {
        return t;
    };
    let m = &first.mounting;
    t.p(format!(
        "Mounting in use (the [sensors] table of vehicle.toml): {}.",
        m.in_use
    ));
    if m.corrected() {
        t.p("Before any fit of part 2 every handling record is corrected to the CG in a frame parallel to the road \
            (the reference point and axes the single-track model is stated in): each channel's known delay \
            and the group delay of its known anti-alias filter are removed (the record loses the samples at its \
            ends that no longer have every channel); the IMU's lever arm is removed from a_y (ṙ, roll rate and \
            roll acceleration terms); a body-fixed accelerometer, which reads a_y cos φ + g sin φ, is turned to the \
            road frame with the roll channel (or, without one, the roll gradient of [geometry]) and its yaw rate \
            divided by cos φ; β of the slip sensor is moved to the CG with the yaw and roll rates. Table 2s.1 \
            gives each correction of each record with its size at the record's largest |a_y| (for β at its \
            largest |r|), in the channel's unit and as a percentage of the corrected a_y there. The last row of \
            each record compares its steady samples' a_y with u·r, which hold at the CG in the road frame: \
            agreement checks the corrections against the record's own kinematics.");
    } else {
        t.p("vehicle.toml has no [sensors] table, so the records are read as taken at the CG, in the road frame \
            and at the same instant. Table 2s.1 gives what this leaves uncorrected in each record, each with its \
            size from the record (as `vdyn inspect` prints it). If the instruments sit elsewhere, are body-fixed \
            or arrive late, give their positions, filters and delays in [sensors] of vehicle.toml and run again.");
    }
    let mut all = Vec::new();
    for c in s.cases {
        all.extend(rows(&c.cornering.case, &c.mounting));
    }
    t.table(
        if m.corrected() {
            "Table 2s.1: corrections applied to each handling record, with their size"
        } else {
            "Table 2s.1: effects left uncorrected in each handling record, with their size"
        },
        &["case", "record", "", "what and how much"],
        all,
    );
    t
}
