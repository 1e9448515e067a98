//! The whole study on a data folder, for `vdyn report`: part 1 (ride), part 2 for every
//! case of vehicle.toml in its order (2a-2k), part 3 (brush tyre). The handling chain of a
//! case passes its results on directly (C1, C2 into the FRF fit, the fitted models into the
//! manoeuvres); [`write_fits`] then writes the same sections the `vdyn fit` commands write.

use super::axle::{self as axle_study, AxleStudy, NonlinearRun};
use super::cornering::{self as corner, CaseChange, CorneringStudy};
use super::dynamics::{self, CaseModels, EigenStudy, FrfOptions, FrfStudy};
use super::manoeuvres::{self, Comparison, Manoeuvre, ManoeuvreStudy, SpeedChoice};
use super::ride::{
    self, DamperOptions, DamperStudy, FlatStudy, RideOptions, RideStudy, RoadPsdStudy,
    StaticsStudy, StepOptions, StepStudy,
};
use super::tyre::{self, TyreOptions, TyreStudy};
use super::{Folder, Provenance, Test};
use crate::error::Result;
use crate::ident::cornering::Options as CorneringOptions;
use crate::io::{fitfile, road};
use crate::model::halfcar::modes::HalfCarMode;
use serde::Serialize;

/// Options of the whole study (the defaults are the exercise's).
#[derive(Clone, Debug, Serialize)]
pub struct StudyOptions {
    /// Cases to run (empty: every case of vehicle.toml).
    pub cases: Vec<String>,
    /// Flat-road duration [s].
    pub flat_duration: f64,
    /// The step test.
    pub step: StepOptions,
    /// The ride over the measured road.
    pub ride: RideOptions,
    /// The damper optimisation.
    pub dampers: DamperOptions,
    /// The steady-state fit.
    pub cornering: CorneringOptions,
    /// The FRF estimate and fit.
    pub frf: FrfOptions,
    /// Speeds of the eigenvalue table [km/h].
    pub eigen_speeds_kmh: Vec<f64>,
    /// Part 3.
    pub tyre: TyreOptions,
    /// Threads: with more than one, part 1 (the half car) runs beside part 2. The results
    /// do not depend on it (tested byte for byte).
    #[serde(skip)]
    pub jobs: usize,
}

impl Default for StudyOptions {
    fn default() -> Self {
        StudyOptions {
            cases: Vec::new(),
            flat_duration: 10.0,
            step: StepOptions::default(),
            ride: RideOptions::default(),
            dampers: DamperOptions::default(),
            cornering: CorneringOptions::default(),
            frf: FrfOptions::default(),
            eigen_speeds_kmh: vec![50.0, 100.0, 150.0],
            tyre: TyreOptions::default(),
            jobs: 1,
        }
    }
}

/// Part 1.
#[derive(Clone, Debug, Serialize)]
pub struct Part1 {
    /// 1a.
    pub statics: StaticsStudy,
    /// 1d without preload.
    pub flat_free: FlatStudy,
    /// 1d with preload.
    pub flat_preload: FlatStudy,
    /// 1e.
    pub step: StepStudy,
    /// 1f.
    pub road: RoadPsdStudy,
    /// 1g-1h.
    pub ride: RideStudy,
    /// Modes.
    pub modes: Vec<HalfCarMode>,
    /// Beyond the exercise.
    pub dampers: DamperStudy,
}

/// Part 2 of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CaseStudy {
    /// 2a-2e.
    pub cornering: CorneringStudy,
    /// 2f-2h.
    pub frf: FrfStudy,
    /// The fitted models.
    pub models: CaseModels,
    /// 2j.
    pub jturn: ManoeuvreStudy,
    /// 2k.
    pub lane_change: ManoeuvreStudy,
    /// 2k: J-turn against lane change.
    pub comparison: Comparison,
    /// Beyond the exercise: axle characteristics and small-signal stiffnesses.
    pub axle: AxleStudy,
    /// The nonlinear model on the J-turn.
    pub jturn_nonlinear: NonlinearRun,
    /// The nonlinear model on the lane change.
    pub lane_nonlinear: NonlinearRun,
    /// What explains the lane change's poorer fit.
    pub lane_gap: axle_study::GapExplanation,
    /// Time-domain grey-box fits and their cross-validation.
    pub timedomain: super::timedomain::TimeDomainStudy,
}

/// The whole study.
#[derive(Clone, Debug, Serialize)]
pub struct Study {
    /// The vdyn version.
    pub vdyn_version: String,
    /// Where the data came from.
    pub provenance: Provenance,
    /// The options.
    pub options: StudyOptions,
    /// Part 1.
    pub part1: Part1,
    /// Part 2 per case, in the order of vehicle.toml.
    pub cases: Vec<CaseStudy>,
    /// 2d: every case against the first.
    pub case_changes: Vec<CaseChange>,
    /// 2i.
    pub eigen: EigenStudy,
    /// Part 3.
    pub tyre: TyreStudy,
}

impl Study {
    /// Case names in order.
    pub fn case_names(&self) -> Vec<String> {
        self.cases
            .iter()
            .map(|c| c.cornering.case.clone())
            .collect()
    }
}

/// Told the name and the duration of each finished stage (per case where a stage runs per
/// case); with jobs > 1 the stages of part 2 are reported after part 1's, each with its own
/// duration on its own thread.
pub type Stage<'a> = &'a mut dyn FnMut(&str, std::time::Duration);

/// Times the stages of one thread.
struct Lap(std::time::Instant);

impl Lap {
    fn new() -> Self {
        Lap(std::time::Instant::now())
    }
    /// The time since the last lap.
    fn lap(&mut self) -> std::time::Duration {
        let now = std::time::Instant::now();
        let d = now - self.0;
        self.0 = now;
        d
    }
}

/// Runs the whole study; `stage` is told the name and duration of each finished stage.
pub fn run(folder: &Folder, o: &StudyOptions, stage: Stage) -> Result<Study> {
    o.frf.check()?;
    let (vf, cases) = folder.cases(&o.cases, o.cases.is_empty())?;
    // Part 1 (independent of part 2: on its own thread when jobs > 1).
    let part1_of = || -> Result<Part1> {
        let hp = folder.halfcar()?;
        let road_path = folder.road_path();
        let road_name = road_path.display().to_string();
        let r = road::load(&road_path)?;
        Ok(Part1 {
            statics: ride::statics(&hp),
            flat_free: ride::flat(&hp, false, o.flat_duration)?,
            flat_preload: ride::flat(&hp, true, o.flat_duration)?,
            step: ride::step(&hp, o.step)?,
            road: ride::road_psd(&r, &road_name)?,
            ride: ride::ride(&hp, &r, &road_name, o.ride)?,
            modes: ride::half_car_modes(&hp),
            dampers: ride::dampers(&hp, &r, o.dampers)?,
        })
    };
    if o.jobs > 1 {
        let mut stages2: Vec<(String, std::time::Duration)> = Vec::new();
        let (p1, p2) = std::thread::scope(|sc| {
            let h = sc.spawn(|| {
                let mut lap = Lap::new();
                part1_of().map(|p| (p, lap.lap()))
            });
            let p2 = part2(folder, &vf, &cases, o, &mut |n, d| {
                stages2.push((n.to_string(), d))
            });
            let p1 = h
                .join()
                .unwrap_or_else(|_| Err(crate::error::Error::Internal("part 1 panicked".into())));
            (p1, p2)
        });
        let (part1, d1) = p1?;
        stage("part 1: half car (own thread, beside part 2)", d1);
        for (n, d) in &stages2 {
            stage(n, *d);
        }
        let (cases, eigen) = p2?;
        return finish(folder, o, part1, cases, eigen, stage);
    }
    let mut lap = Lap::new();
    let part1 = part1_of()?;
    stage("part 1: half car", lap.lap());
    let (cases, eigen) = part2(folder, &vf, &cases, o, stage)?;
    finish(folder, o, part1, cases, eigen, stage)
}

/// Part 2 of every case and the eigenvalues.
fn part2(
    folder: &Folder,
    vf: &crate::io::config::VehicleFile,
    cases: &[crate::model::single_track::VehicleCase],
    o: &StudyOptions,
    stage: Stage,
) -> Result<(Vec<CaseStudy>, EigenStudy)> {
    let vf = vf.clone();
    let mut lap = Lap::new();
    // Part 2, timed per case.
    let mut corners = Vec::new();
    for c in cases {
        corners.push(corner::run(folder, &vf, c, o.cornering)?);
        stage(&format!("{}: steady-state cornering", c.case), lap.lap());
    }
    let mut frfs = Vec::new();
    for cs in &corners {
        frfs.push(dynamics::after_cornering(folder, &vf, cs, o.frf)?);
        stage(
            &format!("{}: FRFs, yaw inertia, relaxation", cs.case),
            lap.lap(),
        );
    }
    let models: Vec<CaseModels> = frfs.iter().map(|f| f.models(o.cornering.ay_max)).collect();
    let eigen = dynamics::eigen(&models, &o.eigen_speeds_kmh)?;
    stage("eigenvalues", lap.lap());
    let bp = folder.brush()?;
    let mut out = Vec::new();
    for ((cs, fr), m) in corners.into_iter().zip(frfs).zip(models) {
        let j = manoeuvres::run(folder, &vf, &m, Manoeuvre::Jturn, SpeedChoice::Default)?;
        let l = manoeuvres::run(folder, &vf, &m, Manoeuvre::LaneChange, SpeedChoice::Default)?;
        let ax = axle_study::study(&cs, &bp)?;
        let nl = ax.model(&fr, true);
        let (jn, ln) = (
            axle_study::nonlinear_run(&nl, &j),
            axle_study::nonlinear_run(&nl, &l),
        );
        let pr = folder.load(&vf, Test::PseudoRandom, &m.case)?;
        let td = super::timedomain::study(
            &m.case,
            &m,
            &[
                super::timedomain::Record::of(&j),
                super::timedomain::Record::of(&l),
                super::timedomain::Record::pseudo_random(&pr),
            ],
        )?;
        out.push(CaseStudy {
            timedomain: td,
            lane_gap: axle_study::gap(&jn, &ln),
            jturn_nonlinear: jn,
            lane_nonlinear: ln,
            axle: ax,
            comparison: manoeuvres::compare(&j, &l),
            cornering: cs,
            frf: fr,
            models: m,
            jturn: j,
            lane_change: l,
        });
        stage(
            &format!(
                "{}: J-turn, lane change, axle characteristics, nonlinear model, time-domain fits",
                out.last()
                    .map_or("", |c: &CaseStudy| c.cornering.case.as_str())
            ),
            lap.lap(),
        );
    }
    Ok((out, eigen))
}

fn finish(
    folder: &Folder,
    o: &StudyOptions,
    part1: Part1,
    out: Vec<CaseStudy>,
    eigen: EigenStudy,
    stage: Stage,
) -> Result<Study> {
    let mut lap = Lap::new();
    let bp = folder.brush()?;
    let tyre_s = tyre::study(&bp, o.tyre)?;
    stage("brush tyre", lap.lap());
    let corner_refs: Vec<CorneringStudy> = out.iter().map(|c| c.cornering.clone()).collect();
    Ok(Study {
        vdyn_version: env!("CARGO_PKG_VERSION").into(),
        provenance: folder.provenance(),
        options: o.clone(),
        part1,
        case_changes: corner::changes(&corner_refs),
        cases: out,
        eigen,
        tyre: tyre_s,
    })
}

/// Writes `[vehicle]`, `[cornering]`, `[yaw_inertia]` and `[relaxation]` of every case.
pub fn write_fits(folder: &Folder, s: &Study) -> Result<()> {
    for c in &s.cases {
        let mut sections = c.cornering.sections();
        sections.extend(c.frf.sections(true));
        sections.push(c.axle.section());
        fitfile::update(
            &folder.fit_path(&c.cornering.case),
            &c.cornering.case,
            &[c.cornering.input.pair(), c.frf.input.pair()],
            sections,
        )?;
    }
    Ok(())
}
