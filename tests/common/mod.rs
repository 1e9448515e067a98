//! Shared helpers of the integration tests: run the `vdyn` binary in a temporary folder, and
//! build MAT files byte by byte, including malformed ones.

#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use vdyn::io::mat::{self, MatArray};

/// Output of one vdyn run.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs vdyn with `args` in folder `dir`.
pub fn vdyn(dir: &Path, args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run vdyn");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into(),
        stderr: String::from_utf8_lossy(&out.stderr).into(),
    }
}

/// Asserts a run failed as bad input: exit 2, one line `error: ...` naming `needle`. A
/// usage error caught by clap may follow that line with clap's own trailer (tips, the usage
/// line, possible values), and nothing else.
pub fn assert_input_error(r: &Run, needle: &str) {
    assert_eq!(r.code, 2, "exit code; stderr: {}", r.stderr);
    let lines: Vec<&str> = r.stderr.lines().collect();
    let clap_trailer = |l: &&str| {
        let t = l.trim();
        t.is_empty()
            || t.starts_with("tip:")
            || t.starts_with("Usage:")
            || t.starts_with("For more information")
            || t.starts_with("[possible values")
    };
    assert!(
        !lines.is_empty() && lines[1..].iter().all(clap_trailer),
        "one line expected: {}",
        r.stderr
    );
    assert!(lines[0].starts_with("error: "), "{}", r.stderr);
    assert!(lines[0].contains(needle), "'{needle}' not in: {}", lines[0]);
    assert!(!r.stderr.contains("panicked") && !r.stderr.contains("backtrace"));
}

/// The project's data folder.
pub fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

/// A second vehicle's configuration folder, `tests/fixtures/<name>` (vehicle.toml,
/// reference_vehicle.toml, halfcar.toml, brush.toml), for `vdyn synth`.
pub fn vehicle_fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// The bundled data folder for the studies' library calls. Its fits folder is a fresh
/// temporary path that no longer exists: the studies called with it read no fit file and
/// write none.
pub fn bundled_folder() -> vdyn::study::Folder {
    vdyn::study::Folder {
        data_dir: data_dir(),
        fits_dir: tempfile::tempdir().unwrap().path().to_path_buf(),
    }
}

/// A temporary folder with a copy of the configuration files of data/.
pub fn workspace() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(d.path().join("data")).unwrap();
    for f in ["vehicle.toml", "halfcar.toml", "brush.toml"] {
        std::fs::copy(data_dir().join(f), d.path().join("data").join(f)).unwrap();
    }
    d
}

/// A [`workspace`] for records a test writes itself, which are ideal (every channel at the
/// CG, in the road frame, on time): its vehicle.toml is the bundled one without the
/// `[sensors]` table (and its sub-tables), which describes how the bundled records were
/// measured and would "correct" an ideal record into a wrong one.
pub fn ideal_workspace() -> tempfile::TempDir {
    let d = workspace();
    let p = d.path().join("data/vehicle.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, without_sensors(&text)).unwrap();
    d
}

/// `vehicle_toml` without its `[sensors]` table and sub-tables (`[sensors.…]`): every line
/// from such a header to the next other header goes.
pub fn without_sensors(vehicle_toml: &str) -> String {
    let mut keep = true;
    let mut out = String::new();
    for line in vehicle_toml.lines() {
        let t = line.trim_start();
        if t.starts_with('[') {
            let name = t
                .trim_start_matches('[')
                .split([']', '.'])
                .next()
                .unwrap_or("");
            keep = name.trim() != "sensors";
        }
        if keep {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// A valid dynamic handling record of `n` samples at 100 Hz.
pub fn handling_arrays(n: usize) -> Vec<MatArray> {
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    let s: Vec<f64> = t.iter().map(|t| (1.3 * t).sin()).collect();
    vec![
        MatArray::column("t", t.clone()),
        MatArray::column("vx", vec![27.78; n]),
        MatArray::column("ay", s.iter().map(|v| 3.0 * v).collect()),
        MatArray::column("r", s.iter().map(|v| 0.1 * v).collect()),
        MatArray::column("delta_s", s.iter().map(|v| 0.5 * v).collect()),
    ]
}

/// Writes arrays as a MAT file.
pub fn write_mat(path: &Path, arrays: &[MatArray]) {
    mat::write(path, arrays, "test").unwrap();
}

fn u32le(v: u32) -> [u8; 4] {
    v.to_le_bytes()
}

fn pad(b: &mut Vec<u8>) {
    while !b.len().is_multiple_of(8) {
        b.push(0);
    }
}

/// A data element: tag and payload, padded to 8 bytes.
pub fn element(ty: u32, data: &[u8]) -> Vec<u8> {
    let mut b = Vec::new();
    b.extend_from_slice(&u32le(ty));
    b.extend_from_slice(&u32le(data.len() as u32));
    b.extend_from_slice(data);
    pad(&mut b);
    b
}

/// Array flags, dimensions and name of a miMATRIX body.
pub fn matrix_header(class: u8, complex: bool, dims: &[i32], name: &str) -> Vec<u8> {
    let mut flags = Vec::new();
    let f = class as u32 | if complex { 0x0800 } else { 0 };
    flags.extend_from_slice(&u32le(f));
    flags.extend_from_slice(&u32le(0));
    let mut b = element(6, &flags);
    let d: Vec<u8> = dims.iter().flat_map(|x| x.to_le_bytes()).collect();
    b.extend(element(5, &d));
    b.extend(element(1, name.as_bytes()));
    b
}

fn doubles(x: &[f64]) -> Vec<u8> {
    x.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// A 128-byte Level 5 header.
pub fn header() -> Vec<u8> {
    let mut h = b"MATLAB 5.0 MAT-file, test".to_vec();
    h.resize(116, b' ');
    h.extend_from_slice(&[0; 8]);
    h.extend_from_slice(&0x0100u16.to_le_bytes());
    h.extend_from_slice(b"IM");
    h
}

/// A top-level miMATRIX element of class double.
pub fn double_var(name: &str, x: &[f64]) -> Vec<u8> {
    let mut body = matrix_header(6, false, &[x.len() as i32, 1], name);
    body.extend(element(9, &doubles(x)));
    element(14, &body)
}

/// A complex double variable.
pub fn complex_var(name: &str, re: &[f64], im: &[f64]) -> Vec<u8> {
    let mut body = matrix_header(6, true, &[re.len() as i32, 1], name);
    body.extend(element(9, &doubles(re)));
    body.extend(element(9, &doubles(im)));
    element(14, &body)
}

/// A char variable.
pub fn char_var(name: &str, s: &str) -> Vec<u8> {
    let mut body = matrix_header(4, false, &[1, s.len() as i32], name);
    let d: Vec<u8> = s.bytes().flat_map(|c| (c as u16).to_le_bytes()).collect();
    body.extend(element(4, &d));
    element(14, &body)
}

/// A 1×1 struct whose fields are double vectors.
pub fn struct_var(name: &str, fields: &[(&str, Vec<f64>)]) -> Vec<u8> {
    let mut body = matrix_header(2, false, &[1, 1], name);
    let len = 32usize;
    body.extend(element(5, &(len as i32).to_le_bytes()));
    let mut names = Vec::new();
    for (f, _) in fields {
        let mut n = f.as_bytes().to_vec();
        n.resize(len, 0);
        names.extend(n);
    }
    body.extend(element(1, &names));
    for (_, x) in fields {
        let mut fb = matrix_header(6, false, &[x.len() as i32, 1], "");
        fb.extend(element(9, &doubles(x)));
        body.extend(element(14, &fb));
    }
    element(14, &body)
}

/// A variable wrapped in a zlib-compressed element (what MATLAB -v7 and scipy
/// `do_compression=True` write).
pub fn compressed(el: &[u8]) -> Vec<u8> {
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    z.write_all(el).unwrap();
    let data = z.finish().unwrap();
    let mut b = Vec::new();
    b.extend_from_slice(&u32le(15));
    b.extend_from_slice(&u32le(data.len() as u32));
    b.extend(data);
    b
}

/// A file from a header and elements.
pub fn file(elements: &[Vec<u8>]) -> Vec<u8> {
    let mut b = header();
    for e in elements {
        b.extend_from_slice(e);
    }
    b
}

/// Elements of a valid handling record (t, vx, ay, r, delta_s), with `skip` left out and
/// `replace` substituted.
pub fn handling_elements(n: usize, skip: &str, replace: Option<(&str, Vec<f64>)>) -> Vec<Vec<u8>> {
    handling_arrays(n)
        .into_iter()
        .filter(|a| a.name != skip)
        .map(|a| match &replace {
            Some((name, x)) if *name == a.name => double_var(name, x),
            _ => double_var(&a.name, &a.data),
        })
        .collect()
}

/// A fit file of `case` in `w/fits/` holding the truth of data/truth.toml, written through
/// the fit file's own types (the sections the simulations read).
pub fn truth_fit_file(w: &std::path::Path, case: &str) {
    use vdyn::io::fitfile::*;
    let t: toml::Value =
        toml::from_str(&std::fs::read_to_string(data_dir().join("truth.toml")).unwrap()).unwrap();
    let c = &t["cases"][case];
    let g = |k: &str| c[k].as_float().unwrap();
    let iv = |v: f64| Interval {
        value: v,
        ci95: [v, v],
    };
    let form = FormulationSection {
        c1: iv(g("c1")),
        c2: iv(g("c2")),
        correlation_c1_c2: 0.0,
        understeer_gradient: iv(g("understeer_gradient")),
        understeer_gradient_deg_per_g: iv(g("understeer_gradient_deg_per_g")),
        steer_offset_rad: None,
        beta_offset_rad: None,
        r2_steer: 1.0,
        r2_beta: 1.0,
        n: 0,
        dof: 0,
        s2: 1.0,
        qp_argmin_difference: 0.0,
    };
    let mut f = FitFile::new(case);
    f.vehicle = Some(VehicleSection {
        mass: g("m"),
        a: g("a"),
        b: g("b"),
        wheelbase: g("a") + g("b"),
        steering_ratio: 17.0,
        front_axle_mass: g("m") * g("b") / (g("a") + g("b")),
        rear_axle_mass: g("m") * g("a") / (g("a") + g("b")),
    });
    f.cornering = Some(CorneringSection {
        formulation: "truth".into(),
        c1: iv(g("c1")),
        c2: iv(g("c2")),
        understeer_gradient_deg_per_g: iv(g("understeer_gradient_deg_per_g")),
        covariance_c1_c2: [[0.0; 2]; 2],
        interval_kind: "truth".into(),
        verdict: "understeer".into(),
        neutral_tolerance_deg_per_g: 0.1,
        characteristic_speed_kmh: None,
        radius_m: 40.0,
        radius_mode: "average".into(),
        ay_range: [0.0, 4.0],
        runs_used: vec![],
        points: "truth".into(),
        free: form.clone(),
        fixed: form,
        warnings: vec![],
    });
    f.yaw_inertia = Some(YawInertiaSection {
        izz: iv(g("izz")),
        izz_noise_only: iv(g("izz")),
        interval_kind: "truth".into(),
        izz_rule_of_thumb: g("m") * g("a") * g("b"),
        dynamic_index: g("izz") / (g("m") * g("a") * g("b")),
        speed_ms: 100.0 / 3.6,
        band_hz: [0.1, 3.0],
        coherence_min: 0.8,
        band_points: 0,
        window: 1024,
        overlap: 0.5,
        weighted_ssr: 0.0,
        s2: 1.0,
        dof: 0,
        stiffness: None,
        joint: None,
        warnings: vec![],
    });
    f.relaxation = Some(RelaxationSection {
        k: iv(g("k")),
        k_noise_only: iv(g("k")),
        izz: iv(g("izz")),
        izz_noise_only: iv(g("izz")),
        interval_kind: "truth".into(),
        reduced_chi2: 1.0,
        runs_test_p: 1.0,
        correlation_izz_k: 0.0,
        speed_ms: 100.0 / 3.6,
        weighted_ssr_no_relaxation: 0.0,
        weighted_ssr_relaxation: 0.0,
        f_statistic: 0.0,
        f_test_p: 0.0,
        supported: true,
        converged: true,
        delay_s: None,
        s2: 1.0,
        dof: 0,
        stiffness: None,
        joint: None,
        warnings: vec![],
    });
    std::fs::create_dir_all(w.join("fits")).unwrap();
    std::fs::write(w.join(format!("fits/{case}.toml")), f.to_toml().unwrap()).unwrap();
}

/// A zip bomb as scipy writes one, cut to its header: a compressed double column whose
/// miMATRIX tag declares `n` samples (8·n bytes of data) while the stream holds only the
/// header. A reader that trusts the declaration before checking it would allocate 8·n bytes.
pub fn declared_bomb(name: &str, n: u64) -> Vec<u8> {
    let mut body = matrix_header(6, false, &[n.min(i32::MAX as u64) as i32, 1], name);
    let data_len = 8 * n;
    body.extend_from_slice(&9u32.to_le_bytes());
    body.extend_from_slice(&(data_len.min(u32::MAX as u64) as u32).to_le_bytes());
    let declared = (body.len() as u64 + data_len).min(u32::MAX as u64) as u32;
    let mut el = Vec::new();
    el.extend_from_slice(&14u32.to_le_bytes());
    el.extend_from_slice(&declared.to_le_bytes());
    el.extend(body);
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    z.write_all(&el).unwrap();
    let data = z.finish().unwrap();
    let mut b = Vec::new();
    b.extend_from_slice(&15u32.to_le_bytes());
    b.extend_from_slice(&(data.len() as u32).to_le_bytes());
    b.extend(data);
    b
}

/// A steady-state record generated by the linear model itself: 40 m circle, runs left and
/// right, `per_run` samples each, white noise of `sd` (ay, delta_s, beta; r scaled) and
/// constant offsets.
pub fn linear_record(
    p: &vdyn::model::single_track::Params,
    ays: &[f64],
    per_run: usize,
    sd: f64,
    offsets: [f64; 2],
    seed: u64,
) -> vdyn::io::handling::HandlingData {
    let mut rng = vdyn::synth::rng::Rng::new(seed);
    let radius = 40.0;
    let mut d = vdyn::io::handling::HandlingData {
        path: PathBuf::from("linear.mat"),
        t: vec![],
        vx: vec![],
        ay: vec![],
        r: vec![],
        delta_s: vec![],
        beta: Some(vec![]),
        run: Some(vec![]),
        roll: None,
        fs: 100.0,
    };
    let mut t = 0.0;
    for (k, &ay) in ays.iter().enumerate() {
        let dir = ay.signum();
        let v = (ay.abs() * radius).sqrt();
        let rr = dir * radius;
        let ds = p.steer_ss(rr, ay) + offsets[0];
        let beta = p.beta_ss(rr, ay) + offsets[1];
        for _ in 0..per_run {
            d.t.push(t);
            t += 0.01;
            d.vx.push(v);
            d.ay.push(ay + sd * rng.normal());
            d.r.push(v / rr + 0.04 * sd * rng.normal());
            d.delta_s.push(ds + sd * rng.normal());
            d.beta.as_mut().unwrap().push(beta + sd * rng.normal());
            d.run.as_mut().unwrap().push((k + 1) as f64);
        }
    }
    d
}
