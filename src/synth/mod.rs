//! The virtual proving ground: a nonlinear reference vehicle and road that generate the
//! sample data in `data/`, with the truth the identification should recover.
//!
//! [`generate`] runs the whole test programme for every case of `vehicle.toml` with the
//! reference vehicle of `reference_vehicle.toml` and writes, per case,
//! `steady_state_circular_<case>.mat`, `pseudo_random_<case>.mat`, `Jturn_<case>.mat`,
//! `lane_change_<case>.mat`, and once `mroad.mat` and `truth.toml`. Everything is seeded:
//! the same seed gives the same bytes.

pub mod driver;
pub mod manoeuvres;
pub mod rng;
pub mod road;
pub mod sensors;
pub mod vehicle;

use crate::error::{Error, Result};
use crate::io::config::VehicleFile;
use crate::io::mat::{self, MatArray};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use vehicle::{ReferenceFile, Vehicle};

/// Road class of the bundled road and its Gd(n0) [m³] (the class B mean).
pub const ROAD_CLASS: char = 'B';
/// Gd(n0) of the bundled road [m³].
pub const ROAD_GD: f64 = 64e-6;
/// Road sample spacing [m].
pub const ROAD_DX: f64 = 0.05;
/// Road points (600 m).
pub const ROAD_POINTS: usize = 12000;
/// Target lateral acceleration of the J-turn [m/s²].
pub const JTURN_AY: f64 = 4.3;
/// RMS steering-wheel angle of the pseudo-random test [rad].
pub const RANDOM_RMS: f64 = 0.18;
/// Duration of the pseudo-random test [s].
pub const RANDOM_DURATION: f64 = 150.0;
/// Entry speed of the lane change [m/s] (80 km/h).
pub const LANE_CHANGE_ENTRY: f64 = crate::units::kmh_to_ms(80.0);
/// Default seed.
pub const DEFAULT_SEED: u64 = 2010;

/// Effective linear parameters of one case, as truth.toml records them.
#[derive(Clone, Debug, Serialize)]
pub struct CaseTruth {
    /// Mass [kg].
    pub m: f64,
    /// CG to front axle [m].
    pub a: f64,
    /// CG to rear axle [m].
    pub b: f64,
    /// Front axle cornering stiffness at static load [N/rad].
    pub c1: f64,
    /// Rear axle cornering stiffness at static load [N/rad].
    pub c2: f64,
    /// Yaw inertia [kg m²].
    pub izz: f64,
    /// Understeer gradient [rad/(m/s²)], front-wheel angle.
    pub understeer_gradient: f64,
    /// Understeer gradient [deg/g], front-wheel angle.
    pub understeer_gradient_deg_per_g: f64,
    /// Front relaxation length at static load [m].
    pub sigma1: f64,
    /// Rear relaxation length at static load [m].
    pub sigma2: f64,
    /// Axle lateral stiffness k = C1/σ1 = C2/σ2 [N/m].
    pub k: f64,
    /// CG height [m].
    pub h_cg: f64,
    /// The roll parameters in the single-track roll model's terms.
    pub roll: RollTruth,
    /// Sensor offsets added to the records.
    pub sensor_offsets: BTreeMap<String, f64>,
    /// How the case's test programme was driven.
    pub programme: Programme,
    /// The sensors the case's records were taken through.
    pub sensors: SensorTruth,
}

/// The sensors of one case's records (truth.toml's `[cases.<case>.sensors]`): the mounting
/// as reference_vehicle.toml gives it and, per case, the lever arms from the CG.
#[derive(Clone, Debug, Serialize)]
pub struct SensorTruth {
    /// "mounted" or "ideal" (every channel at the CG, road-parallel, unfiltered, on time).
    pub recording: String,
    /// IMU position from the front axle's centre at ground level [m] (x, y, z).
    pub imu_position_m: [f64; 3],
    /// IMU lever arm from this case's CG [m]: (x + a, y, z − h_cg).
    pub imu_lever_arm_m: [f64; 3],
    /// The IMU rolls with the body (else levelled).
    pub imu_body_fixed: bool,
    /// Slip-sensor position from the front axle's centre at ground level [m].
    pub slip_sensor_position_m: [f64; 3],
    /// Slip-sensor lever arm from this case's CG [m].
    pub slip_sensor_lever_arm_m: [f64; 3],
    /// Delay per channel [s] (positive = late); channels not listed: none.
    pub delay_s: BTreeMap<String, f64>,
    /// Butterworth low-pass per channel; channels not listed: none.
    pub filter: BTreeMap<String, sensors::FilterSpec>,
    /// Quantisation step of δ_s [rad] (0: none).
    pub quantisation_delta_s: f64,
    /// Noise standard deviation per channel.
    pub noise: BTreeMap<String, f64>,
}

fn sensor_truth(v: &Vehicle, s: &vehicle::Sensors, m: Option<&sensors::Mounting>) -> SensorTruth {
    let cg = [-v.a, 0.0, v.h_cg];
    let (imu, slip) = match m {
        Some(m) => (m.imu, m.slip),
        None => ([0.0; 3], [0.0; 3]),
    };
    // As the file gives them (the CG where omitted or ideal).
    let given = |p: Option<[f64; 3]>| match (m, p) {
        (Some(_), Some(p)) => p,
        _ => cg,
    };
    SensorTruth {
        recording: if m.is_some() { "mounted" } else { "ideal" }.into(),
        imu_position_m: given(s.imu_position_m),
        imu_lever_arm_m: imu,
        imu_body_fixed: m.is_some_and(|m| m.imu_body_fixed),
        slip_sensor_position_m: given(s.slip_sensor_position_m),
        slip_sensor_lever_arm_m: slip,
        delay_s: m.map(|m| m.delays.clone()).unwrap_or_default(),
        filter: m.map(|m| m.filters.clone()).unwrap_or_default(),
        quantisation_delta_s: m.map_or(0.0, |m| m.quantisation_delta_s),
        noise: [
            ("vx", s.noise_vx),
            ("ay", s.noise_ay),
            ("r", s.noise_r),
            ("delta_s", s.noise_delta_s),
            ("beta", s.noise_beta),
            ("roll", s.noise_roll),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect(),
    }
}

/// The proving ground's roll in the terms of [`crate::model::single_track_roll`]
/// (truth.toml's `[cases.<case>.roll]`).
///
/// The reference vehicle rolls as one body: I_xx,CG φ̈ = m a_y h' + m g h' φ − K_φ φ − D_φ φ̇
/// with a_y the CG's lateral acceleration and h' the CG above the roll axis. Written about
/// the roll axis (a_y,O = a_y + h' φ̈) this is the roll model's equation with m_s = m, h = h'
/// and I_xx = I_xx,CG + m h'². Two differences remain: its tyres see the CG's lateral
/// velocity, without the h φ̇/u of the roll model's slip angles, and it has no roll steer
/// or camber (e1 = e2 = 0), so its roll reaches a_y and r only through the load transfer's
/// second-order effect on the tyres: from δ_s → a_y and δ_s → r alone the roll is not
/// observable, only from a roll channel.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct RollTruth {
    /// Rolling mass m_s [kg] (the whole car).
    pub ms: f64,
    /// Roll arm h' = h_cg − roll-axis height under the CG [m].
    pub h: f64,
    /// Roll inertia about the roll axis, I_xx,CG + m_s h² [kg m²].
    pub ixx: f64,
    /// Roll inertia about the CG, as the proving ground integrates it [kg m²].
    pub ixx_cg: f64,
    /// Roll stiffness K_φ, front + rear [N m/rad].
    pub k_phi: f64,
    /// Roll damping D_φ [N m s/rad].
    pub d_phi: f64,
    /// Axle force per roll angle e1, e2 [N/rad].
    pub e1: f64,
    /// Rear.
    pub e2: f64,
    /// Roll gradient m_s h/(K_φ − m_s g h) [rad/(m/s²)].
    pub roll_gradient: f64,
}

/// How the test programme of one case was driven: where the car's limits made the proving
/// ground depart from its standard programme (truth.toml's `[cases.<case>.programme]`).
#[derive(Clone, Debug, Serialize)]
pub struct Programme {
    /// Highest steady-state target held on the left and on the right circle [m/s²].
    pub steady_state_held: [f64; 2],
    /// Steady-state runs kept.
    pub steady_state_runs: usize,
    /// Entry speed of the lane change kept [km/h].
    pub lane_change_entry: f64,
    /// Each departure from the standard programme, in words (empty: none).
    pub departures: Vec<String>,
}

/// What [`generate`] and [`campaign`] did: the files written and each case's programme.
#[derive(Clone, Debug)]
pub struct Generated {
    /// Every file written.
    pub files: Vec<PathBuf>,
    /// Per case, in the order of vehicle.toml: how its programme was driven.
    pub programmes: Vec<(String, Programme)>,
}

/// Fewest runs a steady-state session must keep for the data to support the cornering fit.
pub const STEADY_MIN_RUNS: usize = 3;

/// The road's truth.
#[derive(Clone, Debug, Serialize)]
pub struct RoadTruth {
    /// ISO 8608 class.
    pub class: String,
    /// Gd(n0 = 0.1 cycles/m) [m³].
    pub gd_n0: f64,
    /// Waviness w.
    pub waviness: f64,
    /// Sample spacing [m].
    pub spacing: f64,
    /// Length [m].
    pub length: f64,
    /// Spatial frequency where the tracks' amplitude coherence is 1/√2 [cycles/m].
    pub coherence_corner: f64,
}

/// truth.toml.
#[derive(Clone, Debug, Serialize)]
pub struct Truth {
    /// The declaration that the folder's measurements are synthetic (what the report's
    /// provenance line reads).
    pub synthetic: bool,
    /// What generated them.
    pub generator: String,
    /// Seed used.
    pub seed: u64,
    /// Per case, in the order of vehicle.toml.
    pub cases: indexmap::IndexMap<String, CaseTruth>,
    /// The road.
    pub road: RoadTruth,
}

/// The reference vehicle of every case of vehicle.toml. The first case listed is the base
/// car (reference_vehicle.toml's `*_unloaded` values); every other case adds a payload, the
/// difference of its axle masses to the base case's.
pub fn vehicles(data_dir: &Path) -> Result<Vec<Vehicle>> {
    let vpath = data_dir.join("vehicle.toml");
    let vf = VehicleFile::load(&vpath)?;
    let rpath = data_dir.join("reference_vehicle.toml");
    let rf = ReferenceFile::load(&rpath)?;
    let names = vf.case_names();
    let base = vf.case(&vpath, &names[0])?;
    let mut out = Vec::new();
    for c in &names {
        let case = vf.case(&vpath, c)?;
        if case.mass() < base.mass() - 1e-9 {
            return Err(Error::file(
                &vpath,
                format!(
                    "case '{c}' ({:.1} kg) is lighter than the first case '{}' ({:.1} kg): the proving ground adds payloads to the first case",
                    case.mass(),
                    base.case,
                    base.mass()
                ),
                "list the lightest case first",
            ));
        }
        rf.sensors.check_length(&rpath, case.wheelbase)?;
        out.push(Vehicle::new(&rf, &case, &base));
    }
    Ok(out)
}

fn truth_of(
    v: &Vehicle,
    s: &vehicle::Sensors,
    m: Option<&sensors::Mounting>,
    programme: Programme,
) -> CaseTruth {
    let p = v.linear_params();
    let (s1, s2) = v.relaxation_lengths();
    let eta = p.understeer_gradient();
    CaseTruth {
        m: p.m,
        a: p.a,
        b: p.b,
        c1: p.c1,
        c2: p.c2,
        izz: p.izz,
        understeer_gradient: eta,
        understeer_gradient_deg_per_g: eta.to_degrees() * vehicle::G,
        sigma1: s1,
        sigma2: s2,
        k: p.c1 / s1,
        h_cg: v.h_cg,
        roll: v.roll_truth(),
        sensor_offsets: [
            ("ay".to_string(), s.offset_ay),
            ("r".to_string(), s.offset_r),
            ("beta".to_string(), s.offset_beta),
            ("delta_s".to_string(), s.offset_delta_s),
            ("roll".to_string(), s.offset_roll),
        ]
        .into_iter()
        .collect(),
        programme,
        sensors: sensor_truth(v, s, m),
    }
}

/// Steering-wheel level of the J-turn from the linear truth at 100 km/h.
pub fn jturn_level(v: &Vehicle) -> f64 {
    let p = v.linear_params();
    let u = crate::units::kmh_to_ms(100.0);
    p.steer_ss(u * u / JTURN_AY, JTURN_AY)
}

/// One case's records (file name, arrays) and how its programme was driven.
type CaseRecords = (Vec<(String, Vec<MatArray>)>, Programme);

/// Runs one case's test programme as the proving ground's drivers do ([`manoeuvres`]): the
/// steady-state sessions up to the car's limit, the lane change at the highest entry speed
/// from [`LANE_CHANGE_ENTRY`] down that passes. A car that keeps too few steady-state runs
/// or loses control in a test gives an error naming the case and the test.
fn case_records(
    v: &Vehicle,
    rf: &ReferenceFile,
    rpath: &Path,
    base: u64,
    mounting: Option<&sensors::Mounting>,
) -> Result<CaseRecords> {
    let refuse =
        |what: String, todo: &str| Error::file(rpath, format!("case '{}': {what}", v.case), todo);
    let ss = manoeuvres::steady_state(v, manoeuvres::SUBSTEPS);
    let mut departures = Vec::new();
    let mut held = [
        *manoeuvres::STEADY_LEFT.last().unwrap(),
        *manoeuvres::STEADY_RIGHT.last().unwrap(),
    ];
    for lim in &ss.limits {
        let side = if lim.direction > 0.0 { "left" } else { "right" };
        departures.push(format!(
            "the {side} steady-state session ends at {} m/s²; the run at {} m/s² was not kept because {}",
            lim.held, lim.target, lim.why
        ));
        held[usize::from(lim.direction < 0.0)] = lim.held;
    }
    let runs = ss.trace.run.iter().fold(0.0f64, |m, r| m.max(*r)) as usize;
    let per_session = [
        manoeuvres::STEADY_LEFT
            .iter()
            .filter(|t| **t <= held[0])
            .count(),
        manoeuvres::STEADY_RIGHT
            .iter()
            .filter(|t| **t <= held[1])
            .count(),
    ];
    if per_session.iter().any(|n| *n < STEADY_MIN_RUNS) {
        return Err(refuse(
            format!(
                "the car holds the {} m circle only up to {} m/s² left and {} m/s² right, fewer than the {} runs per direction the cornering fit needs; {}",
                manoeuvres::CIRCLE_RADIUS,
                held[0],
                held[1],
                STEADY_MIN_RUNS,
                departures.join("; ")
            ),
            "give the tyres more grip (mu0 in [tyre]) or check the vehicle's parameters",
        ));
    }
    let mut r1 = rng::Rng::new(base + 1);
    let ss = ss.trace.measured(&rf.sensors, mounting, &mut r1, true);
    let mut r2 = rng::Rng::new(base + 2);
    let pr = manoeuvres::pseudo_random(
        v,
        &mut r2,
        RANDOM_DURATION,
        RANDOM_RMS,
        manoeuvres::SUBSTEPS,
    );
    if let Some(why) = manoeuvres::lost_control(&pr) {
        return Err(refuse(
            format!("in the pseudo-random steering test at 100 km/h {why}"),
            "check the vehicle's parameters: the test steers 0.18 rad RMS, which a car that is stable at 100 km/h takes",
        ));
    }
    let pr = pr.measured(&rf.sensors, mounting, &mut r2, false);
    let mut r3 = rng::Rng::new(base + 3);
    let jt = manoeuvres::jturn(v, jturn_level(v), manoeuvres::SUBSTEPS);
    if let Some(why) = manoeuvres::lost_control(&jt) {
        return Err(refuse(
            format!("in the J-turn to {JTURN_AY} m/s² at 100 km/h {why}"),
            "give the tyres more grip (mu0 in [tyre]) or check the vehicle's parameters",
        ));
    }
    let jt = jt.measured(&rf.sensors, mounting, &mut r3, false);
    let lc = manoeuvres::lane_change_as_driven(v, LANE_CHANGE_ENTRY, manoeuvres::SUBSTEPS)
        .map_err(|failed| {
            let tries: Vec<String> = failed
                .iter()
                .map(|(u, w)| format!("at {:.0} km/h {w}", crate::units::ms_to_kmh(*u)))
                .collect();
            refuse(
                format!("no lane change passes: {}", tries.join("; ")),
                "check the vehicle's parameters (the driver needs a car that is stable in the lane change at 50 km/h)",
            )
        })?;
    if !lc.failed.is_empty() {
        let tries: Vec<String> = lc
            .failed
            .iter()
            .map(|(u, w)| format!("at {:.0} km/h {w}", crate::units::ms_to_kmh(*u)))
            .collect();
        departures.push(format!(
            "the lane change is entered at {:.0} km/h: {}",
            crate::units::ms_to_kmh(lc.entry),
            tries.join("; ")
        ));
    }
    let mut r4 = rng::Rng::new(base + 4);
    let lane = lc.trace.measured(&rf.sensors, mounting, &mut r4, false);
    let programme = Programme {
        steady_state_held: held,
        steady_state_runs: runs,
        lane_change_entry: crate::units::ms_to_kmh(lc.entry),
        departures,
    };
    Ok((
        vec![
            (format!("steady_state_circular_{}.mat", v.case), ss),
            (format!("pseudo_random_{}.mat", v.case), pr),
            (format!("Jturn_{}.mat", v.case), jt),
            (format!("lane_change_{}.mat", v.case), lane),
        ],
        programme,
    ))
}

/// Runs the whole programme; writes the files into `out`. Configuration comes from
/// `data_dir`, the records are taken through the sensors of its reference_vehicle.toml.
/// Returns the paths written and how each case's programme was driven. Nothing is written
/// when a case's programme fails.
pub fn generate(data_dir: &Path, out: &Path, seed: u64) -> Result<Generated> {
    generate_with(data_dir, out, seed, false)
}

/// [`generate`], through ideal sensors when `ideal` is set (the mounting of `[sensors]`
/// ignored; its noise and offsets kept): every channel at the CG, road-parallel, unfiltered
/// and on time, as vdyn's sample data were recorded before the sensors were mounted.
pub fn generate_with(data_dir: &Path, out: &Path, seed: u64, ideal: bool) -> Result<Generated> {
    let rpath = data_dir.join("reference_vehicle.toml");
    let rf = ReferenceFile::load(&rpath)?;
    let vs = vehicles(data_dir)?;
    let mut written = Vec::new();
    let mut cases = indexmap::IndexMap::new();
    let mut programmes = Vec::new();
    // A case's random streams follow from its rank among the case names sorted, so that
    // reordering vehicle.toml does not change any record.
    let mut sorted: Vec<&str> = vs.iter().map(|v| v.case.as_str()).collect();
    sorted.sort_unstable();
    // Every case's records are independent (their own random streams), so the cases are
    // simulated on the machine's cores, each thread taking the next case; the files are
    // written in case order, identical to a serial run. The cases go in batches of one per
    // core, each batch written before the next is simulated, so that the memory of a
    // campaign of hundreds of cases stays that of one batch.
    let records = |v: &Vehicle| -> Result<CaseRecords> {
        let ci = sorted.iter().position(|c| *c == v.case).unwrap_or(0);
        let base = seed
            .wrapping_mul(1_000_003)
            .wrapping_add(100 * ci as u64 + 1);
        let m = rf.sensors.mounting(v.a, v.h_cg, ideal);
        case_records(v, &rf, &rpath, base, m.as_ref())
    };
    let jobs = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    for batch in vs.chunks(jobs) {
        let mut slots = Vec::new();
        for (v, slot) in batch
            .iter()
            .zip(crate::parallel::map_in_order(batch, jobs, records))
        {
            slots.push(slot.ok_or_else(|| {
                Error::Internal(format!("case {}: simulation panicked", v.case))
            })??);
        }
        for (v, (files, programme)) in batch.iter().zip(slots) {
            let desc = format!("vdyn synth, synthetic data, case {}, seed {seed}", v.case);
            for (name, arrays) in files {
                let p = out.join(name);
                mat::write(&p, &arrays, &desc)?;
                written.push(p);
            }
            programmes.push((v.case.clone(), programme.clone()));
            let m = rf.sensors.mounting(v.a, v.h_cg, ideal);
            cases.insert(
                v.case.clone(),
                truth_of(v, &rf.sensors, m.as_ref(), programme),
            );
        }
    }
    let mut rr = rng::Rng::new(seed.wrapping_mul(1_000_003).wrapping_add(7));
    let (zl, zr) = road::generate(ROAD_GD, 2.0, ROAD_POINTS, ROAD_DX, &mut rr);
    let x: Vec<f64> = (0..ROAD_POINTS).map(|i| i as f64 * ROAD_DX).collect();
    let p = out.join("mroad.mat");
    mat::write(
        &p,
        &[MatArray::from_columns("mroad", &[&x, &zl, &zr])],
        &format!("vdyn synth, synthetic ISO 8608 class {ROAD_CLASS} road, seed {seed}"),
    )?;
    written.push(p);
    let truth = Truth {
        synthetic: true,
        generator: "vdyn synth (virtual proving ground)".into(),
        seed,
        cases,
        road: RoadTruth {
            class: ROAD_CLASS.to_string(),
            gd_n0: ROAD_GD,
            waviness: 2.0,
            spacing: ROAD_DX,
            length: ROAD_POINTS as f64 * ROAD_DX,
            coherence_corner: road::COHERENCE_CORNER,
        },
    };
    let text = format!(
        "# Truth of vdyn's synthetic sample data (written by `vdyn synth`; do not edit).\n\
         # Per case: the effective linear single-track parameters of the reference vehicle\n\
         # (C1, C2 from its tyre model at the static axle loads), relaxation lengths at static\n\
         # load and the axle lateral stiffness k = C1/sigma1, and the sensor offsets in the\n\
         # records. SI units; understeer gradient in rad/(m/s^2) at the front wheel.\n{}",
        toml::to_string(&truth).map_err(|e| Error::Internal(format!("truth.toml: {e}")))?
    );
    let p = out.join("truth.toml");
    crate::io::atomic::write_str(&p, &text)?;
    written.push(p);
    Ok(Generated {
        files: written,
        programmes,
    })
}

/// Largest number of cases `vdyn synth --campaign` generates.
pub const CAMPAIGN_MAX: usize = 500;

/// Payload of the heaviest campaign case [kg].
pub const CAMPAIGN_PAYLOAD_MAX: f64 = 450.0;

/// The campaign's tyre sets: factors on the reference tyres' front and rear cornering
/// stiffness: the reference set; a softer front, as a worn or lower-pressure front set; a
/// stiffer rear, as higher rear pressures for a loaded car; a softer rear (8%), which with
/// the heaviest rear payloads takes the car to where the lane change must be entered more
/// slowly (the proving ground's driver lowers the speed, [`manoeuvres::lane_change_as_driven`]).
pub const CAMPAIGN_TYRE_SETS: [(&str, f64, f64); 4] = [
    ("reference", 1.0, 1.0),
    ("soft front", 0.88, 1.0),
    ("stiff rear", 1.0, 1.08),
    ("soft rear", 1.0, 0.92),
];

/// A test campaign of `n` load and tyre variants of the reference vehicle of `data_dir`,
/// written as one complete data folder `out`: vehicle.toml with cases `c01` … (case 1 is
/// the first case of the data folder's vehicle.toml with the reference tyres; case i
/// carries a payload rising evenly to [`CAMPAIGN_PAYLOAD_MAX`], placed alternately at the
/// middle, the rear and the front of the wheelbase, on the tyre sets of
/// [`CAMPAIGN_TYRE_SETS`] in turn), the reference vehicle with the tyre set of every case,
/// halfcar.toml and brush.toml copied, then every measurement file and truth.toml as
/// [`generate`] writes them.
pub fn campaign(
    data_dir: &Path,
    out: &Path,
    n: usize,
    seed: u64,
    ideal: bool,
) -> Result<Generated> {
    if n == 0 || n > CAMPAIGN_MAX {
        return Err(Error::input(
            "--campaign",
            format!("{n} cases"),
            format!("give 1 to {CAMPAIGN_MAX} cases"),
        ));
    }
    let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    };
    if same(data_dir, out) {
        return Err(Error::input(
            "--out",
            "the campaign would overwrite the data folder's vehicle.toml",
            "give another folder with --out",
        ));
    }
    let vpath = data_dir.join("vehicle.toml");
    let vf = VehicleFile::load(&vpath)?;
    let names = vf.case_names();
    let base = vf.case(&vpath, &names[0])?;
    let rpath = data_dir.join("reference_vehicle.toml");
    let reference = crate::io::config::read_text(&rpath)?;
    let rf = ReferenceFile::load(&rpath)?;
    std::fs::create_dir_all(out)
        .map_err(|e| Error::file(out, e.to_string(), "check the --out folder"))?;
    let l = base.wheelbase;
    let mut vt = format!(
        "# A test campaign of {n} load and tyre variants of the reference vehicle of {} (vdyn synth\n\
         # --campaign {n}, seed {seed}): synthetic data, not measured. Axle masses per case [kg].\n\n\
         [vehicle]\nwheelbase = {l:?}\nsteering_ratio = {:?}\n",
        data_dir.display(),
        base.steering_ratio
    );
    let mut variants = String::from(
        "\n# Tyre sets of the campaign's cases (vdyn synth --campaign): factors on [tyre]\n# front_scale and rear_scale.\n",
    );
    for i in 0..n {
        let name = format!("c{:0w$}", i + 1, w = if n < 100 { 2 } else { 3 });
        let payload = if n > 1 {
            CAMPAIGN_PAYLOAD_MAX * i as f64 / (n - 1) as f64
        } else {
            0.0
        };
        // Payload position behind the front axle: middle, rear, front of the wheelbase.
        let x = [0.5, 0.85, 0.2][i % 3] * l;
        let rear = payload * x / l;
        let set = CAMPAIGN_TYRE_SETS[if i == 0 {
            0
        } else {
            (i / 3) % CAMPAIGN_TYRE_SETS.len()
        }];
        let case = crate::model::single_track::VehicleCase {
            case: name.clone(),
            front_axle_mass: round_to(base.front_axle_mass + (payload - rear), 0.1),
            rear_axle_mass: round_to(base.rear_axle_mass + rear, 0.1),
            ..base.clone()
        };
        vt.push_str(&format!(
            "\n[cases.{name}]          # payload {payload:.0} kg at {x:.2} m behind the front axle, {} tyres\nfront_axle_mass = {:.1}\nrear_axle_mass = {:.1}\n{}",
            set.0,
            case.front_axle_mass,
            case.rear_axle_mass,
            measured_on_scales(&vf, &Vehicle::new(&rf, &case, &base))
        ));
        variants.push_str(&format!(
            "\n[variants.{name}]   # {}\nfront = {}\nrear = {}\n",
            set.0, set.1, set.2
        ));
    }
    vt.push_str(&instrument_tables(&vf)?);
    let mut written = Vec::new();
    let w = |name: &str, text: &str, written: &mut Vec<PathBuf>| -> Result<()> {
        let p = out.join(name);
        crate::io::atomic::write_str(&p, text)?;
        written.push(p);
        Ok(())
    };
    w("vehicle.toml", &vt, &mut written)?;
    w(
        "reference_vehicle.toml",
        &format!("{}\n{variants}", reference.trim_end()),
        &mut written,
    )?;
    for f in ["halfcar.toml", "brush.toml"] {
        let text = crate::io::config::read_text(&data_dir.join(f))?;
        w(f, &text, &mut written)?;
    }
    let mut g = generate_with(out, out, seed, ideal)?;
    written.append(&mut g.files);
    g.files = written;
    Ok(g)
}

/// `x` rounded to a multiple of `step`.
fn round_to(x: f64, step: f64) -> f64 {
    (x / step).round() * step
}

/// A campaign case's lines that the test engineer measures per load, when the data folder's
/// vehicle.toml asks for them: the CG height from tilting the car on the scales (with a
/// `[geometry]` table, to the millimetre) and the roll arm and roll inertia of the roll model
/// (with a `[roll]` table; to the millimetre and 1 kg m²), from the proving ground's car
/// with that payload, as the data folder's own loaded case gives them.
fn measured_on_scales(vf: &VehicleFile, v: &Vehicle) -> String {
    let mut s = String::new();
    if vf.geometry.is_some() {
        s.push_str(&format!(
            "geometry = {{ cg_height = {:.3} }}   # CG height [m], from tilting the car on the scales\n",
            v.h_cg
        ));
    }
    if vf.roll.is_some() {
        let r = v.roll_truth();
        s.push_str(&format!(
            "roll = {{ h = {:.3}, ixx = {:.0}.0 }}  # roll arm [m] and roll inertia [kg m^2] with the payload\n",
            r.h, r.ixx
        ));
    }
    s
}

/// The data folder's `[geometry]`, `[roll]` and `[sensors]` tables for the campaign's
/// vehicle.toml: the campaign drives the same car with the same instruments, so its records
/// (taken through the mounted sensors of reference_vehicle.toml) need the same corrections,
/// two-track geometry and roll quantities. `[channels]` is not copied: vdyn synth writes the
/// data contract's own names.
fn instrument_tables(vf: &VehicleFile) -> Result<String> {
    #[derive(Serialize)]
    struct Tables<'a> {
        #[serde(skip_serializing_if = "Option::is_none")]
        geometry: Option<&'a crate::io::geometry::GeometryTable>,
        #[serde(skip_serializing_if = "Option::is_none")]
        roll: Option<&'a crate::io::config::RollTable>,
        #[serde(skip_serializing_if = "Option::is_none")]
        sensors: Option<&'a crate::io::sensors::SensorsTable>,
    }
    let t = Tables {
        geometry: vf.geometry.as_ref(),
        roll: vf.roll.as_ref(),
        sensors: vf.sensors.as_ref(),
    };
    let text =
        toml::to_string(&t).map_err(|e| Error::Internal(format!("campaign vehicle.toml: {e}")))?;
    Ok(if text.trim().is_empty() {
        String::new()
    } else {
        format!(
            "\n# The data folder's two-track geometry, roll quantities and sensor mounting (the same car\n# and instruments).\n{text}"
        )
    })
}
