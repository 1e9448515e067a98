//! 1h: the acceleration spectra of the ride, their peaks against the modes and the
//! wheelbase-filter notches, and the modes of the half car.

use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{f, list};
use crate::study::all::Part1;
use crate::study::verdict::Notch;

/// Section 1h.
pub fn spectra(p1: &Part1) -> Result<Section> {
    let rr = &p1.ride;
    let mut s1h = Section::new("1h", "Acceleration spectra");
    let mname = |i: usize| {
        rr.modes
            .get(i)
            .map(|m| format!("{} {} Hz", m.name, f(m.damped_hz, 2)))
            .unwrap_or_default()
    };
    // Every statement on the spectra is chosen by what was measured on them.
    let sp = &rr.spectra;
    let at_modes = |i: usize, which: &str| {
        if sp.peak_near_mode[i] {
            format!("at the {which}")
        } else {
            format!("away from the {which}")
        }
    };
    let pitch_note = if !sp.peak_near_mode[1] && !rr.heave_notches_hz.is_empty() {
        format!(
            " (the wheelbase filter passes pitch input most strongly at V/(2L) = {} Hz, where the heave input cancels)",
            f(rr.heave_notches_hz[0], 2)
        )
    } else {
        String::new()
    };
    let notch = |n: Notch, spectrum: &str, what: &str| {
        match n {
        Notch::NotReached => {
            format!("the {spectrum} spectrum does not reach the first {what} frequency")
        }
        Notch::Clear { depth } => format!(
            "the {spectrum} spectrum falls to {}% of its level 15% to either side",
            f(100.0 * depth, 0)
        ),
        Notch::Coupled { depth } => format!(
            "the {spectrum} spectrum shows no clear notch there ({}% of its level 15% to either side): heave and pitch are coupled in this car, so the other input reaches it",
            f(100.0 * depth, 0)
        ),
    }
    };
    s1h.p(format!(
        "Below {} Hz (between the body modes and wheel hop) the CG spectrum peaks at {} Hz, {}, and the pitch spectrum at {} Hz, {}{pitch_note}; above it the front and rear unsprung spectra peak at {} and {} Hz, {} ({}, {}). The front and rear wheels see the same road L/V = {} s apart, so the heave input cancels at (2k+1)·V/(2L) = {} Hz and the pitch input at k·V/L = {} Hz (marked): at the first heave cancellation {}, and at the first pitch cancellation {}.",
        f(sp.band_split_hz, 2),
        f(sp.peak_hz[0], 2),
        at_modes(0, &format!("body modes ({}, {})", mname(0), mname(1))),
        f(sp.peak_hz[1], 2),
        at_modes(1, "body modes"),
        f(sp.peak_hz[2], 2),
        f(sp.peak_hz[3], 2),
        match (sp.peak_near_mode[2], sp.peak_near_mode[3]) {
            (true, true) => "both at wheel hop",
            (false, false) => "both away from wheel hop",
            (true, false) => "the front at wheel hop, the rear away from it",
            (false, true) => "the rear at wheel hop, the front away from it",
        },
        mname(2),
        mname(3),
        f(rr.wheelbase_delay_s, 3),
        list(&rr.heave_notches_hz, 2),
        list(&rr.pitch_notches_hz, 2),
        notch(sp.notch[0], "CG", "heave-cancellation"),
        notch(sp.notch[1], "pitch", "pitch-cancellation")
    ));
    fig(
        &mut s1h,
        plot::halfcar::spectra(
            &rr.psd_f,
            &rr.psd,
            &rr.modes,
            &rr.heave_notches_hz,
            &rr.pitch_notches_hz,
            crate::study::ride::SPECTRA_F_MAX,
        ),
    )?;
    s1h.table(
        "Table 1h.1: modes of the half car",
        &["mode", "undamped [Hz]", "damped [Hz]", "damping ratio"],
        p1.modes
            .iter()
            .map(|m| {
                vec![
                    m.name.clone(),
                    f(m.undamped_hz, 3),
                    f(m.damped_hz, 3),
                    f(m.damping_ratio, 3),
                ]
            })
            .collect(),
    );
    Ok(s1h)
}
