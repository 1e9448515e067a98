//! The values of a fit file checked before any model uses them: each against its plausible
//! range ([`crate::plausible`]) and against the others it must agree with.
//!
//! Consistency (every relation holds to rounding in a file vdyn wrote, so the tolerance is
//! [`REL_TOL`] = 1e-6 relative, a millimetre on 1 km; a hand edit of one value breaks it):
//! - `[vehicle]`: m = m_front + m_rear, a = l·m_rear/m, b = l·m_front/m, hence a + b = l;
//! - `[relaxation]`: σ_i = C_i/k is not stored (schema 5), so it cannot disagree with k;
//! - `[meta] case` is the case the command asked for ([`check_case`]).

use crate::error::Result;
use crate::io::fitfile::{AxleCurveSection, FitFile};
use crate::model::single_track::VehicleCase;
use crate::plausible::{self, Range};
use std::path::Path;

/// Relative tolerance of the consistency relations.
pub const REL_TOL: f64 = 1e-6;

/// What to do about an implausible or inconsistent fit file.
pub const TODO: &str =
    "re-run the `vdyn fit` command that writes it instead of editing the file (SI units: kg, m, N/rad)";

/// The C1, C2 a dynamic fit held (`[<table>.stiffness]`): in range, and equal to the values
/// they were copied from (`[axle]`'s small-signal or `[cornering]`'s secant), so that an edit
/// of one copy cannot give the simulations a car the fits never saw.
fn held(
    f: &FitFile,
    h: &crate::ident::frf_uncertainty::HeldStiffness,
    table: &str,
    ck: &dyn Fn(&Range, &str, f64) -> Result<()>,
    agree: &dyn Fn(&str, f64, f64) -> Result<()>,
) -> Result<()> {
    use crate::ident::frf_uncertainty::CSource;
    let cs = &plausible::CORNERING_STIFFNESS;
    ck(
        cs,
        &format!("{table}.stiffness.c1_n_per_rad.value"),
        h.c1.value,
    )?;
    ck(
        cs,
        &format!("{table}.stiffness.c2_n_per_rad.value"),
        h.c2.value,
    )?;
    let source = match h.source {
        CSource::SmallSignal => f.axle.as_ref().map(|a| {
            (
                "axle.small_signal_",
                a.small_signal_c1.value,
                a.small_signal_c2.value,
            )
        }),
        CSource::Secant => f
            .cornering
            .as_ref()
            .map(|c| ("cornering.", c.c1.value, c.c2.value)),
    };
    if let Some((from, c1, c2)) = source {
        agree(
            &format!("{table}.stiffness.c1_n_per_rad = {from}c1_n_per_rad"),
            h.c1.value,
            c1,
        )?;
        agree(
            &format!("{table}.stiffness.c2_n_per_rad = {from}c2_n_per_rad"),
            h.c2.value,
            c2,
        )?;
    }
    Ok(())
}

/// Checks every value a model takes from the fit file `path`.
pub fn check(f: &FitFile, path: &Path) -> Result<()> {
    let src = path.display().to_string();
    let ck = |r: &Range, key: &str, v: f64| r.check_or(&src, key, v, TODO);
    let agree =
        |what: &str, x: f64, y: f64| plausible::agree(&src, what, x, y, REL_TOL * y.abs(), TODO);
    if let Some(v) = &f.vehicle {
        ck(&plausible::VEHICLE_MASS, "vehicle.mass_kg", v.mass)?;
        ck(
            &plausible::AXLE_MASS,
            "vehicle.front_axle_mass_kg",
            v.front_axle_mass,
        )?;
        ck(
            &plausible::AXLE_MASS,
            "vehicle.rear_axle_mass_kg",
            v.rear_axle_mass,
        )?;
        ck(&plausible::WHEELBASE, "vehicle.wheelbase_m", v.wheelbase)?;
        ck(&plausible::CG_DISTANCE, "vehicle.a_m", v.a)?;
        ck(&plausible::CG_DISTANCE, "vehicle.b_m", v.b)?;
        ck(
            &plausible::STEERING_RATIO,
            "vehicle.steering_ratio",
            v.steering_ratio,
        )?;
        let scales = VehicleCase {
            case: f.meta.case.clone(),
            wheelbase: v.wheelbase,
            steering_ratio: v.steering_ratio,
            front_axle_mass: v.front_axle_mass,
            rear_axle_mass: v.rear_axle_mass,
        };
        agree(
            "vehicle.mass_kg = front_axle_mass_kg + rear_axle_mass_kg",
            v.mass,
            scales.mass(),
        )?;
        agree(
            "vehicle.a_m + vehicle.b_m = wheelbase_m",
            v.a + v.b,
            v.wheelbase,
        )?;
        agree(
            "vehicle.a_m = wheelbase_m · rear_axle_mass_kg / mass_kg",
            v.a,
            scales.a(),
        )?;
    }
    if let Some(c) = &f.cornering {
        ck(
            &plausible::CORNERING_STIFFNESS,
            "cornering.c1_n_per_rad.value",
            c.c1.value,
        )?;
        ck(
            &plausible::CORNERING_STIFFNESS,
            "cornering.c2_n_per_rad.value",
            c.c2.value,
        )?;
        finite(
            &src,
            "cornering.covariance_c1_c2_n2_per_rad2",
            c.covariance_c1_c2.as_flattened(),
        )?;
    }
    if let Some(y) = &f.yaw_inertia {
        ck(
            &plausible::YAW_INERTIA,
            "yaw_inertia.izz_kgm2.value",
            y.izz.value,
        )?;
        if let Some(h) = &y.stiffness {
            held(f, h, "yaw_inertia", &ck, &agree)?;
        }
        joint(&src, "yaw_inertia", y.joint.as_ref(), &["izz_kgm2"])?;
    }
    if let Some(r) = &f.relaxation {
        ck(
            &plausible::YAW_INERTIA,
            "relaxation.izz_kgm2.value",
            r.izz.value,
        )?;
        ck(
            &plausible::LATERAL_STIFFNESS,
            "relaxation.k_n_per_m.value",
            r.k.value,
        )?;
        if let Some(h) = &r.stiffness {
            held(f, h, "relaxation", &ck, &agree)?;
        }
        joint(
            &src,
            "relaxation",
            r.joint.as_ref(),
            &["izz_kgm2", "k_n_per_m"],
        )?;
    }
    if let Some(a) = &f.axle {
        axle(&src, "axle.front", &a.front)?;
        axle(&src, "axle.rear", &a.rear)?;
        let ss = &plausible::CORNERING_STIFFNESS;
        ck(
            ss,
            "axle.small_signal_c1_n_per_rad.value",
            a.small_signal_c1.value,
        )?;
        ck(
            ss,
            "axle.small_signal_c2_n_per_rad.value",
            a.small_signal_c2.value,
        )?;
    }
    if let Some(r) = &f.roll {
        ck(&plausible::YAW_INERTIA, "roll.izz_kgm2.value", r.izz.value)?;
        let keys = crate::ident::frf_uncertainty::ROLL_KEYS.map(|(_, k)| k);
        joint(&src, "roll", r.joint.as_ref(), &keys)?;
        ck(
            &plausible::VEHICLE_MASS,
            "roll.sprung_mass_kg",
            r.sprung_mass,
        )?;
        ck(&plausible::ROLL_ARM, "roll.h_m", r.h)?;
        ck(&plausible::ROLL_INERTIA, "roll.ixx_kgm2", r.ixx)?;
        if let Some(k) = &r.k {
            ck(
                &plausible::LATERAL_STIFFNESS,
                "roll.k_n_per_m.value",
                k.value,
            )?;
        }
    }
    if let Some(b) = &f.brush {
        crate::io::config::validate_brush(&b.params, path)?;
    }
    Ok(())
}

/// One axle characteristic of `[axle]`: every parameter finite, the known ones in range.
fn axle(src: &str, table: &str, a: &AxleCurveSection) -> Result<()> {
    for (name, &v) in &a.parameters {
        let key = format!("{table}.parameters.{name}");
        let range = match name.as_str() {
            "B" => Some(&plausible::MF_B),
            "C" => Some(&plausible::MF_C),
            "D" => Some(&plausible::MF_D),
            "E" => Some(&plausible::MF_E),
            "c_p" => Some(&plausible::TREAD_STIFFNESS),
            "mu" => Some(&plausible::FRICTION),
            _ => None,
        };
        match range {
            Some(r) => r.check_or(src, &key, v, TODO)?,
            None => finite(src, &key, &[v])?,
        }
    }
    if let Some(fz) = a.fz_tyre {
        plausible::WHEEL_LOAD.check_or(src, &format!("{table}.fz_tyre"), fz, TODO)?;
    }
    Ok(())
}

/// `[<table>.joint]`, when present: the held C1, C2 and the section's `fitted` keys, a sound
/// correlation matrix ([`crate::ident::frf_uncertainty::Joint::problem`]).
fn joint(
    src: &str,
    table: &str,
    j: Option<&crate::ident::frf_uncertainty::Joint>,
    fitted: &[&str],
) -> Result<()> {
    let Some(j) = j else {
        return Ok(());
    };
    let allowed: Vec<&str> = crate::ident::frf_uncertainty::JOINT_C
        .iter()
        .chain(fitted)
        .copied()
        .collect();
    match j.problem(&allowed) {
        None => Ok(()),
        Some(p) => Err(crate::error::Error::input(
            src,
            format!("[{table}.joint]: {p}"),
            format!("correct [{table}.joint] (a symmetric correlation matrix, 1 on the diagonal, one row per parameter), or delete it to draw the parameters independent of C1, C2"),
        )),
    }
}

fn finite(src: &str, key: &str, v: &[f64]) -> Result<()> {
    match v.iter().find(|x| !x.is_finite()) {
        None => Ok(()),
        Some(x) => Err(crate::error::Error::input(
            src,
            format!("{key} = {x} is not a finite number"),
            TODO,
        )),
    }
}

/// Checks that the fit file `path` is the one of `case`: its `[meta] case` names it.
pub fn check_case(f: &FitFile, path: &Path, case: &str) -> Result<()> {
    if f.meta.case == case {
        return Ok(());
    }
    Err(crate::error::Error::file(
        path,
        format!(
            "[meta] case = \"{}\", but it is read for case '{case}'",
            f.meta.case.escape_debug()
        ),
        format!("give the fit file of case '{case}' (or run `vdyn fit cornering --case {case}`)"),
    ))
}
