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
    /// Threads: part 1 (the half car) and each case's handling chain are tasks shared out
    /// over this many threads. The results do not depend on it (tested byte for byte).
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
    /// 2s: how each handling record was corrected from `[sensors]`, or what was left
    /// uncorrected.
    pub mounting: super::mounting::CaseMounting,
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
    /// Which side of the J-turn the lane change's fit lies, linear and nonlinear.
    pub lane_gap_sides: super::verdict::LaneGapSides,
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
    /// Part 2 per case, in the order of vehicle.toml (empty when every case got its own
    /// page as it finished: a campaign).
    pub cases: Vec<CaseStudy>,
    /// Every case side by side, in the order of vehicle.toml.
    pub rows: Vec<super::summary::CaseRow>,
    /// True when each case's part 2 was handed to the case sink and dropped (a campaign).
    pub case_pages: bool,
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
        self.rows.iter().map(|c| c.case.clone()).collect()
    }
}

/// What is done with each case's full results on the thread that computed them, before
/// they are dropped (a campaign: write the case's page and fit file, keep only its row).
pub type CaseSink<'a> = &'a (dyn Fn(&CaseStudy) -> Result<()> + Sync);

/// Told the name and the duration of each finished stage (per case where a stage runs per
/// case), in task order; with jobs > 1 each is the stage's own duration on its thread.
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

/// One unit of work of the study: part 1, or the whole handling chain of one case.
enum Task {
    Part1,
    Case(usize),
}

/// What a task produced: part 1, a whole case, or (with a case sink) the case's row and
/// models only.
enum Done {
    Part1(Box<Part1>),
    Case(Box<CaseStudy>),
    Row(Box<(super::summary::CaseRow, CaseModels)>),
}

/// A task's result with the names and durations of its stages.
type Finished = (Result<Done>, Vec<(String, std::time::Duration)>);

/// Runs the whole study; `stage` is told the name and duration of each finished stage.
///
/// Part 1 and the handling chain of every case are independent tasks; with `jobs` > 1 they
/// run on that many scoped threads, each taking the next task in order. The results are
/// put back in task order and each task is a pure function of its inputs, so the study is
/// the same whatever the number of threads (a test checks the written files byte for byte).
/// Stage durations are each task's own, reported in task order.
pub fn run(folder: &Folder, o: &StudyOptions, stage: Stage) -> Result<Study> {
    run_streaming(folder, o, stage, None)
}

/// [`run`], handing each case to `sink` as soon as its chain is done (on its thread) and
/// keeping only its [`CaseRow`](super::summary::CaseRow) and models: memory stays that of
/// the cases in flight, whatever the number of cases.
pub fn run_streaming(
    folder: &Folder,
    o: &StudyOptions,
    stage: Stage,
    sink: Option<CaseSink>,
) -> Result<Study> {
    o.frf.check()?;
    let (vf, cases) = folder.cases(&o.cases, o.cases.is_empty())?;
    let bp = folder.brush()?;
    let mut tasks = vec![Task::Part1];
    tasks.extend((0..cases.len()).map(Task::Case));
    let run_task = |t: &Task| -> Finished {
        let mut stages = Vec::new();
        let mut lap = Lap::new();
        let r = match t {
            Task::Part1 => part1(folder, o).map(|p| {
                stages.push(("part 1: half car".to_string(), lap.lap()));
                Done::Part1(Box::new(p))
            }),
            Task::Case(i) => case_chain(folder, &vf, &cases[*i], o, &bp, &mut |n, d| {
                stages.push((n.to_string(), d))
            })
            .and_then(|c| match sink {
                None => Ok(Done::Case(Box::new(c))),
                Some(f) => {
                    // The chain timed its own stages; the sink's time starts here.
                    let mut sink_lap = Lap::new();
                    f(&c)?;
                    stages.push((
                        format!("{}: case page written", c.cornering.case),
                        sink_lap.lap(),
                    ));
                    Ok(Done::Row(Box::new((
                        super::summary::CaseRow::of(&c),
                        c.models.clone(),
                    ))))
                }
            }),
        };
        (r, stages)
    };
    let done: Vec<Finished> = crate::parallel::map_in_order(&tasks, o.jobs, run_task)
        .into_iter()
        .map(|r| {
            r.unwrap_or_else(|| {
                (
                    Err(crate::error::Error::Internal(
                        "a study task panicked".into(),
                    )),
                    Vec::new(),
                )
            })
        })
        .collect();
    let mut part1_done = None;
    let mut out = Vec::new();
    let mut rows = Vec::new();
    let mut models = Vec::new();
    for (r, stages) in done {
        for (n, d) in &stages {
            stage(n, *d);
        }
        match r? {
            Done::Part1(p) => part1_done = Some(*p),
            Done::Case(c) => {
                rows.push(super::summary::CaseRow::of(&c));
                models.push(c.models.clone());
                out.push(*c);
            }
            Done::Row(b) => {
                let (row, m) = *b;
                rows.push(row);
                models.push(m);
            }
        }
    }
    let part1 = part1_done.ok_or_else(|| crate::error::Error::Internal("no part 1".into()))?;
    let mut lap = Lap::new();
    let eigen = dynamics::eigen(&models, &o.eigen_speeds_kmh)?;
    stage("eigenvalues", lap.lap());
    let mut study = finish(folder, o, part1, out, eigen, &bp, stage)?;
    study.rows = rows;
    study.case_pages = sink.is_some();
    Ok(study)
}

/// Part 1: the half car on the exercise's tests and the measured road.
fn part1(folder: &Folder, o: &StudyOptions) -> Result<Part1> {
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
        modes: ride::half_car_modes(&hp)?,
        dampers: ride::dampers(&hp, &r, o.dampers)?,
    })
}

/// Part 2 of one case: the steady-state fit passes C1, C2 to the FRF fit, whose models drive
/// the manoeuvres, the axle characteristics, the nonlinear model and the time-domain fits.
fn case_chain(
    folder: &Folder,
    vf: &crate::io::config::VehicleFile,
    case: &crate::model::single_track::VehicleCase,
    o: &StudyOptions,
    bp: &crate::model::brush::BrushParams,
    stage: Stage,
) -> Result<CaseStudy> {
    let mut lap = Lap::new();
    let mounting = super::mounting::case(folder, vf, &case.case)?;
    let cs = corner::run(folder, vf, case, o.cornering)?;
    stage(&format!("{}: steady-state cornering", case.case), lap.lap());
    let fr = dynamics::after_cornering(folder, vf, &cs, o.frf)?;
    stage(
        &format!("{}: FRFs, yaw inertia, relaxation", case.case),
        lap.lap(),
    );
    let m = fr.models(o.cornering.ay_max);
    let j = manoeuvres::run(folder, vf, &m, Manoeuvre::Jturn, SpeedChoice::Default)?;
    let l = manoeuvres::run(folder, vf, &m, Manoeuvre::LaneChange, SpeedChoice::Default)?;
    let ax = axle_study::study(&cs, bp)?;
    let nl = ax.model(&fr, true);
    let (jn, ln) = (
        axle_study::nonlinear_run(&nl, &j),
        axle_study::nonlinear_run(&nl, &l),
    );
    let pr = folder.load(vf, Test::PseudoRandom, &m.case)?;
    let td = super::timedomain::study(
        &m.case,
        &m,
        &[
            super::timedomain::Record::of(&j),
            super::timedomain::Record::of(&l),
            super::timedomain::Record::pseudo_random(&pr),
        ],
    )?;
    stage(
        &format!(
            "{}: J-turn, lane change, axle characteristics, nonlinear model, time-domain fits",
            case.case
        ),
        lap.lap(),
    );
    let lane_gap = axle_study::gap(&jn, &ln);
    Ok(CaseStudy {
        mounting,
        timedomain: td,
        lane_gap_sides: super::verdict::LaneGapSides::of(
            lane_gap.linear_gap,
            lane_gap.remaining_gap,
        ),
        lane_gap,
        jturn_nonlinear: jn,
        lane_nonlinear: ln,
        axle: ax,
        comparison: manoeuvres::compare(&j, &l),
        cornering: cs,
        frf: fr,
        models: m,
        jturn: j,
        lane_change: l,
    })
}

fn finish(
    folder: &Folder,
    o: &StudyOptions,
    part1: Part1,
    out: Vec<CaseStudy>,
    eigen: EigenStudy,
    bp: &crate::model::brush::BrushParams,
    stage: Stage,
) -> Result<Study> {
    let mut lap = Lap::new();
    let tyre_s = tyre::study(bp, o.tyre)?;
    stage("brush tyre", lap.lap());
    let corner_refs: Vec<CorneringStudy> = out.iter().map(|c| c.cornering.clone()).collect();
    Ok(Study {
        vdyn_version: env!("CARGO_PKG_VERSION").into(),
        provenance: folder.provenance(),
        options: o.clone(),
        part1,
        case_changes: corner::changes(&corner_refs),
        cases: out,
        rows: Vec::new(),
        case_pages: false,
        eigen,
        tyre: tyre_s,
    })
}

/// Writes `[vehicle]`, `[cornering]`, `[yaw_inertia]`, `[relaxation]` and `[axle]` of
/// every case.
pub fn write_fits(folder: &Folder, s: &Study) -> Result<()> {
    for c in &s.cases {
        write_case_fits(folder, c)?;
    }
    Ok(())
}

/// [`write_fits`] of one case.
pub fn write_case_fits(folder: &Folder, c: &CaseStudy) -> Result<()> {
    let mut sections = c.cornering.sections();
    sections.extend(c.frf.sections(true));
    sections.push(c.frf.roll_section(c.frf.chosen));
    sections.push(c.axle.section());
    fitfile::update(
        &folder.fit_path(&c.cornering.case),
        &c.cornering.case,
        &[c.cornering.input.pair(), c.frf.input.pair()],
        sections,
    )?;
    Ok(())
}

/// From this many cases on, `vdyn report` gives each case's part 2 a page of its own,
/// written as soon as the case is done, and the study keeps only the case's row of the
/// side-by-side table: the report's memory then stays that of part 1 and the cases in
/// flight, whatever the number of cases (a test campaign), and index.html stays a page a
/// browser opens at once. Below it, one page holds everything.
pub const CASE_PAGES_FROM: usize = 5;

/// What the page of one case of a campaign is rendered from, handed over as soon as the
/// case is done.
pub struct CaseReport<'a> {
    /// The case's full results.
    pub case: &'a CaseStudy,
    /// The eigenvalues of this case alone (its 2i).
    pub eigen: EigenStudy,
    /// The data folder's declaration.
    pub provenance: &'a Provenance,
}

/// Renders and writes the page of one case of a campaign (called on the case's thread).
pub type CasePage<'a> = &'a (dyn Fn(&CaseReport) -> Result<()> + Sync);

/// The whole study of `vdyn report`: runs it on `folder` and writes the fit files of every
/// case. With [`CASE_PAGES_FROM`] cases or more it streams ([`run_streaming`]): each case's
/// fit file is written and its page handed to `page`, with its own eigenvalues, as soon as
/// the case is done, and the study keeps only the case's row.
pub fn report(folder: &Folder, o: &StudyOptions, stage: Stage, page: CasePage) -> Result<Study> {
    let (_, cases) = folder.cases(&o.cases, o.cases.is_empty())?;
    if cases.len() < CASE_PAGES_FROM {
        let study = run(folder, o, stage)?;
        write_fits(folder, &study)?;
        return Ok(study);
    }
    let provenance = folder.provenance();
    let sink = |c: &CaseStudy| -> Result<()> {
        write_case_fits(folder, c)?;
        let eigen = dynamics::eigen(std::slice::from_ref(&c.models), &o.eigen_speeds_kmh)?;
        page(&CaseReport {
            case: c,
            eigen,
            provenance: &provenance,
        })
    };
    run_streaming(folder, o, stage, Some(&sink))
}
