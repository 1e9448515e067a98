//! The coverage study of the default intervals on the virtual proving ground (the
//! `coverage` example runs it over many seeds; a test over a few): the default pipeline's
//! C1, C2 (steady state) and Izz, k (FRFs with relaxation) of every case of a data folder,
//! and the noise-free twin of a reference vehicle whose fit gives the target the intervals
//! should contain.

use super::{cornering, dynamics, Folder, InputFile, Test};
use crate::error::{Error, Result};
use crate::ident::Interval;

/// One estimate of the coverage study.
#[derive(Clone, Debug)]
pub struct Estimate {
    /// Case.
    pub case: String,
    /// "C1", "C2", "Izz" (relaxation model) or "k".
    pub parameter: &'static str,
    /// Value and default 95% interval.
    pub interval: Interval,
}

impl Estimate {
    /// The key of truth.toml's `[cases.<case>]` that holds this parameter's truth.
    pub fn truth_key(&self) -> &'static str {
        match self.parameter {
            "C1" => "c1",
            "C2" => "c2",
            "Izz" => "izz",
            _ => "k",
        }
    }
    /// True when the default interval contains `x`.
    pub fn covers(&self, x: f64) -> bool {
        self.interval.ci95[0] <= x && x <= self.interval.ci95[1]
    }
}

/// The default pipeline's estimates of every case of `folder`.
pub fn estimates(folder: &Folder) -> Result<Vec<Estimate>> {
    let o = super::all::StudyOptions::default();
    let (vf, cases) = folder.cases(&[], true)?;
    let mut out = Vec::new();
    for c in &cases {
        let cs = cornering::run(folder, &vf, c, o.cornering)?;
        let d = folder.load(&vf, Test::PseudoRandom, &c.case)?;
        let input = InputFile::of(&folder.test_path(Test::PseudoRandom, &c.case))?;
        let f = dynamics::frf_study(
            &c.case,
            cs.params(1.0),
            cs.chosen().covariance_c1_c2,
            &d,
            input,
            o.frf,
        )?;
        for (parameter, interval) in [
            ("C1", cs.chosen().c1),
            ("C2", cs.chosen().c2),
            ("Izz", f.izz_relaxed()),
            ("k", f.k()),
        ] {
            out.push(Estimate {
                case: c.case.clone(),
                parameter,
                interval,
            });
        }
    }
    Ok(out)
}

/// reference_vehicle.toml with perfect sensors: every `[sensors]` noise and offset zero.
pub fn noise_free(reference_toml: &str) -> Result<String> {
    let mut rf: toml::Table = toml::from_str(reference_toml)
        .map_err(|e| Error::input("reference_vehicle.toml", e.to_string(), "fix the file"))?;
    if let Some(toml::Value::Table(s)) = rf.get_mut("sensors") {
        for (_, v) in s.iter_mut() {
            *v = toml::Value::Float(0.0);
        }
    }
    toml::to_string(&rf).map_err(|e| Error::Internal(e.to_string()))
}
