//! The unit tests of `vdyn::study::eigen` (src/study/eigen.rs).

use vdyn::ident::frf_roll::FrfModel;
use vdyn::lti::Mode;
use vdyn::model::single_track::Params;
use vdyn::study::case_models::CaseModels;
use vdyn::study::eigen::*;
use vdyn::units::kmh_to_ms;

/// The committed fits of the bundled data (what Figure 2i.1 of the report shows).
fn bundled() -> Vec<CaseModels> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fits");
    ["unloaded", "loaded"]
        .iter()
        .map(|c| CaseModels::from_fit(&dir.join(format!("{c}.toml")), c).unwrap())
        .collect()
}

fn zeta_jumps(b: &[Option<Mode>]) -> Vec<(usize, f64)> {
    b.windows(2)
        .enumerate()
        .filter_map(|(i, w)| match (&w[0], &w[1]) {
            (Some(x), Some(y)) if x.oscillatory && y.oscillatory => {
                Some((i, (y.damping_ratio - x.damping_ratio).abs()))
            }
            _ => None,
        })
        .filter(|(_, d)| *d > 0.1)
        .collect()
}

#[test]
fn no_damping_ratio_jumps_by_more_than_0_1_along_a_tracked_branch() {
    // 5 km/h apart, a mode's ζ moves by a few hundredths; a jump above 0.1 between
    // neighbouring speeds is a switch to another mode (the zigzag of the slowest mode
    // picked per speed).
    let mut models = bundled();
    // Also a selected roll model: the roll model of each case's fit file.
    for m in &mut models {
        m.roll_chosen = m.roll.is_some();
    }
    let e = eigen(&models, &[50.0, 100.0, 150.0]).unwrap();
    assert!(e.curves.len() >= 4);
    let mut naive_jumps = 0;
    for c in &e.curves {
        let yaw: Vec<Option<Mode>> = c.yaw_mode.iter().cloned().map(Some).collect();
        assert_eq!(yaw.len(), c.speeds_kmh.len());
        assert!(
            zeta_jumps(&yaw).is_empty(),
            "{} {:?}: {:?}",
            c.case,
            c.model,
            zeta_jumps(&yaw)
        );
        for b in &c.branches {
            assert!(
                zeta_jumps(b).is_empty(),
                "{} {:?}: {:?}",
                c.case,
                c.model,
                zeta_jumps(b)
            );
        }
        // The slowest mode picked per speed (the figure before tracking) does switch
        // modes on a relaxation model of these data: the test can fail.
        if c.model == FrfModel::Relaxation {
            let (s0, s1, ds) = SWEEP_KMH;
            let m = models.iter().find(|m| m.case == c.case).unwrap();
            let n = ((s1 - s0) / ds).round() as usize;
            let slowest: Vec<Option<Mode>> = (0..=n)
                .map(|i| {
                    let u = kmh_to_ms(s0 + i as f64 * ds);
                    yaw_mode(&m.relaxed.state_space_relaxed(u, m.k).modes())
                })
                .collect();
            naive_jumps += zeta_jumps(&slowest).len();
        }
        // The yaw mode is oscillatory at the top of the sweep.
        assert!(c.yaw_mode.last().unwrap().oscillatory, "{c:?}");
    }
    assert!(
        naive_jumps > 0,
        "the slowest-mode pick never switches modes here"
    );
}

#[test]
fn a_real_pair_is_labelled_real_and_the_conjugates_are_listed_once() {
    // The 2-state model at 20 km/h: (tr/2)² > det for this understeering car, so the
    // yaw pair is two real eigenvalues there and a complex pair at 200 km/h.
    let p = super::test_car();
    let m = CaseModels {
        case: "t".into(),
        rigid: Params { izz: 800.0, ..p },
        relaxed: p,
        k: 2e5,
        linear_range: 4.0,
        c_cov: [[0.0; 2]; 2],
        c_source: vdyn::ident::frf_uncertainty::CSource::SmallSignal,
        roll: None,
        roll_chosen: false,
        spread: Default::default(),
        joint_rigid: None,
        joint_relaxed: None,
        roll_joint: None,
    };
    let e = eigen(&[m], &[50.0]).unwrap();
    let c = &e.curves[0];
    assert!(!c.yaw_mode[0].oscillatory && c.yaw_mode[0].im == 0.0);
    assert!(c.yaw_mode.last().unwrap().oscillatory);
    // Two branches (two real roots low, one pair high): at the top speed one of them
    // holds the pair once, the other its conjugate (None).
    assert_eq!(c.branches.len(), 2);
    let top: Vec<bool> = c
        .branches
        .iter()
        .map(|b| b.last().unwrap().is_some())
        .collect();
    assert_eq!(top.iter().filter(|x| **x).count(), 1, "{top:?}");
    assert!(c
        .branches
        .iter()
        .all(|b| b[0].as_ref().is_some_and(|m| !m.oscillatory)));
}
