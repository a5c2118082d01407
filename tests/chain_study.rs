//! `taut compare`, `taut sweep` and `taut robust` on a payload on a passive chain (the library
//! hybrid), each checked against a fact found by another route: the time-optimal timing is no
//! slower than the quintic under the same limits; a quasi-static sweep's tensions grow with the
//! payload's mass, and with a link's, at the slope of the virtual-work statics solved here by
//! finite differences of the cable lengths and of the centres of mass; a study whose
//! distributions have zero width reproduces the nominal run bit for bit; the chain's link keys
//! are validated like the robot file.

use nalgebra::{DMatrix, DVector, Vector2};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use taut_robot::Robot;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn taut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_taut"))
        .args(args)
        .output()
        .unwrap()
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("taut-chain-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const ROBOT: &str = "assets/robots/hybrid_3link_welded_3cable.toml";

/// The hybrid's start pose of the tests: (0.05, -0.1) m at orientation 0.
const START: [f64; 2] = [0.05, -0.1];

/// A scenario on the hybrid: a line of `length_m` from [`START`] along +X at `speed_mps`, with
/// `extra` appended.
fn scenario(d: &Path, name: &str, length_m: f64, speed_mps: f64, extra: &str) -> PathBuf {
    let text = format!(
        "name = \"{name}\"\nrobot = \"{}\"\n[path]\nkind = \"line\"\nstart_m = [{}, {}]\nend_m = [{}, {}]\n\
         orientation_rad = 0.0\n[limits]\nspeed_limit_mps = {speed_mps}\n{extra}",
        root().join(ROBOT).display(),
        START[0],
        START[1],
        START[0] + length_m,
        START[1]
    );
    let p = d.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

fn ok(out: &Output, what: &str) -> String {
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{what}: exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

#[test]
fn compare_plans_and_simulates_both_chain_timings_and_names_the_missing_ones() {
    let sc = root().join("scenarios/hybrid_line.toml");
    let out = taut(&["compare", sc.to_str().unwrap(), "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    let timings: Vec<&str> = rows.iter().map(|r| r["timing"].as_str().unwrap()).collect();
    assert_eq!(timings, ["quintic", "time-optimal", "smooth", "rate-limited"]);
    for r in &rows[..3] {
        let t = &r["timing"];
        assert!(r["error"].is_null(), "{t}: {}", r["error"]);
        assert_eq!(r["plan"]["verified"], true, "{t}");
        assert_eq!(r["plan"]["chain"]["freedom"], 3, "{t}");
        let e = r["tracking_error_max_m"].as_f64().unwrap();
        assert!(e.is_finite(), "{t}: tracking {e} m");
        assert_eq!(r["tension_min_sim_n"].as_array().unwrap().len(), 3, "{t}");
    }
    // the quintic tracks within the scenario's check (the time-optimal slacks its cables here)
    assert_eq!(rows[0]["passed"], true, "{}", rows[0]);
    // the time-optimal timing is the fastest under the limits the quintic also meets
    let tf = |r: &serde_json::Value| r["plan"]["tf_s"].as_f64().unwrap();
    assert!(
        tf(&rows[1]) <= tf(&rows[0]) * (1.0 + 1e-9),
        "time-optimal {} s, quintic {} s",
        tf(&rows[1]),
        tf(&rows[0])
    );
    // the smooth timing averages the time-optimal profile: never faster, and its cables hold
    assert!(
        tf(&rows[2]) >= tf(&rows[1]),
        "smooth {} s, time-optimal {} s",
        tf(&rows[2]),
        tf(&rows[1])
    );
    assert_eq!(rows[2]["passed"], true, "{}", rows[2]);
    for r in &rows[3..] {
        let e = r["error"].as_str().unwrap();
        assert!(r["plan"].is_null() && r["passed"].is_null(), "{r}");
        assert!(e.contains("not planned") && e.contains("rate-limited"), "{e}");
    }
    // the plan of the quintic column is `taut plan`'s
    let plan = taut(&["plan", sc.to_str().unwrap(), "--json"]);
    let plan: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
    assert_eq!(plan["tf_s"], rows[0]["plan"]["tf_s"]);
    let table = ok(&taut(&["compare", sc.to_str().unwrap()]), "compare");
    for needle in [
        "passive chain",
        "sim max joint error",
        "rate-limited: not planned",
        "peak q3 rate",
    ] {
        assert!(table.contains(needle), "{needle}: {table}");
    }
}

/// The hybrid's cable lengths and the centres of mass of its payload and of link `link` at joint
/// angles `q`, m (the chain's kinematics only: the joints, attachments and orientation).
fn geometry(r: &Robot, q: &DVector<f64>, link: usize) -> (Vec<f64>, Vector2<f64>, Vector2<f64>) {
    let chain = r.chain().unwrap().unwrap();
    let pose = chain.fk(q);
    let lengths = r
        .params
        .cables
        .iter()
        .zip(&pose.attachments)
        .map(|(c, a)| (Vector2::from(c.exit_point_m) - a).norm())
        .collect();
    let body = r.params.payload.body.as_ref().unwrap();
    let phi = pose.phi.unwrap();
    let (s, c) = phi.sin_cos();
    let com = Vector2::from(body.com_body_m);
    let payload = pose.end + Vector2::new(c * com.x - s * com.y, s * com.x + c * com.y);
    let l = &r.params.chain.as_ref().unwrap().links[link];
    let u = (pose.joints[link + 1] - pose.joints[link]).normalize();
    let n = Vector2::new(-u.y, u.x);
    let link_com = pose.joints[link] + u * l.com_m[0] + n * l.com_m[1];
    (lengths, payload, link_com)
}

/// The growth of the static tensions per kg of the payload and per kg of link `link` at the pose
/// `START`, from the principle of virtual work: `J^T dt = g . dr/dq` with `J = dL/dq` and the
/// centre of mass's `dr/dq`, both by central differences.
fn static_slopes(r: &Robot, link: usize) -> (DVector<f64>, DVector<f64>) {
    let chain = r.chain().unwrap().unwrap();
    let q = chain.ik(Vector2::from(START), Some(0.0)).unwrap();
    assert!((chain.fk(&q).end - Vector2::from(START)).norm() < 1e-9);
    let (f, m) = (q.len(), r.cable_count());
    assert_eq!(f, m, "the hybrid's tensions are unique");
    let g = Vector2::from(r.params.gravity_mps2.0);
    let h = 1e-6;
    let mut jt = DMatrix::zeros(f, m);
    let (mut gp, mut gl) = (DVector::zeros(f), DVector::zeros(f));
    for k in 0..f {
        let mut qp = q.clone();
        qp[k] += h;
        let mut qm = q.clone();
        qm[k] -= h;
        let (lp, pp, cp) = geometry(r, &qp, link);
        let (lm, pm, cm) = geometry(r, &qm, link);
        for i in 0..m {
            jt[(k, i)] = (lp[i] - lm[i]) / (2.0 * h);
        }
        // the work of gravity on a unit mass: g . dr/dq; a tension t on a cable shortening it does
        // -t dL: at rest -J^T t + M g . dr/dq = 0
        gp[k] = g.dot(&(pp - pm)) / (2.0 * h);
        gl[k] = g.dot(&(cp - cm)) / (2.0 * h);
    }
    let lu = jt.lu();
    (lu.solve(&gp).unwrap(), lu.solve(&gl).unwrap())
}

#[test]
fn a_quasi_static_sweep_grows_the_tensions_at_the_slope_of_the_statics() {
    let d = tmpdir("statics");
    // 1 mm at 1 mm/s: a quasi-static run (accelerations of order 1e-3 m/s^2)
    let sc = scenario(
        &d,
        "quasi_static",
        1e-3,
        1e-3,
        "[planner]\ntiming = \"quintic\"\n",
    );
    let r = Robot::load(&root().join(ROBOT)).unwrap();
    let m = r.cable_count();
    let (payload_slope, link_slope) = static_slopes(&r, 0);
    let m0 = r.params.payload.mass_kg;
    let l0 = r.params.chain.as_ref().unwrap().links[0].mass_kg;
    for (key, from, to, slope) in [
        ("overrides.payload_mass_kg", m0, 2.0 * m0, &payload_slope),
        ("overrides.chain.links.0.mass_kg", l0, 1.5 * l0, &link_slope),
    ] {
        let vary: taut::sweep::Vary = format!("{key}={from}..{to}:3").parse().unwrap();
        let sweep = taut::sweep::Sweep::new(&sc, vec![vary], None).unwrap();
        // each run's scenario, as the sweep makes it: its plan's tensions (the chain's inverse
        // dynamics along a quasi-static plan) and its simulated run's
        let runs: Vec<(f64, Vec<f64>, Vec<f64>)> = [from, 0.5 * (from + to), to]
            .iter()
            .map(|&x| {
                let s = sweep.scenario(&[x]).unwrap();
                let plan = s.plan_chain().unwrap();
                // the plan's tensions at its start (at rest: a quintic starts with zero acceleration)
                let chain = s.robot.chain().unwrap().unwrap();
                let (lo, hi) = (s.robot.params.limits.min_n(), s.robot.params.limits.max_n());
                let start = taut::report_chain::samples(&chain, &plan, std::iter::once(0.0), lo, hi).unwrap();
                let planned = start[0].tension_n.clone();
                let run = taut::run_body::run_any(&s, &mut taut_sim::NullRecorder).unwrap();
                let sim = (0..m)
                    .map(|i| 0.5 * (run.tension_min_n[i] + run.tension_max_n[i]))
                    .collect();
                (x, planned, sim)
            })
            .collect();
        for i in 0..m {
            let slope_of = |t: &dyn Fn(usize) -> f64| (t(2) - t(0)) / (runs[2].0 - runs[0].0);
            let planned = slope_of(&|k| runs[k].1[i]);
            let sim = slope_of(&|k| runs[k].2[i]);
            let want = slope[i];
            eprintln!(
                "{key}: cable {} slope planned {planned:.6}, simulated (middle of its range) {sim:.4}, statics \
                 {want:.6} N/kg",
                i + 1
            );
            // linear: the middle run on the line through the ends
            let mid = 0.5 * (runs[0].1[i] + runs[2].1[i]);
            assert!(
                (runs[1].1[i] - mid).abs() < 1e-6,
                "{key}: cable {} not linear",
                i + 1
            );
            assert!(
                (planned - want).abs() < 1e-6 * want.abs().max(1.0),
                "{key}: cable {} slope {planned} N/kg, statics {want} N/kg",
                i + 1
            );
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_study_of_zero_width_reproduces_the_nominal_run() {
    let d = tmpdir("robust");
    let r = Robot::load(&root().join(ROBOT)).unwrap();
    let m0 = r.params.payload.mass_kg;
    let l1 = r.params.chain.as_ref().unwrap().links[1].mass_kg;
    let extra = format!(
        "[planner]\ntiming = \"quintic\"\n[uncertainty]\npayload_mass_kg = {{ normal = [{m0}, 0.0] }}\n\
         \"chain.links.1.mass_kg\" = {{ normal = [{l1}, 0.0] }}\n"
    );
    let sc = scenario(&d, "zero_width", 0.05, 0.2, &extra);
    let run = taut(&["run", sc.to_str().unwrap(), "--json"]);
    let run: serde_json::Value = serde_json::from_str(&ok(&run, "run")).unwrap();
    let csv = d.join("samples.csv");
    let out = taut(&[
        "robust",
        sc.to_str().unwrap(),
        "--samples",
        "3",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
    ]);
    let summary: serde_json::Value = serde_json::from_str(&ok(&out, "robust")).unwrap();
    assert_eq!(summary["errors"], 0, "{summary}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    for row in &rows {
        let num = |name: &str| row[col(name)].parse::<f64>().unwrap();
        assert_eq!(num("payload_mass_kg"), m0);
        assert_eq!(num("chain.links.1.mass_kg"), l1);
        assert_eq!(
            num("tracking_error_max_m"),
            run["tracking_error_max_m"].as_f64().unwrap()
        );
        for i in 0..3 {
            assert_eq!(
                num(&format!("tension_min{}_n", i + 1)),
                run["tension_min_n"][i].as_f64().unwrap(),
                "cable {}",
                i + 1
            );
        }
    }
    // the worst sample of a chain is recorded (the chain's recording: telemetry/tests)
    let rrd = d.join("worst.rrd");
    let out = taut(&[
        "robust",
        sc.to_str().unwrap(),
        "--rrd-worst",
        rrd.to_str().unwrap(),
    ]);
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        std::fs::metadata(&rrd).is_ok_and(|m| m.len() > 0),
        "no recording of the worst sample"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn chain_link_keys_are_validated_in_the_model_and_the_plant() {
    let d = tmpdir("keys");
    let sc = scenario(&d, "keys", 0.05, 0.2, "");
    let sc = sc.to_str().unwrap();
    for (set, needles) in [
        (
            "overrides.chain.links.0.mass_kg=-1",
            &["overrides.chain.links.0.mass_kg", "finite number > 0"][..],
        ),
        (
            "plant.chain.links.2.length_m=0",
            &["plant.chain.links.2.length_m", "finite number > 0"],
        ),
        (
            "plant.chain.links.3.mass_kg=0.1",
            &["plant.chain.links.3.mass_kg", "link index 3", "3 links"],
        ),
        (
            "plant.chain.links[0].colour=1",
            &["plant.chain.links[0].colour", "com_along_m"],
        ),
        (
            "overrides.chain.links.7.inertia_kgm2=1",
            &["overrides.chain.links.7.inertia_kgm2", "link index 7"],
        ),
    ] {
        let out = taut(&["run", sc, "--set", set]);
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {e}");
        for n in needles {
            assert!(e.contains(n), "{set}: no {n:?} in {e}");
        }
    }
    // the keys of a chain mean nothing for a robot without one
    let t1 = root().join("scenarios/paper_t1_line.toml");
    for set in [
        "plant.chain.links.0.mass_kg=0.2",
        "overrides.chain.links.0.mass_kg=0.2",
    ] {
        let out = taut(&["run", t1.to_str().unwrap(), "--set", set]);
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {e}");
        assert!(e.contains("has no [chain]"), "{set}: {e}");
    }
    // a valid one runs, in either spelling
    for set in [
        "plant.chain.links[1].com_along_m=0.18",
        "overrides.chain.links.2.inertia_kgm2=1e-4",
    ] {
        let out = taut(&["run", sc, "--set", set, "--json"]);
        ok(&out, set);
    }
    let _ = std::fs::remove_dir_all(&d);
}
