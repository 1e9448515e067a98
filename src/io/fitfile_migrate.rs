//! Migration of fit files of schemas 4 and 5 to schema 6 ([`crate::io::fitfile`]), so that an
//! older vdyn's file is read, and rewritten, with every section kept. A schema 4 file takes
//! both steps: 4 → 5, then 5 → 6.
//!
//! Schema 6 differs from 5 in two ways ([`RENAMES_6`], [`VALUES_6`]):
//! - a speed's key ends in `_m_per_s`, not `_ms`, which read like milliseconds
//!   (`speed_ms` → `speed_m_per_s`);
//! - `[axle.<axle>] chosen` spells the Magic Formula as its AIC key does, "magic_formula"
//!   (schema 5: "magicformula").
//!
//! Schema 5 differs from 4 in three ways:
//! - every dimensional key carries its unit in its name (`mass` → `mass_kg`, `izz` →
//!   `izz_kgm2`, `c1` → `c1_n_per_rad`, …: [`RENAMES`]);
//! - σ is stored once: `[relaxation]` keeps k, and σ1 = C1/k, σ2 = C2/k are computed from
//!   `[cornering]` and k where they are used; schema 4's `sigma1`, `sigma2` are dropped
//!   ([`DROPPED`]), as they were C1/k and C2/k of the same file;
//! - `[meta] content_sha256` records the hash of the text vdyn wrote (absent in a migrated
//!   file until vdyn rewrites it).
//!
//! The migration works on the TOML table, before the typed parse, so that the typed schema
//! (with unknown keys refused) is the only one in the code.

use crate::error::{Error, Result};
use std::path::Path;

/// The schema this module migrates from.
pub const FROM: u32 = 4;

/// Key renames from schema 4 to 5: (table path, schema 4 key, schema 5 key).
pub const RENAMES: &[(&str, &str, &str)] = &[
    ("vehicle", "mass", "mass_kg"),
    ("vehicle", "a", "a_m"),
    ("vehicle", "b", "b_m"),
    ("vehicle", "wheelbase", "wheelbase_m"),
    ("vehicle", "front_axle_mass", "front_axle_mass_kg"),
    ("vehicle", "rear_axle_mass", "rear_axle_mass_kg"),
    ("cornering", "c1", "c1_n_per_rad"),
    ("cornering", "c2", "c2_n_per_rad"),
    (
        "cornering",
        "covariance_c1_c2",
        "covariance_c1_c2_n2_per_rad2",
    ),
    ("cornering", "ay_range", "ay_range_ms2"),
    ("cornering.free", "c1", "c1_n_per_rad"),
    ("cornering.free", "c2", "c2_n_per_rad"),
    (
        "cornering.free",
        "understeer_gradient",
        "understeer_gradient_rad_per_ms2",
    ),
    ("cornering.fixed", "c1", "c1_n_per_rad"),
    ("cornering.fixed", "c2", "c2_n_per_rad"),
    (
        "cornering.fixed",
        "understeer_gradient",
        "understeer_gradient_rad_per_ms2",
    ),
    ("yaw_inertia", "izz", "izz_kgm2"),
    ("yaw_inertia", "izz_noise_only", "izz_noise_only_kgm2"),
    ("yaw_inertia", "izz_rule_of_thumb", "izz_rule_of_thumb_kgm2"),
    ("yaw_inertia", "window", "window_samples"),
    ("relaxation", "k", "k_n_per_m"),
    ("relaxation", "k_noise_only", "k_noise_only_n_per_m"),
    ("relaxation", "izz", "izz_kgm2"),
    ("relaxation", "izz_noise_only", "izz_noise_only_kgm2"),
    ("roll", "izz", "izz_kgm2"),
    ("roll", "k", "k_n_per_m"),
    ("roll", "k_phi", "k_phi_nm_per_rad"),
    ("roll", "d_phi", "d_phi_nms_per_rad"),
    ("roll", "e1", "e1_n_per_rad"),
    ("roll", "e2", "e2_n_per_rad"),
    ("roll", "sprung_mass", "sprung_mass_kg"),
    ("roll", "h", "h_m"),
    ("roll", "ixx", "ixx_kgm2"),
    ("axle", "small_signal_c1", "small_signal_c1_n_per_rad"),
    ("axle", "small_signal_c2", "small_signal_c2_n_per_rad"),
    ("axle.front", "fz_tyre", "fz_tyre_n"),
    ("axle.front", "tangent", "tangent_n_per_rad"),
    ("axle.rear", "fz_tyre", "fz_tyre_n"),
    ("axle.rear", "tangent", "tangent_n_per_rad"),
    (
        "axle.small_signal",
        "window_max_abs_ay",
        "window_max_abs_ay_ms2",
    ),
    ("axle.small_signal", "nominal_std", "nominal_std_n_per_rad"),
    (
        "axle.small_signal",
        "model_form_std",
        "model_form_std_n_per_rad",
    ),
    (
        "axle.small_signal",
        "covariance_c1_c2",
        "covariance_c1_c2_n2_per_rad2",
    ),
];

/// Schema 4 keys that schema 5 no longer stores: (table path, key).
pub const DROPPED: &[(&str, &str)] = &[("relaxation", "sigma1"), ("relaxation", "sigma2")];

/// Key renames from schema 5 to 6: (table path, schema 5 key, schema 6 key).
pub const RENAMES_6: &[(&str, &str, &str)] = &[
    ("yaw_inertia", "speed_ms", "speed_m_per_s"),
    ("relaxation", "speed_ms", "speed_m_per_s"),
    ("roll", "speed_ms", "speed_m_per_s"),
];

/// Value renames from schema 5 to 6: (table path, key, schema 5 value, schema 6 value).
pub const VALUES_6: &[(&str, &str, &str, &str)] = &[
    ("axle.front", "chosen", "magicformula", "magic_formula"),
    ("axle.rear", "chosen", "magicformula", "magic_formula"),
];

fn table_mut<'a>(root: &'a mut toml::Table, dotted: &str) -> Option<&'a mut toml::Table> {
    let mut t = root;
    for part in dotted.split('.') {
        t = t.get_mut(part)?.as_table_mut()?;
    }
    Some(t)
}

/// Migrates a table of schema `version` (4 or 5) to schema 6 in place. A new key already
/// present beside its old name (a hand edit mixing both) is refused rather than guessed.
pub fn migrate(path: &Path, root: &mut toml::Table, version: i64) -> Result<()> {
    if version <= 4 {
        rename(path, root, RENAMES, FROM)?;
        for (table, key) in DROPPED {
            if let Some(t) = table_mut(root, table) {
                t.remove(*key);
            }
        }
    }
    rename(path, root, RENAMES_6, 5)?;
    for (table, key, old, new) in VALUES_6 {
        if let Some(t) = table_mut(root, table) {
            if t.get(*key).and_then(|v| v.as_str()) == Some(*old) {
                t.insert((*key).into(), toml::Value::String((*new).into()));
            }
        }
    }
    if let Some(meta) = table_mut(root, "meta") {
        meta.insert(
            "schema_version".into(),
            toml::Value::Integer(crate::io::fitfile::SCHEMA_VERSION.into()),
        );
    }
    Ok(())
}

/// Renames the keys of `renames` of schema `from` in place.
fn rename(
    path: &Path,
    root: &mut toml::Table,
    renames: &[(&str, &str, &str)],
    from: u32,
) -> Result<()> {
    for (table, old, new) in renames {
        let Some(t) = table_mut(root, table) else {
            continue;
        };
        let Some(v) = t.remove(*old) else {
            continue;
        };
        if t.contains_key(*new) {
            return Err(Error::file(
                path,
                format!(
                    "[{table}] has both {old} (schema {from}) and {new} (schema {})",
                    from + 1
                ),
                format!("keep one of them, or re-run the fit that writes [{table}]"),
            ));
        }
        t.insert((*new).into(), v);
    }
    Ok(())
}
