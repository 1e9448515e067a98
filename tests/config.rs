//! The configuration files: the bundled ones load with the exercise's numbers, and every
//! malformed one is a clear error naming the file and the key.

use std::path::Path;
use vdyn::io::config::{parse_toml, VehicleFile};

fn data(f: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join(f)
}

#[test]
fn bundled_configs_hold_the_exercise_numbers() {
    let v = VehicleFile::load(&data("vehicle.toml")).unwrap();
    let u = v.case(&data("vehicle.toml"), "unloaded").unwrap();
    assert_eq!((u.wheelbase, u.steering_ratio), (2.51, 17.0));
    assert_eq!((u.front_axle_mass, u.rear_axle_mass), (784.0, 522.5));
    let l = v.case(&data("vehicle.toml"), "loaded").unwrap();
    assert_eq!((l.front_axle_mass, l.rear_axle_mass), (809.5, 840.0));
    // a = l·m_r/m: 2.51·522.5/1306.5 = 1.00381...
    assert!((u.a() - 2.51 * 522.5 / 1306.5).abs() < 1e-15);
    assert!((u.a() + u.b() - 2.51).abs() < 1e-15);
    let h = vdyn::io::config::load_halfcar(&data("halfcar.toml")).unwrap();
    assert_eq!(h.corner_mass_front, 365.0);
    assert_eq!(h.tyre_stiffness, 200000.0);
    let b = vdyn::io::config::load_brush(&data("brush.toml")).unwrap();
    assert_eq!((b.r_f, b.c_z, b.c_p, b.mu), (0.3, 250000.0, 9e6, 1.2));
}

fn vehicle_err(text: &str) -> String {
    let p = Path::new("bad/vehicle.toml");
    match parse_toml::<VehicleFile>(p, text) {
        Err(e) => e.to_string(),
        Ok(v) => match v.validate(p) {
            Err(e) => e.to_string(),
            Ok(()) => v
                .case(p, "loaded")
                .map(|_| String::new())
                .unwrap_or_else(|e| e.to_string()),
        },
    }
}

const GOOD: &str = "[vehicle]\nwheelbase = 2.51\nsteering_ratio = 17.0\n[cases.loaded]\nfront_axle_mass = 800.0\nrear_axle_mass = 800.0\n";

#[test]
fn good_vehicle_parses() {
    assert_eq!(vehicle_err(GOOD), "");
}

#[test]
fn unknown_key_is_named() {
    let e = vehicle_err(&GOOD.replace("wheelbase", "wheel_base"));
    assert!(
        e.contains("bad/vehicle.toml") && e.contains("wheel_base"),
        "{e}"
    );
    assert!(e.contains("line "), "{e}");
}

#[test]
fn missing_key_is_named() {
    let e = vehicle_err(&GOOD.replace("steering_ratio = 17.0\n", ""));
    assert!(e.contains("steering_ratio"), "{e}");
}

#[test]
fn negative_mass_is_refused() {
    let e = vehicle_err(&GOOD.replace("front_axle_mass = 800.0", "front_axle_mass = -800.0"));
    assert!(
        e.contains("cases.loaded.front_axle_mass = -800") && e.contains("positive"),
        "{e}"
    );
}

#[test]
fn unknown_case_lists_the_known_ones() {
    let e = vehicle_err(&GOOD.replace("cases.loaded", "cases.heavy"));
    assert!(
        e.contains("unknown case 'loaded'") && e.contains("heavy"),
        "{e}"
    );
}

#[test]
fn unknown_channel_in_mapping() {
    let e = vehicle_err(&format!("{GOOD}[channels]\nsteer = \"SWA\"\n"));
    assert!(e.contains("channels.steer") && e.contains("delta_s"), "{e}");
}

#[test]
fn halfcar_and_brush_validation() {
    let text = std::fs::read_to_string(data("halfcar.toml")).unwrap();
    let bad = text.replace("spring_front = 24000.0", "spring_front = 0.0");
    let dir = crate::common::tempdir().unwrap();
    let f = dir.path().join("halfcar.toml");
    std::fs::write(&f, bad).unwrap();
    let e = vdyn::io::config::load_halfcar(&f).unwrap_err().to_string();
    assert!(e.contains("halfcar.spring_front = 0"), "{e}");
    let f2 = dir.path().join("brush.toml");
    std::fs::write(
        &f2,
        "[brush]\nr_f = 0.3\nc_z = 250000.0\nc_p = 9e6\nmu = nan\n",
    )
    .unwrap();
    let e = vdyn::io::config::load_brush(&f2).unwrap_err().to_string();
    assert!(e.contains("brush.mu = NaN"), "{e}");
}
