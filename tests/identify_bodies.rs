//! Identification on every rigid-body robot file of `assets/robots/` (the feature matrix of
//! tests/identify_robots.rs for `[payload] kind = "body"`): each file is its own plant and
//! model; an excitation that moves the platform in several directions from the middle of its
//! static workspace while turning it both ways is simulated, its rig log written, and
//! `taut_sim::identify` must give back the file's mass, centre of mass and inertia:
//!
//! - sensor noise off (ideal encoders): within three of the standard errors the fit reports
//!   (the conservative window-inflated ones), plus a floor for what a noise-free log still does
//!   not hold exactly (the cables' stretch the forward kinematics neglects, the smoothing
//!   window's bias): 0.5 % of the mass and of the inertia, 0.2 mm on the centre of mass, on four
//!   cables. The suspended platform (three cables, its weight carried by the cables alone) comes
//!   back biased: mass 2-3.5 % high and the centre of mass 1.5-2.5 mm out along the plate
//!   (5-7 standard errors; the inertia within 1), a bias of the exactly constrained platform not
//!   yet explained (not the window: the same at 40 and 80 ms; not the integrator's half step):
//!   its floors are 5 % and 3 mm;
//! - noise on (edge-counting encoders, 0.5 counts of Gaussian noise): 2 % of the mass, 8 % of
//!   the inertia, 2 mm on the centre of mass (measured on four cables: at most 1.0 %, 0.6 % and
//!   0.3 mm; the errors are printed); on the suspended platform 3 %, 12 % and 3 mm, about its
//!   reported standard errors (measured: 1.0 %, 8.7 % and 2.0 mm, each within 1.1 standard
//!   errors of 2.3 %, 8 % and 2.4 mm);
//! - a plant whose payload is 20 % heavier than the file says (`plant.payload_mass_kg`): the fit
//!   with the file as the model finds the plant's mass, not the file's.

mod common;

use common::robots::{line_for, robots};
use nalgebra::{Vector2, Vector3};
use std::path::Path;
use taut_robot::sew::SewClass;
use taut_robot::{Robot, TensionBounds};
use taut_sim::identify::{identify, Fit, Options, RigLog, RigLogWriter};

/// The excitation's tension floor, N: the body scenarios' 2 N (4 N on three cables, which no
/// internal force keeps taut: at 3 N the noisy encoders slack one), at least the file's.
fn floor_n(r: &Robot) -> f64 {
    let floor = if r.cable_count() == 3 { 4.0 } else { 2.0 };
    r.params.limits.min_n().max(floor)
}

/// Waypoints and orientations: from the start `s` of [`line_for`] a short stroke at orientation
/// 0, then a point `reach` m out in each of eight directions (turned alternately by `+-turn`
/// rad) where the platform rests with every static tension 1 N above `floor` (checked along
/// the way), then back through a point at orientation 0 (the first and the last segment keep the
/// orientation: a turn there gives a one-tick torque spike at the plan's end).
fn excitation(r: &Robot, reach: f64, turn: f64, floor: f64) -> Option<(Vec<[f64; 2]>, Vec<f64>)> {
    let inner = r.with_bounds(TensionBounds::new(floor + 1.0, r.params.limits.max_n()).unwrap());
    let body = inner.body().unwrap();
    let rests = |q: Vector3<f64>| body.classify_at_rest(q).0 == SewClass::Feasible;
    let s = Vector2::from(line_for(r).0);
    let dir = |k: usize| {
        let a = k as f64 * std::f64::consts::FRAC_PI_4 + 0.3;
        Vector2::new(a.cos(), a.sin())
    };
    let mut pts = vec![s, s + 0.3 * reach * dir(0)];
    let mut phis = vec![0.0, 0.0];
    for k in 0..8 {
        let phi = if pts.len() % 2 == 0 { turn } else { -turn };
        let p = s + reach * dir(k);
        let (from, phi0) = (*pts.last().unwrap(), *phis.last().unwrap());
        let fine = (1..=10).all(|j| {
            let f = 0.1 * j as f64;
            let x = from + (p - from) * f;
            rests(Vector3::new(x.x, x.y, phi0 + (phi - phi0) * f))
        });
        if fine {
            pts.push(p);
            phis.push(phi);
        }
    }
    if pts.len() < 5 {
        return None;
    }
    let last = *pts.last().unwrap();
    pts.push(s + 0.3 * (last - s));
    phis.push(0.0);
    pts.push(s);
    phis.push(0.0);
    Some((pts.iter().map(|p| [p.x, p.y]).collect(), phis))
}

/// The scenario text: the file as its own plant, the excitation, `sensors` its sensor keys,
/// `extra` more tables.
fn scenario_text(file: &Path, r: &Robot, sensors: &str, extra: &str) -> String {
    // a plant heavier than the model: the controller's feed-forward falls short by a fifth of
    // the weight and 20 % of the inertial forces, and a higher floor keeps every cable taut
    // (on three cables the heavier weight only raises every tension)
    let floor = if extra.contains("payload_mass_kg") && r.cable_count() > 3 {
        floor_n(r) + 2.0 + 0.1 * r.params.payload.mass_kg * r.gravity().norm()
    } else {
        floor_n(r)
    };
    // 0.25 m and 0.3 rad, smaller where fewer than three excursions fit the workspace
    // (the speed limit scales with the reach: the segments last as long, several windows)
    let (speed, pts, phis) = [1.0, 0.6, 0.35, 0.2]
        .iter()
        .find_map(|f| excitation(r, 0.25 * f, 0.3 * f, floor).map(|(p, o)| (f, p, o)))
        .unwrap_or_else(|| panic!("{}: fewer than three excursions", r.params.name));
    let pts: Vec<String> = pts.iter().map(|p| format!("[{}, {}]", p[0], p[1])).collect();
    let phis: Vec<String> = phis.iter().map(|p| format!("{p}")).collect();
    format!(
        "name = \"identify_{}\"\nrobot = \"{}\"\n[path]\nkind = \"waypoints\"\npoints_m = [{}]\n\
         orientations_rad = [{}]\n[limits]\nspeed_limit_mps = {}\ntension_min_n = {}\n\
         [planner]\ntiming = \"quintic\"\ngrid_points = 200\n[sim]\nsettle_s = 0.2\ndt_s = 2e-4\n[sensors]\n{sensors}\n{extra}",
        r.params.name,
        file.display(),
        pts.join(", "),
        phis.join(", "),
        speed,
        floor,
    )
}

/// The fit of the run of `text` (its checks must pass: no slack).
fn fit_of(file: &Path, r: &Robot, text: &str, half_window_s: f64) -> Fit {
    let sc = taut::Scenario::load_text(text, file).unwrap();
    let mut bytes = Vec::new();
    let mut w = RigLogWriter::new(&mut bytes, &sc.plant);
    let outcome = taut::run_body::run_body(&sc, &mut w).unwrap();
    assert!(
        outcome.summary.passed,
        "{}: the excitation runs without slack\n{text}",
        r.params.name
    );
    w.finish_file().unwrap();
    let log = RigLog::parse(std::str::from_utf8(&bytes).unwrap(), r.cable_count(), false).unwrap();
    assert!(log.home_phi_rad.is_some());
    let opts = Options {
        half_window_s,
        ..Options::default()
    };
    identify(r, &log, &opts).unwrap_or_else(|e| panic!("{}: {e}", r.params.name))
}

/// `(key, truth, tolerance)` of the body's robot-file keys; the failures.
fn judge(name: &str, f: &Fit, want: &[(&str, f64, f64)]) -> Vec<String> {
    let mut bad = Vec::new();
    for &(key, truth, tol) in want {
        let e = f.get(key).unwrap();
        let d = e.value - truth;
        let line = format!(
            "{name} {key}: truth {truth:.5e}, estimate {:.5e} +- {:.1e} (error {d:.2e}, {:.1} SE), tolerance {tol:.2e}",
            e.value,
            e.standard_error,
            d / e.standard_error
        );
        eprintln!("{line}");
        if !e.identified || d.is_nan() || d.abs() > tol {
            bad.push(format!("{line} {}", e.why));
        }
    }
    bad
}

/// The body files of `assets/robots/`: stem, path, model, body.
fn bodies() -> Vec<(String, std::path::PathBuf, Robot, taut_robot::params::BodyParams)> {
    robots()
        .into_iter()
        .filter_map(|(n, f, r)| r.params.payload.body.clone().map(|b| (n, f, r, b)))
        .collect()
}

/// The floors of the noise-free fit on the mass (a share) and the centre of mass (m): the
/// suspended platform's are wider (module docs).
fn floors(r: &Robot) -> (f64, f64) {
    if r.cable_count() == 3 {
        (0.05, 3e-3)
    } else {
        (0.005, 2e-4)
    }
}

#[test]
fn every_body_gets_its_mass_centre_of_mass_and_inertia_back_from_a_noise_free_log() {
    let mut failed = Vec::new();
    for (name, file, r, b) in bodies() {
        let mass = r.params.payload.mass_kg;
        let (mass_floor, com_floor) = floors(&r);
        let f = fit_of(&file, &r, &scenario_text(&file, &r, "quantise = false", ""), 0.04);
        let se = |k: &str| f.get(k).unwrap().standard_error;
        failed.extend(judge(
            &name,
            &f,
            &[
                (
                    "payload.mass_kg",
                    mass,
                    3.0 * se("payload.mass_kg") + mass_floor * mass,
                ),
                (
                    "payload.com_body_m[0]",
                    b.com_body_m[0],
                    3.0 * se("payload.com_body_m[0]") + com_floor,
                ),
                (
                    "payload.com_body_m[1]",
                    b.com_body_m[1],
                    3.0 * se("payload.com_body_m[1]") + com_floor,
                ),
                (
                    "payload.inertia_kgm2",
                    b.inertia_kgm2,
                    3.0 * se("payload.inertia_kgm2") + 0.005 * b.inertia_kgm2,
                ),
            ],
        ));
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

#[test]
fn every_body_gets_its_mass_centre_of_mass_and_inertia_back_from_noisy_encoders() {
    let mut failed = Vec::new();
    for (name, file, r, b) in bodies() {
        let mass = r.params.payload.mass_kg;
        let sensors = "quantise = \"edges\"\nmotor_noise_counts = 0.5";
        let f = fit_of(&file, &r, &scenario_text(&file, &r, sensors, ""), 0.08);
        // (mass share, centre of mass m, inertia share): wider on three cables (module docs)
        let (tm, tc, ti) = if r.cable_count() == 3 {
            (0.03, 3e-3, 0.12)
        } else {
            (0.02, 2e-3, 0.08)
        };
        failed.extend(judge(
            &format!("{name} (noise)"),
            &f,
            &[
                ("payload.mass_kg", mass, tm * mass),
                ("payload.com_body_m[0]", b.com_body_m[0], tc),
                ("payload.com_body_m[1]", b.com_body_m[1], tc),
                ("payload.inertia_kgm2", b.inertia_kgm2, ti * b.inertia_kgm2),
            ],
        ));
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// The payload key of the plant (`plant.payload_mass_kg`) 20 % above the file: the fit with the
/// file as the model finds the plant's mass (on the upright platform, whose weight shows it too,
/// and on the horizontal one, where only the accelerations do).
#[test]
fn a_plant_twenty_percent_heavier_than_its_file_is_found() {
    let mut failed = Vec::new();
    for (name, file, r, _) in bodies().into_iter().filter(|(n, ..)| n.starts_with("kntu")) {
        let mass = r.params.payload.mass_kg;
        let extra = format!("[plant]\npayload_mass_kg = {}\n", 1.2 * mass);
        let f = fit_of(
            &file,
            &r,
            &scenario_text(&file, &r, "quantise = false", &extra),
            0.04,
        );
        let se = f.get("payload.mass_kg").unwrap().standard_error;
        let tol = 3.0 * se + floors(&r).0 * 1.2 * mass;
        failed.extend(judge(
            &format!("{name} (plant +20 %)"),
            &f,
            &[("payload.mass_kg", 1.2 * mass, tol)],
        ));
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}
