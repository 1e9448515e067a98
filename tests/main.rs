//! vdyn's integration tests, compiled and linked as one test binary (the `all` target in
//! Cargo.toml, with `autotests = false`) instead of one binary per file: each file of `tests/`
//! is a module here, so a test's name starts with its file's name (`frf::…` is in
//! `tests/frf.rs`), and `cargo test --release --test all frf::` runs one file's tests.
//! `common` holds the helpers the files share (`use crate::common`); `unit` (tests/unit/)
//! holds the library's unit tests, one module per source module, so `cargo test --release
//! --test all unit::ident_lsq::` runs those of `src/ident/lsq.rs`. No test changes the
//! process's working directory, environment or signal handlers, so all of them can share one
//! process; tests/architecture.rs checks that every file of `tests/` is declared here.

mod common;

mod adversarial;
mod architecture;
mod axle;
mod brush;
mod campaign;
mod chain;
mod cli;
mod config;
mod cornering;
mod coverage;
mod delay;
mod derived;
mod figure_series;
mod frf;
mod fuzz;
mod halfcar;
mod hostile;
mod identification;
mod inspect;
mod lifecycle;
mod lsq;
mod mat_decoder;
mod matlab_files;
mod mounted_records;
mod mounting;
mod octave_files;
mod properties;
mod readme;
mod report;
mod roll;
mod sensors_pg;
mod sim;
mod small_signal;
mod special_speed;
mod synth;
mod tall_car;
mod tyre;
mod unit;
mod unit_mistakes;
mod untrusted;
