//! The unit tests of the vdyn library, one module per source module (`ident_lsq` holds the
//! tests of `src/ident/lsq.rs`, `signal` those of `src/signal/mod.rs`), run through the
//! library's public API like every other test of `all`. They live here, not in
//! `#[cfg(test)] mod tests` blocks of `src/`, so that `cargo test --release` reuses the
//! release library that `cargo run --release` built instead of compiling all of it a second
//! time with `cfg(test)` (Cargo.toml: `[lib] test = false`); tests/architecture.rs fails on a
//! test left in `src/`. One module's tests: `cargo test --release --test all unit::ident_lsq::`.

use vdyn::model::single_track::Params;

/// A small understeering car for the tests of the single-track models and their neighbours:
/// m = 1300 kg, a = 1.0 m, b = 1.5 m, C_f = 100 kN/rad, C_r = 90 kN/rad, I_zz = 2000 kg m²,
/// steering ratio 17.
pub fn test_car() -> Params {
    Params {
        m: 1300.0,
        a: 1.0,
        b: 1.5,
        c1: 100e3,
        c2: 90e3,
        izz: 2000.0,
        is: 17.0,
    }
}

mod ident_frf_delay;
mod ident_frf_roll;
mod ident_frf_uncertainty;
mod ident_lsq;
mod ident_qp;
mod ident_small_signal;
mod io_atomic;
mod io_fitfile;
mod io_fitfile_migrate;
mod io_handling;
mod io_input;
mod io_lock;
mod io_mat;
mod io_names;
mod io_sensors;
mod lti;
mod lti_track;
mod model_axle;
mod model_brush;
mod model_halfcar;
mod model_single_track;
mod model_single_track_roll;
mod parallel;
mod plausible;
mod plot;
mod report_document;
mod report_document_captions;
mod report_document_html;
mod report_part1;
mod report_part1_equations;
mod report_part2;
mod report_part2_cases;
mod report_part3_tyre;
mod report_text;
mod signal;
mod signal_filter;
mod signal_iri;
mod signal_iso2631;
mod signal_iso7401;
mod signal_iso8608;
mod signal_mounting;
mod stats;
mod study_cornering;
mod study_coverage;
mod study_derived;
mod study_eigen;
mod study_manoeuvres;
mod study_relaxation;
mod study_ride;
mod study_verdict;
mod study_wording;
mod synth_manoeuvres;
mod synth_rng;
mod synth_road;
mod units;
