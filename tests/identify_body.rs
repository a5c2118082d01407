//! The rigid body's identification rows against the body model's own dynamics: samples whose
//! tensions come from the mass-matrix form `M(q) qdd + h - g` of `taut_robot::body` (a second
//! formulation of the Newton-Euler rows the fit writes out in its unknowns) and whose torques
//! from the drive equation give back every parameter to rounding; a motion that does not turn
//! the body leaves its inertia unidentified with the regressor's rank, while the mass and the
//! centre of mass stay identified; the fitted robot file carries the body's values and reads
//! back.

use nalgebra::{DVector, Matrix3, Vector3};
use std::path::{Path, PathBuf};
use taut_robot::Robot;
use taut_sim::identify::body::{fit, BodySample};
use taut_sim::identify::Fit;

fn root(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// The truth for the test, unlike the file's: mass x 1.3, centre of mass (0.03, -0.02) m,
/// inertia about it 0.15 kg m^2 (the drives' below).
fn truth(robot: &Robot) -> Robot {
    let mut p = robot.params.clone();
    p.payload.mass_kg *= 1.3;
    let b = p.payload.body.as_mut().unwrap();
    b.com_body_m = [0.03, -0.02];
    b.inertia_kgm2 = 0.15;
    Robot::new(p)
}

/// A null vector of the 3 x 4 structure matrix `w` (the cofactors of its columns), unit norm.
fn null_vector(w: &nalgebra::DMatrix<f64>) -> DVector<f64> {
    let m = w.ncols();
    let v = DVector::from_fn(m, |j, _| {
        let cols: Vec<usize> = (0..m).filter(|&c| c != j).collect();
        let minor = Matrix3::from_fn(|r, c| w[(r, cols[c])]);
        if j % 2 == 0 {
            minor.determinant()
        } else {
            -minor.determinant()
        }
    });
    v.normalize()
}

/// Samples of the motion `q(t)` (turning by `turn` rad amplitude) around `centre`: tensions of
/// `truth` (plus 5 N of internal force for four cables), torques from the drive equation with
/// the drives' true parameters `(J, cv, Fc, o)`; the drives' rates from the cable lengths'
/// central differences.
fn samples(
    robot: &Robot,
    truth: &Robot,
    centre: Vector3<f64>,
    turn: f64,
    drives: &[[f64; 4]],
) -> Vec<BodySample> {
    let body = truth.body().unwrap();
    let m = robot.cable_count();
    let pose = |t: f64| {
        let (w1, w2, w3) = (3.1, 4.7, 2.3);
        let q = centre
            + Vector3::new(
                0.08 * (w1 * t).sin(),
                0.06 * (w2 * t + 0.4).sin(),
                turn * (w3 * t + 1.0).sin(),
            );
        let qd = Vector3::new(
            0.08 * w1 * (w1 * t).cos(),
            0.06 * w2 * (w2 * t + 0.4).cos(),
            turn * w3 * (w3 * t + 1.0).cos(),
        );
        let qdd = Vector3::new(
            -0.08 * w1 * w1 * (w1 * t).sin(),
            -0.06 * w2 * w2 * (w2 * t + 0.4).sin(),
            -turn * w3 * w3 * (w3 * t + 1.0).sin(),
        );
        (q, qd, qdd)
    };
    let beta = |t: f64| -> Vec<f64> {
        let l = body.lengths(pose(t).0);
        (0..m)
            .map(|i| -l[i] / robot.params.cables[i].pulley_radius_m)
            .collect()
    };
    (0..400)
        .map(|k| {
            let t = 0.01 * k as f64;
            let (q, qd, qdd) = pose(t);
            let w = body.structure_matrix(q);
            let wrench = body.required_wrench(q, qd, qdd);
            // any tensions with W T = the wrench: least squares, plus internal force
            let mut tension = w
                .clone()
                .svd(true, true)
                .solve(&DVector::from_column_slice(wrench.as_slice()), 1e-14)
                .unwrap();
            if m == 4 {
                tension += 5.0 * null_vector(&w);
            }
            let (h, b0, bp, bm) = (1e-4, beta(t), beta(t + 1e-4), beta(t - 1e-4));
            let mut s = BodySample {
                q,
                qd,
                qdd,
                betad_radps: vec![],
                betadd_radps2: vec![],
                torque_nm: vec![],
            };
            for i in 0..m {
                let (bd, bdd) = (
                    (bp[i] - bm[i]) / (2.0 * h),
                    (bp[i] - 2.0 * b0[i] + bm[i]) / (h * h),
                );
                let [j, cv, fc, o] = drives[i];
                let r = robot.params.cables[i].pulley_radius_m;
                s.betad_radps.push(bd);
                s.betadd_radps2.push(bdd);
                s.torque_nm
                    .push(j * bdd + cv * bd + fc * bd.signum() + o + r * tension[i]);
            }
            s
        })
        .collect()
}

fn drives(m: usize) -> Vec<[f64; 4]> {
    (0..m)
        .map(|i| {
            let i = i as f64;
            [
                7e-4 * (1.0 + 0.1 * i),
                5e-4 + 1e-4 * i,
                0.04 + 0.01 * i,
                0.01 * i - 0.005,
            ]
        })
        .collect()
}

fn value(f: &Fit, key: &str) -> f64 {
    let e = f.get(key).unwrap_or_else(|| panic!("{key}"));
    assert!(e.identified, "{key}: {}", e.why);
    e.value
}

const FILES: [(&str, [f64; 3]); 3] = [
    ("kntu_planar_4cable_horizontal", [0.1, -0.05, 0.0]),
    ("kntu_planar_4cable_vertical", [0.1, -0.05, 0.0]),
    ("suspended_3cable_body", [0.0, -0.2, 0.0]),
];

#[test]
fn a_turning_body_gives_back_its_mass_centre_of_mass_inertia_and_drives() {
    for (file, centre) in FILES {
        let robot = Robot::load(&root(&format!("assets/robots/{file}.toml"))).unwrap();
        let truth = truth(&robot);
        let m = robot.cable_count();
        let d = drives(m);
        let f = fit(
            &robot,
            &samples(&robot, &truth, Vector3::from(centre), 0.05, &d),
            1.0,
        )
        .unwrap();
        let tb = truth.params.payload.body.as_ref().unwrap();
        let mass = truth.params.payload.mass_kg;
        let mut want = vec![
            ("payload.mass_kg".to_string(), mass, 1e-8 * mass),
            ("payload.com_body_m[0]".into(), tb.com_body_m[0], 1e-9),
            ("payload.com_body_m[1]".into(), tb.com_body_m[1], 1e-9),
            ("payload.inertia_kgm2".into(), tb.inertia_kgm2, 1e-8),
            (
                "payload.first_moment_body_kgm[0]".into(),
                mass * tb.com_body_m[0],
                1e-9,
            ),
            (
                "payload.inertia_origin_kgm2".into(),
                tb.inertia_kgm2 + mass * (0.03f64.powi(2) + 0.02f64.powi(2)),
                1e-8,
            ),
        ];
        for (i, [j, cv, fc, o]) in d.iter().enumerate() {
            want.push((format!("cables[{i}].pulley_inertia_kgm2"), *j, 1e-9));
            want.push((format!("cables[{i}].pulley_damping_nms"), *cv, 1e-9));
            want.push((format!("cables[{i}].drive_coulomb_friction_nm"), *fc, 1e-9));
            want.push((format!("cables[{i}].torque_offset_nm"), *o, 1e-9));
        }
        for (key, v, tol) in want {
            let got = value(&f, &key);
            assert!((got - v).abs() <= tol, "{file} {key}: {got} vs {v}");
        }
        assert!(f.residual_rms_n < 1e-7, "{file}: {}", f.residual_rms_n);
        assert_eq!((f.rank, f.unknowns), (4 + 4 * m, 4 + 4 * m), "{file}");
    }
}

#[test]
fn a_body_that_does_not_turn_leaves_its_inertia_unidentified() {
    for (file, centre) in FILES {
        let robot = Robot::load(&root(&format!("assets/robots/{file}.toml"))).unwrap();
        let truth = truth(&robot);
        let m = robot.cable_count();
        let f = fit(
            &robot,
            &samples(&robot, &truth, Vector3::from(centre), 0.0, &drives(m)),
            1.0,
        )
        .unwrap();
        assert_eq!(f.rank, 3 + 4 * m, "{file}: one direction fewer");
        for key in ["payload.inertia_origin_kgm2", "payload.inertia_kgm2"] {
            let e = f.get(key).unwrap();
            assert!(!e.identified, "{file} {key}: {}", e.value);
        }
        let why = &f.get("payload.inertia_origin_kgm2").unwrap().why;
        assert!(
            why.contains("angular acceleration") && why.contains("rank"),
            "{file}: {why}"
        );
        // the first moment is still seen, through the moment needed to accelerate it
        let mass = truth.params.payload.mass_kg;
        assert!(
            (value(&f, "payload.mass_kg") - mass).abs() < 1e-8 * mass,
            "{file}"
        );
        assert!((value(&f, "payload.com_body_m[0]") - 0.03).abs() < 1e-9, "{file}");
        assert!((value(&f, "payload.com_body_m[1]") + 0.02).abs() < 1e-9, "{file}");
    }
}

#[test]
fn the_fitted_body_file_carries_the_centre_of_mass_and_the_inertia_and_reads_back() {
    let (file, centre) = FILES[1];
    let path = root(&format!("assets/robots/{file}.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    let robot = Robot::load(&path).unwrap();
    let truth = truth(&robot);
    let d = drives(robot.cable_count());
    let f = fit(
        &robot,
        &samples(&robot, &truth, Vector3::from(centre), 0.05, &d),
        1.0,
    )
    .unwrap();
    let fitted = taut_sim::identify::fitted::fitted_robot_toml(&text, &f, "test").unwrap();
    let back = Robot::from_toml_str(&fitted, "fitted").unwrap();
    let b = back.params.payload.body.as_ref().unwrap();
    assert_eq!(back.params.payload.mass_kg, value(&f, "payload.mass_kg"));
    assert_eq!(b.inertia_kgm2, value(&f, "payload.inertia_kgm2"));
    assert_eq!(
        b.com_body_m,
        [
            value(&f, "payload.com_body_m[0]"),
            value(&f, "payload.com_body_m[1]")
        ]
    );
    assert_eq!(
        back.params.cables[2].pulley_inertia_kgm2,
        value(&f, "cables[2].pulley_inertia_kgm2")
    );
    // the regressor's own unknowns are not robot-file keys
    for k in ["first_moment", "inertia_origin", "torque_offset"] {
        assert!(
            !fitted
                .lines()
                .filter(|l| !l.starts_with('#'))
                .any(|l| l.contains(k)),
            "{k}"
        );
    }
}
