//! The brush tyre model against closed forms, limits and a hand-computed table.

use vdyn::model::brush::{
    contact_half_length, exercise_params, forces, slip_stiffness, theta, BrushError,
};
use vdyn::synth::rng::Rng;

const FZ: f64 = 4000.0;

#[test]
fn slip_stiffness_at_zero_slip_is_2_cp_a2() {
    let p = exercise_params();
    let c = slip_stiffness(FZ, &p);
    let a = contact_half_length(FZ, &p);
    assert!((c - 2.0 * p.c_p * a * a).abs() < 1e-9 * c);
    // Central differences; the truncation error is of order θ h ≈ 5e-8 relative.
    let h = 1e-8;
    let dfy =
        (forces(0.0, h, FZ, &p).unwrap().fy - forces(0.0, -h, FZ, &p).unwrap().fy) / (2.0 * h);
    let dfx =
        (forces(h, 0.0, FZ, &p).unwrap().fx - forces(-h, 0.0, FZ, &p).unwrap().fx) / (2.0 * h);
    assert!((dfy / c - 1.0).abs() < 1e-6, "dFy/dα {dfy} vs {c}");
    assert!((dfx / c - 1.0).abs() < 1e-6, "dFx/dκ {dfx} vs {c}");
}

#[test]
fn initial_pneumatic_trail_is_a_third_of_the_half_length() {
    let p = exercise_params();
    let f = forces(0.0, 1e-7, FZ, &p).unwrap();
    let t = -f.mz / f.fy;
    let a = contact_half_length(FZ, &p);
    assert!(
        (t / (a / 3.0) - 1.0).abs() < 1e-5,
        "trail {t} vs {}",
        a / 3.0
    );
}

#[test]
fn full_sliding_gives_mu_fz_and_no_moment() {
    let p = exercise_params();
    let th = theta(FZ, &p);
    for (k, a) in [
        (0.0, (1.0 / th).atan() * 1.01),
        (0.5, 0.3),
        (-0.6, 0.1),
        (0.0, 1.2),
    ] {
        let f = forces(k, a, FZ, &p).unwrap();
        assert!((f.fx.hypot(f.fy) / (p.mu * FZ) - 1.0).abs() < 1e-12);
        assert_eq!(f.mz, 0.0);
    }
}

#[test]
fn force_never_exceeds_mu_fz() {
    let p = exercise_params();
    let mut rng = Rng::new(11);
    for _ in 0..20_000 {
        let k = -1.0 + 3.0 * rng.uniform();
        let a = (rng.uniform() - 0.5) * std::f64::consts::PI;
        let fz = 10_000.0 * rng.uniform();
        let f = forces(k, a, fz, &p).unwrap();
        assert!(
            f.fx.hypot(f.fy) <= p.mu * fz * (1.0 + 1e-12),
            "{k} {a} {fz}"
        );
    }
}

#[test]
fn fy_and_mz_are_odd_in_alpha() {
    let p = exercise_params();
    for k in [-0.5, -0.05, 0.0, 0.03, 0.4] {
        for a_deg in [0.5, 2.0, 7.0, 15.0, 60.0] {
            let a = f64::to_radians(a_deg);
            let fp = forces(k, a, FZ, &p).unwrap();
            let fm = forces(k, -a, FZ, &p).unwrap();
            assert!((fp.fy + fm.fy).abs() < 1e-9 && (fp.mz + fm.mz).abs() < 1e-9);
            assert!((fp.fx - fm.fx).abs() < 1e-9);
        }
    }
}

#[test]
fn continuous_at_the_sliding_limit() {
    let p = exercise_params();
    let a_sl = (1.0 / theta(FZ, &p)).atan();
    let below = forces(0.0, a_sl * (1.0 - 1e-9), FZ, &p).unwrap();
    let above = forces(0.0, a_sl * (1.0 + 1e-9), FZ, &p).unwrap();
    assert!((below.fy - above.fy).abs() < 1e-4 && (below.mz - above.mz).abs() < 1e-4);
    assert!((above.fy - p.mu * FZ).abs() < 1e-6);
    // The exercise's number: full sliding from 12.46°.
    assert!((a_sl.to_degrees() - 12.46).abs() < 5e-3);
}

#[test]
fn wheel_lock_is_the_limit_of_kappa_to_minus_one() {
    let p = exercise_params();
    for a_deg in [0.0, 5.0, 20.0, 90.0] {
        let a = f64::to_radians(a_deg);
        let lock = forces(-1.0, a, FZ, &p).unwrap();
        let near = forces(-1.0 + 1e-9, a, FZ, &p).unwrap();
        assert!((lock.fx - near.fx).abs() < 1e-3 && (lock.fy - near.fy).abs() < 1e-3);
        assert_eq!(lock.mz, 0.0);
        // Along the sliding velocity (−cos α, sin α).
        let (s, c) = a.sin_cos();
        let c = if a_deg == 90.0 { 0.0 } else { c };
        assert!((lock.fx + p.mu * FZ * c).abs() < 1e-9 && (lock.fy - p.mu * FZ * s).abs() < 1e-9);
    }
}

#[test]
fn alpha_90_and_zero_load_limits() {
    let p = exercise_params();
    for k in [-1.0, -0.3, 0.0, 0.5, 1.0] {
        let f = forces(k, std::f64::consts::FRAC_PI_2, FZ, &p).unwrap();
        assert_eq!(f.fx, 0.0);
        assert!((f.fy - p.mu * FZ).abs() < 1e-9);
        assert_eq!(f.mz, 0.0);
        let z = forces(k, 0.2, 0.0, &p).unwrap();
        assert_eq!((z.fx, z.fy, z.mz), (0.0, 0.0, 0.0));
    }
}

#[test]
fn bad_inputs_are_errors() {
    let p = exercise_params();
    assert_eq!(
        forces(f64::NAN, 0.0, FZ, &p),
        Err(BrushError::NotFinite("kappa"))
    );
    assert_eq!(
        forces(0.0, f64::INFINITY, FZ, &p),
        Err(BrushError::NotFinite("alpha"))
    );
    assert!(matches!(
        forces(0.0, 0.1, -1.0, &p),
        Err(BrushError::NegativeLoad(_))
    ));
    assert!(matches!(
        forces(-1.5, 0.1, FZ, &p),
        Err(BrushError::KappaBelowLock(_))
    ));
    assert!(matches!(
        forces(0.0, 2.0, FZ, &p),
        Err(BrushError::AlphaBeyond90(_))
    ));
}

#[test]
fn matches_a_table_computed_by_hand_from_the_formulas() {
    // (Fz, κ, α [deg]) → (Fx, Fy, Mz), evaluated independently with σx = κ/(1+κ),
    // σy = tan α/(1+κ), λ = 1 − θσ, F = μFz(1 − λ³), t = aλ³(1−λ)/(1−λ³), Mz = −t Fy.
    let table = [
        ((4000.0, 0.05, 0.0), (2.481853254460936e3, 0.0, 0.0)),
        (
            (4000.0, 0.0, 3.0),
            (0.0, 2.668629729220838e3, -3.040041439291877e1),
        ),
        (
            (4000.0, -0.1, 4.0),
            (
                -3.706317736959188e3,
                2.591709833952422e3,
                -5.866244557493197,
            ),
        ),
        (
            (2500.0, 0.02, -2.0),
            (
                6.433538107466518e2,
                -1.123320506336066e3,
                1.184260933519355e1,
            ),
        ),
        (
            (6000.0, -0.3, 1.0),
            (-7.187843684454901e3, 4.182142606867967e2, 0.0),
        ),
        (
            (4000.0, 0.1, 10.0),
            (
                2.357025319956837e3,
                4.156071581213927e3,
                -9.633664801992025e-1,
            ),
        ),
        (
            (3000.0, -0.05, -0.7),
            (
                -1.956098964996758e3,
                -4.779889262596972e2,
                4.631019545475775,
            ),
        ),
        (
            (5000.0, 0.01, 0.5),
            (
                7.750079724688952e2,
                6.763392112520077e2,
                -1.350611224876559e1,
            ),
        ),
    ];
    let p = exercise_params();
    for ((fz, k, a), (fx, fy, mz)) in table {
        let f = forces(k, f64::to_radians(a), fz, &p).unwrap();
        let tol = |x: f64| 1e-9 * x.abs().max(1.0);
        assert!(
            (f.fx - fx).abs() < tol(fx),
            "{fz} {k} {a}: Fx {} vs {fx}",
            f.fx
        );
        assert!(
            (f.fy - fy).abs() < tol(fy),
            "{fz} {k} {a}: Fy {} vs {fy}",
            f.fy
        );
        assert!(
            (f.mz - mz).abs() < tol(mz),
            "{fz} {k} {a}: Mz {} vs {mz}",
            f.mz
        );
    }
}

#[test]
fn tyre_csv_dialects_read_to_the_same_points() {
    use vdyn::ident::tyre::Sweep;
    use vdyn::io::tyre_curve;
    let dir = crate::common::tempdir().unwrap();
    let rows = [
        (0.0, 0.0, 4000.0),
        (0.01, 1234.5, 4000.0),
        (-0.02, -2200.25, 4100.0),
    ];
    let text = |d: &str, quote: bool, bom: bool| {
        let q = |s: &str| {
            if quote {
                format!("\"{s}\"")
            } else {
                s.to_string()
            }
        };
        let mut t = String::new();
        if bom {
            t.push('\u{feff}');
        }
        t.push_str("# a comment line\n");
        t.push_str(&[q("slip"), q("Force"), q("fz")].join(d));
        t.push('\n');
        for (s, f, z) in rows {
            t.push_str(&format!("{s}{d}{f}{d}{z}\n"));
        }
        t
    };
    let read = |name: &str, body: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, body).unwrap();
        tyre_curve::read(&p, Sweep::Lateral).unwrap_or_else(|e| panic!("{name}: {e}"))
    };
    let base = read("plain.csv", text(",", false, false));
    assert_eq!(base.len(), 3);
    assert_eq!(base[1].force, 1234.5);
    for (name, body) in [
        ("excel.csv", text(",", true, true)),
        ("semicolon.csv", text(";", false, true)),
        ("tab.tsv", text("\t", true, false)),
    ] {
        let p = read(name, body);
        assert_eq!(p.len(), 3, "{name}");
        for (a, b) in p.iter().zip(&base) {
            assert_eq!((a.slip, a.force, a.fz), (b.slip, b.force, b.fz), "{name}");
        }
    }
    // A non-numeric cell is an input error naming the row.
    let p = dir.path().join("bad.csv");
    std::fs::write(&p, "slip,force,fz\n0,1,2\n0.1,x,3\n").unwrap();
    let e = tyre_curve::read(&p, Sweep::Lateral).unwrap_err();
    assert!(e.is_input() && e.to_string().contains("data row 2"), "{e}");
}
