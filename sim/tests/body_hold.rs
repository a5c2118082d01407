//! The suspended three-cable platform (`assets/robots/suspended_3cable_body.toml`) held at its
//! home pose by the pose-space controller, against two routes outside the simulation:
//!
//! - **Statics by hand.** The lines of cables 1 and 3 meet at a point; the moment about it holds
//!   cable 2 alone against the weight (`T2 = M g 0.05 / 0.1 = M g / 2` for this file), and the
//!   force balance gives cables 1 and 3. A plant heavier than the controller's model settles on
//!   the tensions of its own weight.
//! - **The closed loop linearised at rest**, written here from the file's data: the body (mass
//!   matrix, the cables' elastic and geometric stiffness, gravity), each cable's stiffness
//!   `E A / l_free` and damping, each drive pulley `J betadd + cv betad = u - r T`, the torque held
//!   over the control period (the plant discretised exactly by the matrix exponential); the
//!   controller's tick: the pose from the motor encoders' lengths, the alpha-beta observers
//!   driven by the last commanded acceleration, the law with its feedback wrench bounded in cable
//!   space (docs/model.md, section 11.2), the drives' pulley-angle loop. Its eigenvalues give each
//!   mode's frequency and decay rate.
//!
//! Measured before the bound (the feedback wrench `M a_fb` in full): the linearisation has a
//! drive-cable mode at 99.3 Hz with a damping ratio of 0.019 (the cables' own, with the
//! controller's feedback off, 0.30), which the encoders' quantisation keeps ringing (cable 2
//! between 4.8 and 14.7 N, not decaying over 3 s), and which is unstable at 2.5 kg
//! (+7.7 /s linearised; the simulation at dt 1e-5 s grew at +9.1 /s). With the bound (9.35 kg
//! for these drives) that mode decays at 127 /s (damping ratio 0.23) and the slowest mode, the
//! correction in the direction the bound clips, at 2.11 /s (1.21 Hz) for a plant 2 % heavier than
//! the model; the simulation with ideal encoders converges on the plant's statics at 2.13 /s.

mod body_common;

use body_common::load;
use nalgebra::{DMatrix, Matrix3, Vector2, Vector3};
use taut_robot::body::{cross, rotation};
use taut_robot::Robot;
use taut_sim::prelude::*;

const HOME: [f64; 3] = [0.0, -0.2, 0.0];

/// The cable-space mass bound of the feedback, as docs/model.md states it: 20 times the smallest
/// reflected drive inertia `J_i / r_i^2`, kg.
fn mass_bound_kg(robot: &Robot) -> f64 {
    20.0 * robot
        .params
        .cables
        .iter()
        .map(|c| c.pulley_inertia_kgm2 / (c.pulley_radius_m * c.pulley_radius_m))
        .fold(f64::INFINITY, f64::min)
}

/// The static tensions of a payload of `mass` kg at the pose `q`, by hand: the moment about the
/// meeting point of the lines of cables 1 and 3, then the force balance of cables 1 and 3.
fn statics_by_hand(robot: &Robot, mass: f64, q: Vector3<f64>) -> [f64; 3] {
    let g = Vector2::from(robot.params.gravity_mps2.0);
    let body = robot.params.payload.body.as_ref().unwrap();
    let (x, rot) = (q.xy(), rotation(q.z));
    let ends: Vec<(Vector2<f64>, Vector2<f64>)> = robot
        .params
        .cables
        .iter()
        .map(|c| {
            let p = x + rot * Vector2::from(c.attachment_body_m.unwrap());
            let u = (Vector2::from(c.exit_point_m) - p).normalize();
            (p, u)
        })
        .collect();
    // the meeting point of lines 1 and 3: p1 + s u1 = p3 + t u3
    let (p1, u1) = ends[0];
    let (p2, u2) = ends[1];
    let (p3, u3) = ends[2];
    let s = cross(p3 - p1, u3) / cross(u1, u3);
    let meet = p1 + s * u1;
    let weight = mass * g;
    let com = x + rot * Vector2::from(body.com_body_m);
    // moments about the meeting point: T2 (p2 - meet) x u2 + (com - meet) x weight = 0
    let t2 = -cross(com - meet, weight) / cross(p2 - meet, u2);
    // forces: T1 u1 + T3 u3 = -weight - T2 u2
    let rest = -weight - t2 * u2;
    let det = cross(u1, u3);
    [cross(rest, u3) / det, t2, cross(u1, rest) / det]
}

/// A real matrix's eigenvalues, complex.
fn eigenvalues(a: &DMatrix<f64>) -> Vec<nalgebra::Complex<f64>> {
    a.clone().complex_eigenvalues().iter().copied().collect()
}

/// The linearised closed loop at the home pose: the one-tick map of the state (plant `q, qd,
/// beta, betad`; pose observer `q^, qd^`, last commanded acceleration; pulley observers),
/// with the plant's payload `plant_mass` kg and the controller's `model_mass` kg, the
/// controller's settings `c` at period `t` s, the feedback's cable-space mass bounded at `bound`
/// kg.
fn linear_tick(
    robot: &Robot,
    plant_mass: f64,
    model_mass: f64,
    c: &ControllerConfig,
    t: f64,
    bound: f64,
) -> DMatrix<f64> {
    let n = robot.params.cables.len();
    let body = robot.params.payload.body.as_ref().unwrap();
    let g = Vector2::from(robot.params.gravity_mps2.0);
    let q0 = Vector3::from(HOME);
    let cb = Vector2::from(body.com_body_m);
    let mass_matrix = |m: f64| {
        Matrix3::new(
            m,
            0.0,
            -m * cb.y,
            0.0,
            m,
            m * cb.x,
            -m * cb.y,
            m * cb.x,
            body.inertia_kgm2 + m * cb.norm_squared(),
        )
    };
    let gravity = |q: Vector3<f64>, m: f64| {
        let cw = rotation(q.z) * cb;
        Vector3::new(m * g.x, m * g.y, m * cross(cw, g))
    };
    let wmat = |q: Vector3<f64>| {
        let mut w = DMatrix::zeros(3, n);
        for (i, cab) in robot.params.cables.iter().enumerate() {
            let r = rotation(q.z) * Vector2::from(cab.attachment_body_m.unwrap());
            let l = Vector2::from(cab.exit_point_m) - (q.xy() + r);
            let u = l.normalize();
            w[(0, i)] = u.x;
            w[(1, i)] = u.y;
            w[(2, i)] = cross(r, u);
        }
        w
    };
    let lengths = |q: Vector3<f64>| -> Vec<f64> {
        robot
            .params
            .cables
            .iter()
            .map(|cab| {
                let r = rotation(q.z) * Vector2::from(cab.attachment_body_m.unwrap());
                (Vector2::from(cab.exit_point_m) - (q.xy() + r)).norm()
            })
            .collect()
    };
    let tensions = |q: Vector3<f64>, m: f64| -> DMatrix<f64> {
        let rhs = DMatrix::from_column_slice(3, 1, (-gravity(q, m)).as_slice());
        wmat(q).lu().solve(&rhs).unwrap()
    };
    let w = wmat(q0);
    let t_plant = tensions(q0, plant_mass);
    let t_model = tensions(q0, model_mass);
    let len = lengths(q0);
    let cab = &robot.params.cables;
    let ea: Vec<f64> = cab.iter().map(|k| k.axial_rigidity_n()).collect();
    let h = 1e-7;
    // the plant's stiffness from geometry and gravity at the plant's tensions (held fixed), and
    // the controller's static-tension slope dT/dq (its model at a = 0)
    let mut kg = DMatrix::zeros(3, 3);
    let mut kc = DMatrix::zeros(3, 3);
    for j in 0..3 {
        let mut d = Vector3::zeros();
        d[j] = h;
        let f = |q: Vector3<f64>| {
            let v = &wmat(q) * &t_plant;
            Vector3::new(v[0], v[1], v[2]) + gravity(q, plant_mass)
        };
        kg.set_column(
            j,
            &DMatrix::from_column_slice(3, 1, ((f(q0 + d) - f(q0 - d)) / (2.0 * h)).as_slice()).column(0),
        );
        let dt = (tensions(q0 + d, model_mass) - tensions(q0 - d, model_mass)) / (2.0 * h);
        kc.set_column(j, &dt.column(0));
    }
    let mp = mass_matrix(plant_mass);
    let mp = DMatrix::from_column_slice(3, 3, mp.as_slice());
    let mp_inv = mp.clone().try_inverse().unwrap();
    let mc = DMatrix::from_column_slice(3, 3, mass_matrix(model_mass).as_slice());

    // plant x = [q, qd, beta, betad]
    let np = 6 + 2 * n;
    let (iq, iqd, ib, ibd) = (0, 3, 6, 6 + n);
    let mut a = DMatrix::zeros(np, np);
    let mut b = DMatrix::zeros(np, n);
    for k in 0..3 {
        a[(iq + k, iqd + k)] = 1.0;
    }
    for i in 0..n {
        a[(ib + i, ibd + i)] = 1.0;
    }
    // tension perturbation: k (-w_i . dq + r dbeta) + c (-w_i . dqd + r dbetad), with the
    // stiffness EA / l_free changing with the free length l0 - r beta
    let mut tq = DMatrix::zeros(n, 3);
    let mut tqd = DMatrix::zeros(n, 3);
    let mut tb = DMatrix::zeros(n, n);
    let mut tbd = DMatrix::zeros(n, n);
    for i in 0..n {
        let free = (len[i] + cab[i].route_length_m) / (1.0 + t_plant[i] / ea[i]);
        let k = ea[i] / free;
        let (r, cd) = (cab[i].pulley_radius_m, cab[i].damping_ns_per_m);
        for j in 0..3 {
            tq[(i, j)] = -k * w[(j, i)];
            tqd[(i, j)] = -cd * w[(j, i)];
        }
        tb[(i, i)] = k * r + t_plant[i] * r / free;
        tbd[(i, i)] = cd * r;
    }
    let blk = |a: &mut DMatrix<f64>, r0: usize, c0: usize, m: &DMatrix<f64>| {
        a.view_mut((r0, c0), (m.nrows(), m.ncols())).copy_from(m);
    };
    blk(&mut a, iqd, iq, &(&mp_inv * (&w * &tq + &kg)));
    blk(&mut a, iqd, iqd, &(&mp_inv * &w * &tqd));
    blk(&mut a, iqd, ib, &(&mp_inv * &w * &tb));
    blk(&mut a, iqd, ibd, &(&mp_inv * &w * &tbd));
    for i in 0..n {
        let (r, j_p) = (cab[i].pulley_radius_m, cab[i].pulley_inertia_kgm2);
        for j in 0..3 {
            a[(ibd + i, iq + j)] = -r / j_p * tq[(i, j)];
            a[(ibd + i, iqd + j)] = -r / j_p * tqd[(i, j)];
        }
        for j in 0..n {
            a[(ibd + i, ib + j)] = -r / j_p * tb[(i, j)];
            a[(ibd + i, ibd + j)] = -r / j_p * tbd[(i, j)];
        }
        a[(ibd + i, ibd + i)] -= cab[i].pulley_damping_nms / j_p;
        b[(ibd + i, i)] = 1.0 / j_p;
    }
    // zero-order hold: exp([[A, B], [0, 0]] T)
    let mut aug = DMatrix::zeros(np + n, np + n);
    blk(&mut aug, 0, 0, &(&a * t));
    blk(&mut aug, 0, np, &(&b * t));
    let e = aug.exp();
    let phi = e.view((0, 0), (np, np)).clone_owned();
    let gam = e.view((0, np), (np, n)).clone_owned();

    // the controller's states after the plant's: q^ (3), qd^ (3), a_prev (3), beta^ (n), betad^ (n)
    let s = np + 9 + 2 * n;
    let (ixh, ivh, ia, ibh, ibdh) = (np, np + 3, np + 6, np + 9, np + 9 + n);
    let id = DMatrix::<f64>::identity(s, s);
    let rows = |r0: usize, k: usize| id.rows(r0, k).clone_owned();
    let observer = |w: f64| {
        let p = (-w * t).exp();
        (1.0 - p * p, (1.0 - p) * (1.0 - p))
    };
    let (al, be) = observer(c.observer_bandwidth_rad_per_s);
    let (alp, bep) = observer(c.pulley_observer_bandwidth_rad_per_s);
    // the pose from the encoders: the lengths l0 - r beta - route + T l_free / EA move by
    // -r (1 + T / EA) dbeta, and -W^T dq = dl
    let mut dl = DMatrix::zeros(n, n);
    for i in 0..n {
        dl[(i, i)] = cab[i].pulley_radius_m * (1.0 + t_model[i] / ea[i]);
    }
    let wt_inv = w.transpose().try_inverse().unwrap();
    let y = &wt_inv * &dl * rows(ib, n);
    let xp = rows(ixh, 3) + rows(ivh, 3) * t + rows(ia, 3) * (0.5 * t * t);
    let vp = rows(ivh, 3) + rows(ia, 3) * t;
    let innov = &y - &xp;
    let xh = &xp + &innov * al;
    let vh = &vp + &innov * (be / t);
    let bm = rows(ib, n);
    let bpp = rows(ibh, n) + rows(ibdh, n) * t;
    let inb = &bm - &bpp;
    let bh = &bpp + &inb * alp;
    let bdh = rows(ibdh, n) + &inb * (bep / t);
    let acc = &vh * (-c.kd_per_s) - &xh * c.kp_per_s2;
    // the feedback's tensions: the cable-space mass W^-1 M W^-T, its eigenvalues bounded
    let w_inv = w.clone().try_inverse().unwrap();
    let m_cable = &w_inv * &mc * w_inv.transpose();
    let eig = m_cable.symmetric_eigen();
    let clipped = eig.eigenvalues.map(|v| v.min(bound));
    let m_bounded = &eig.eigenvectors * DMatrix::from_diagonal(&clipped) * eig.eigenvectors.transpose();
    let tc = &m_bounded * w.transpose() * &acc + &kc * &xh;
    let mut u = DMatrix::zeros(n, s);
    for i in 0..n {
        let (r, free0) = (cab[i].pulley_radius_m, len[i] + cab[i].route_length_m);
        let den = 1.0 + t_model[i] / ea[i];
        let dbeta_r = free0 / (ea[i] * den * den) / r;
        let row = tc.row(i) * (r + c.pulley_kp_nm_per_rad * dbeta_r)
            - bm.row(i) * c.pulley_kp_nm_per_rad
            - bdh.row(i) * c.pulley_kd_nms_per_rad;
        u.set_row(i, &row);
    }
    let mut next = DMatrix::zeros(s, s);
    blk(&mut next, 0, 0, &(&phi * id.rows(0, np) + &gam * &u));
    blk(&mut next, ixh, 0, &xh);
    blk(&mut next, ivh, 0, &vh);
    blk(&mut next, ia, 0, &acc);
    blk(&mut next, ibh, 0, &bh);
    blk(&mut next, ibdh, 0, &bdh);
    next
}

/// The modes of a tick map of period `t`: (decay rate `-Re s`, 1/s; frequency, Hz), the slowest
/// decay first.
fn modes(tick: &DMatrix<f64>, t: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = eigenvalues(tick)
        .into_iter()
        .filter(|z| z.norm() > 1e-9 && z.im >= 0.0)
        .map(|z| {
            let s = z.ln() / t;
            (-s.re, s.im / (2.0 * std::f64::consts::PI))
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// The platform held at home for `settle_s`: the plant's payload `plant_mass`, the controller's
/// model `model_mass` kg, encoders quantised or ideal; the samples.
fn hold(plant_mass: f64, model_mass: f64, quantise: bool, settle_s: f64) -> (RunResult, Vec<TickSample>) {
    let robot = load("suspended_3cable_body");
    let (plant, model) = (
        robot.with_payload_mass(plant_mass),
        robot.with_payload_mass(model_mass),
    );
    let mut cfg = RunTables::default();
    cfg.sim.settle_s = settle_s;
    cfg.sensors.quantise = if quantise { Quantise::Round } else { Quantise::Off };
    let cfg = cfg.validate().unwrap();
    let mut rec = MemoryRecorder::new();
    let hold = Hold {
        x_m: Vector2::new(HOME[0], HOME[1]),
    };
    let r = simulate_plant(&plant, &model, &hold, &cfg, &mut rec).unwrap();
    (r, rec.samples)
}

#[test]
fn the_linearised_loop_has_every_mode_damped_within_the_bound_and_the_ringing_without_it() {
    let robot = load("suspended_3cable_body");
    let c = ControllerConfig::default();
    let t = 1.0 / SimConfig::default().control_rate_hz;
    let bound = mass_bound_kg(&robot);
    let fast = |m: &[(f64, f64)]| {
        *m.iter()
            .filter(|x| x.1 > 50.0)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap()
    };
    for mass in [2.0, 2.5, 3.0] {
        let unbounded = modes(&linear_tick(&robot, mass, mass, &c, t, f64::INFINITY), t);
        let bounded = modes(&linear_tick(&robot, mass, mass, &c, t, bound), t);
        let (f0, f1) = (fast(&unbounded), fast(&bounded));
        println!(
            "{mass} kg: unbounded drive-cable mode {:.2} Hz decaying at {:.2} /s (slowest {:.2} /s); \
             bounded at {bound:.3} kg: {:.2} Hz at {:.2} /s, slowest {:.2} /s at {:.2} Hz",
            f0.1, f0.0, unbounded[0].0, f1.1, f1.0, bounded[0].0, bounded[0].1
        );
        // without the bound the drive-cable mode is the least damped: barely at 2 kg, growing above
        assert!(f0.0 < 20.0, "{mass} kg: {f0:?}");
        if mass > 2.0 {
            assert!(f0.0 < 0.0, "{mass} kg: {f0:?}");
        }
        // with it, that mode keeps most of the cables' damping, and every mode decays
        let zeta = f1.0 / f1.0.hypot(2.0 * std::f64::consts::PI * f1.1);
        assert!(zeta > 0.2, "{mass} kg: damping ratio {zeta:.3}");
        assert!(bounded[0].0 > 1.0, "{mass} kg: slowest {:?}", bounded[0]);
    }
    // the KNTU platforms' cable-space mass stays below the bound at home: their law is unchanged
    for name in ["kntu_planar_4cable_vertical", "kntu_planar_4cable_horizontal"] {
        let r = load(name);
        let body = r.body().unwrap();
        let w = body.structure_matrix(Vector3::zeros());
        let pinv = w.transpose() * (&w * w.transpose()).try_inverse().unwrap();
        let m = DMatrix::from_column_slice(3, 3, body.mass_matrix(0.0).as_slice());
        let mc = &pinv * m * pinv.transpose();
        let top = mc.symmetric_eigenvalues().max();
        println!(
            "{name}: largest cable-space mass {top:.3} kg, bound {:.3} kg",
            mass_bound_kg(&r)
        );
        assert!(top < mass_bound_kg(&r));
    }
}

/// Numbers in scientific notation, for the printout.
fn sci(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>().join(" ")
}

/// The largest `|T_i - statics_i|` of each window of `window_s` from `from_s` on, with the
/// window's middle time.
fn deviation_envelope(
    samples: &[TickSample],
    statics: &[f64; 3],
    from_s: f64,
    window_s: f64,
) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for s in samples.iter().filter(|s| s.time_s >= from_s) {
        let k = ((s.time_s - from_s) / window_s).floor() as usize;
        let dev = (0..3)
            .map(|i| (s.tension_n[i] - statics[i]).abs())
            .fold(0.0, f64::max);
        if out.len() <= k {
            out.resize(k + 1, (0.0, 0.0));
        }
        out[k] = (from_s + (k as f64 + 0.5) * window_s, out[k].1.max(dev));
    }
    out
}

/// The true pose of a sample.
fn pose(s: &TickSample) -> Vector3<f64> {
    Vector3::new(s.true_x_m.x, s.true_x_m.y, s.orientation_rad.unwrap())
}

/// The decay rate of an envelope, 1/s: the least-squares slope of its logarithm, negated.
fn decay_rate(env: &[(f64, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> = env
        .iter()
        .filter(|e| e.1 > 1e-12)
        .map(|e| (e.0, e.1.ln()))
        .collect();
    let k = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (sxx, sxy) = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 * p.0, a.1 + p.0 * p.1));
    -(k * sxy - sx * sy) / (k * sxx - sx * sx)
}

#[test]
fn the_held_platform_settles_on_the_hand_statics_with_the_decay_its_linearisation_predicts() {
    let robot = load("suspended_3cable_body");
    let home = Vector3::from(HOME);
    // the file's own statement: T2 = M g / 2
    let per_kg = statics_by_hand(&robot, 1.0, home);
    assert!((per_kg[1] - 9.81 / 2.0).abs() < 1e-12, "{per_kg:?}");
    let c = ControllerConfig::default();
    let t = 1.0 / SimConfig::default().control_rate_hz;
    // quantised encoders, a plant 2 % heavier than the model (the start's mismatch excites the
    // loop), the library's payload and heavier ones: no slack, and the tensions stay within 3 % of
    // the weight of the plant's statics at its final pose (measured: at most 0.52 N; without the
    // bound the library's payload rang by 4.9 N and the heavier ones diverged)
    for model in [2.0, 2.5, 3.0] {
        let plant = 1.02 * model;
        let (r, samples) = hold(plant, model, true, 3.0);
        let statics = statics_by_hand(&robot, plant, pose(samples.last().unwrap()));
        let env = deviation_envelope(&samples, &statics, 0.5, 0.5);
        let worst = env.iter().map(|e| e.1).fold(0.0, f64::max);
        println!(
            "plant {plant:.2} kg, model {model} kg, quantised: statics {statics:.4?} N, |T - statics| per 0.5 s \
             from 0.5 s {:.3?} N, tensions {:.3?}..{:.3?} N",
            env.iter().map(|e| e.1).collect::<Vec<_>>(),
            r.tension_min_n,
            r.tension_max_n
        );
        assert!(r.slack_events.is_empty(), "{model} kg: slack");
        assert!(
            worst < 0.03 * plant * 9.81,
            "{model} kg: {worst:.3} N off the statics"
        );
    }
    // ideal encoders: the tensions converge on the plant's own statics, as fast as the slowest
    // mode of the linearised loop decays
    let (plant, model) = (2.04, 2.0);
    let (_, samples) = hold(plant, model, false, 3.0);
    let statics = statics_by_hand(&robot, plant, pose(samples.last().unwrap()));
    let last = samples.last().unwrap();
    let end: Vec<f64> = (0..3).map(|i| last.tension_n[i] - statics[i]).collect();
    let env = deviation_envelope(&samples, &statics, 0.5, 0.25);
    let lin = modes(
        &linear_tick(&robot, plant, model, &c, t, mass_bound_kg(&robot)),
        t,
    );
    let decay = decay_rate(&env[..env.len() - 2]);
    println!(
        "plant {plant} kg, model {model} kg, ideal encoders: end - statics {} N, envelope {}, \
         decay {decay:.3} /s; linearised slowest modes (1/s, Hz) {:.3?}",
        sci(&end),
        sci(&env.iter().map(|e| e.1).collect::<Vec<_>>()),
        &lin[..4]
    );
    assert!(end.iter().all(|e| e.abs() < 1e-3 * statics[1]), "{end:?}");
    let predicted = lin[0].0;
    assert!(
        (decay - predicted).abs() < 0.25 * predicted,
        "decay {decay:.3} /s against the linearisation's {predicted:.3} /s"
    );
}
