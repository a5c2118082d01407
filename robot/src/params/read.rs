//! A robot file's text into [`RobotParams`]: the one place that knows the file's keys, their
//! types and defaults. Every mistake is reported in one run: each missing, mistyped or unknown
//! key (with the nearest valid key), then each value outside its range (from
//! [`RobotParams::problems`]), every cable's keys under their index (`cables[2].diameter_m`).
//! `[cable_defaults]` holds keys every cable inherits unless it sets them; a mistake in an
//! inherited value is reported once, under `cable_defaults.KEY`. `[chain]` is read in
//! `chain.rs` and assembled with the payload's values once the cables are read.

use super::keys::{Keys, Mistakes};
use super::{
    ArmParams, BaseParams, CableParams, ElbowBranch, Gravity, PayloadParams, RawPayload, RobotParams,
};
use crate::bounds::TensionBounds;
use crate::error::{Result, RobotError};
use crate::field::FieldError;

/// Cable keys that only mean something per cable, so `[cable_defaults]` may not give them.
const PER_CABLE: [&str; 3] = ["name", "exit_point_m", "attachment_body_m"];

const CABLE_HINT: &str = "; set it in this [[cables]] table or once for every cable in [cable_defaults]";

/// Parse and validate a robot file's text; `file` names it in errors.
pub(crate) fn read(text: &str, file: &str) -> Result<RobotParams> {
    let doc: toml::Table = toml::from_str(text).map_err(|e| RobotError::Syntax {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    let (params, inherited, mut mistakes, unset) = read_doc(doc);
    for mut e in params.problems() {
        // a key left unset because [cable_defaults] misspelt it was reported there, once
        if unset.contains(&e.key) {
            continue;
        }
        // nor are attachment points judged against a payload table that did not parse
        if e.key.ends_with(".attachment_body_m") && mistakes.iter().any(|m| m.key == "payload") {
            continue;
        }
        // nor is the determinacy of a chain whose payload joint was a stand-in
        if e.key == "chain" && mistakes.iter().any(|m| m.key.starts_with("chain.payload_joint")) {
            continue;
        }
        if let Some(d) = inherited_key(&e.key, &inherited) {
            e.key = d;
        }
        // a key already reported missing or mistyped has a stand-in value: no second message
        if !mistakes.iter().any(|m| m.key == e.key) && !mistakes.contains(&e) {
            mistakes.push(e);
        }
    }
    if mistakes.is_empty() {
        Ok(params)
    } else {
        Err(RobotError::params(file, mistakes))
    }
}

/// `cable_defaults.KEY` for `cables[i].KEY` when cable `i` inherited `KEY`.
fn inherited_key(key: &str, inherited: &[Vec<String>]) -> Option<String> {
    let rest = key.strip_prefix("cables[")?;
    let (i, field) = rest.split_once("].")?;
    let i: usize = i.parse().ok()?;
    let base = field.split('[').next()?;
    inherited
        .get(i)?
        .iter()
        .any(|k| k == base)
        .then(|| format!("cable_defaults.{field}"))
}

/// The top level and every table; returns the parameters (with stand-ins where a key was
/// missing or mistyped), each cable's inherited keys, the mistakes of form, and the cable keys left unset by a misspelt `[cable_defaults]` key.
fn read_doc(doc: toml::Table) -> (RobotParams, Vec<Vec<String>>, Mistakes, Vec<String>) {
    let mut top = Keys::new(doc, "", "a robot file");
    let name = top.string("name", "the robot's name, a string");
    let gravity = match top.value(
        "gravity_mps2",
        "m/s^2: a number g (along -Y) or a vector [g_x, g_y]",
    ) {
        Some(toml::Value::Float(g)) => Gravity([0.0, -g]),
        Some(toml::Value::Integer(g)) => Gravity([0.0, -(g as f64)]),
        Some(v) => Gravity(top.as_point(
            "gravity_mps2",
            &v,
            "a number g (along -Y, m/s^2) or a vector [g_x, g_y] of two numbers",
        )),
        None => Gravity([f64::NAN; 2]),
    };
    let base = top.table("base", "the base rectangle: width_m, height_m");
    let arm = top.table("arm", "");
    let chain = top.table("chain", "");
    let payload = top.table("payload", "the payload: mass_kg, disk_radius_m");
    let limits = top.table("limits", "the tension bounds: tension_min_n, tension_max_n");
    let defaults = top.table("cable_defaults", "");
    let cables = top.value("cables", "at least two [[cables]] tables");
    let mut mistakes = top.finish(&|k| {
        (k == "kind").then(|| {
            "robot files no longer name a kind: a robot is a payload, an optional [arm] and its \
             [[cables]]; remove the key (a file without [arm] is a point-mass payload on its cables)"
                .to_string()
        })
    });
    // a missing table was reported as such: its keys are not reported one by one
    let table = |t: Option<toml::Table>, path: &str, title: &'static str| match t {
        Some(t) => Keys::new(t, path, title),
        None => Keys::new(toml::Table::new(), path, title).quiet(),
    };
    let mut b = table(base, "base", "[base]");
    let base = BaseParams {
        width_m: b.float("width_m", "L_B, the base rectangle's extent along X, m"),
        height_m: b.float("height_m", "L_A, its extent along Y, m"),
    };
    mistakes.extend(b.finish(&|_| None));
    let arm = arm.map(|t| {
        let (a, m) = read_arm(t);
        mistakes.extend(m);
        a
    });
    let chain = chain.map(|t| {
        let (c, m) = super::chain::read_chain(t);
        mistakes.extend(m);
        c
    });
    let payload = read_payload(table(payload, "payload", "[payload]"), &mut mistakes);
    let mut l = table(limits, "limits", "[limits]");
    let (lo, hi) = (
        l.float_or("tension_min_n", 0.0),
        l.float(
            "tension_max_n",
            "the largest admissible tension of every cable, N",
        ),
    );
    mistakes.extend(l.finish(&|_| None));
    let limits = match TensionBounds::new(lo, hi) {
        Ok(b) => b,
        Err(e) => {
            if !mistakes.iter().any(|m| m.key == e.key) && !hi.is_nan() {
                mistakes.push(e);
            }
            TensionBounds::new(0.0, 1.0).expect("valid stand-in bounds")
        }
    };
    let mut defaults = defaults.unwrap_or_default();
    let (m, meant) = check_defaults(&defaults);
    mistakes.extend(m);
    // only the valid shared keys are inherited (the others were reported just now)
    let valid = cable_keys();
    defaults.retain(|k, _| valid.contains(&k) && !PER_CABLE.contains(&k));
    let mut list = Vec::new();
    let mut inherited = Vec::new();
    let mut unset = Vec::new();
    match cables {
        Some(toml::Value::Array(items)) => {
            for (i, item) in items.into_iter().enumerate() {
                let toml::Value::Table(mut t) = item else {
                    mistakes.push(FieldError::new(
                        format!("cables[{i}]"),
                        super::keys::shown(&item),
                        "must be a table: write each cable as a [[cables]] table",
                    ));
                    continue;
                };
                let mut from_defaults = Vec::new();
                for (k, v) in &defaults {
                    if !t.contains_key(k) && !PER_CABLE.contains(&k.as_str()) {
                        t.insert(k.clone(), v.clone());
                        from_defaults.push(k.clone());
                    }
                }
                let (c, m) = read_cable(t, i, from_defaults.clone());
                // a key missing because `[cable_defaults]` misspelt it was reported there, once
                for e in m {
                    let key = e.key.rsplit('.').next().unwrap_or("");
                    if e.value == "(missing)" && meant.contains(&key) {
                        unset.push(e.key);
                    } else {
                        mistakes.push(e);
                    }
                }
                list.push(c);
                inherited.push(from_defaults);
            }
        }
        Some(v) => mistakes.push(FieldError::new(
            "cables",
            super::keys::shown(&v),
            "must be an array of tables: write each cable as a [[cables]] table",
        )),
        None => {}
    }
    let mut params = RobotParams {
        name,
        gravity_mps2: gravity,
        base,
        arm,
        chain: None,
        payload,
        limits,
        cables: list,
    };
    params.chain = chain.map(|c| super::chain::assemble(c, &params, &mut mistakes));
    (params, inherited, mistakes, unset)
}

/// `[cable_defaults]`: only keys of a `[[cables]]` table that may be shared. The mistakes, and the
/// valid keys that its misspelt keys were meant to be.
fn check_defaults(defaults: &toml::Table) -> (Mistakes, Vec<&'static str>) {
    let valid = cable_keys();
    let shared: Vec<&str> = valid.iter().copied().filter(|k| !PER_CABLE.contains(k)).collect();
    let mut out = Mistakes::new();
    let mut meant = Vec::new();
    for (k, v) in defaults {
        let reason = if PER_CABLE.contains(&k.as_str()) {
            format!("`{k}` is different for every cable: set it in each [[cables]] table")
        } else if valid.contains(&k.as_str()) {
            continue;
        } else if let Some(n) = super::keys::nearest(k, &shared) {
            meant.push(n);
            format!("unknown key in [cable_defaults]; did you mean `{n}`?")
        } else {
            format!(
                "unknown key in [cable_defaults] (it takes the keys of a [[cables]] table: {})",
                shared.join(", ")
            )
        };
        out.push(FieldError::new(
            format!("cable_defaults.{k}"),
            super::keys::shown(v),
            reason,
        ));
    }
    (out, meant)
}

/// Every key a `[[cables]]` table knows, in the order they are read.
pub(crate) fn cable_keys() -> Vec<&'static str> {
    let mut k = Keys::new(toml::Table::new(), "", "");
    cable_from(&mut k, 0);
    k.known().to_vec()
}

fn read_cable(t: toml::Table, i: usize, inherited: Vec<String>) -> (CableParams, Mistakes) {
    let mut k = Keys::new(t, &format!("cables[{i}]"), "[[cables]]")
        .when_missing(CABLE_HINT)
        .inherit(inherited);
    let c = cable_from(&mut k, i);
    let mut m = k.finish(&|_| None);
    // a key that differs for every cable cannot come from [cable_defaults]: no hint there
    for e in &mut m {
        if PER_CABLE.iter().any(|p| e.key.ends_with(&format!(".{p}"))) {
            e.reason = e.reason.replace(CABLE_HINT, "");
        }
    }
    (c, m)
}

/// The keys of cable `i` (numbered from 0), with their meaning and unit for a missing key's
/// message and the defaults of the optional ones.
fn cable_from(k: &mut Keys, i: usize) -> CableParams {
    CableParams {
        name: k.string_or("name", format!("cable {}", i + 1)),
        exit_point_m: k.point(
            "exit_point_m",
            "A_i, where the cable leaves the frame towards the payload, m",
        ),
        route_length_m: k.float(
            "route_length_m",
            "the fixed run from the drive pulley to the exit, m",
        ),
        youngs_modulus_pa: k.float("youngs_modulus_pa", "E of the cable, Pa"),
        diameter_m: k.float("diameter_m", "the cable's diameter, m"),
        damping_ns_per_m: k.float("damping_ns_per_m", "c_i in tension = k e + c de/dt, N s/m"),
        pulley_radius_m: k.float("pulley_radius_m", "r_i, the drive pulley's radius, m"),
        pulley_inertia_kgm2: k.float("pulley_inertia_kgm2", "J_i, pulley, rotor and brake, kg m^2"),
        pulley_damping_nms: k.float("pulley_damping_nms", "cv_i, the drive's viscous damping, N m s"),
        motor_torque_max_nm: k.float("motor_torque_max_nm", "the motor's peak torque, N m"),
        motor_rated_torque_nm: k.float("motor_rated_torque_nm", "the motor's continuous torque, N m"),
        motor_rated_speed_rpm: k.float("motor_rated_speed_rpm", "the motor's rated speed, rpm"),
        motor_encoder_counts_per_rev: k.count("motor_encoder_counts_per_rev", "counts per revolution"),
        drive_coulomb_friction_nm: k.float_or("drive_coulomb_friction_nm", 0.0),
        drive_stiction_nm: k.float_or("drive_stiction_nm", 0.0),
        guide_pulley_radius_m: k.float_or("guide_pulley_radius_m", 0.0),
        guide_arrival_deg: k.float_or("guide_arrival_deg", -90.0),
        guide_pulley_efficiency: k.float_or("guide_pulley_efficiency", 1.0),
        attachment_body_m: k.value("attachment_body_m", "").map(|v| {
            k.as_point(
                "attachment_body_m",
                &v,
                "a point [x, y] of two numbers (m, in the body frame)",
            )
        }),
    }
}

/// `[payload]`: its keys taken one by one (unknown ones with the nearest valid key), then the
/// kind's rules ([`RawPayload::checked`]: a point's disk radius, a body's inertia, centre of mass
/// and outline, the other kind's keys refused). A stand-in where it fails.
fn read_payload(mut p: Keys, mistakes: &mut Mistakes) -> PayloadParams {
    let mass_kg = p.float("mass_kg", "M, kg");
    let mut raw = toml::Table::new();
    raw.insert(
        "mass_kg".into(),
        toml::Value::Float(if mass_kg.is_nan() { 1.0 } else { mass_kg }),
    );
    for k in [
        "kind",
        "disk_radius_m",
        "inertia_kgm2",
        "com_body_m",
        "outline_body_m",
    ] {
        if let Some(v) = p.value(k, "") {
            raw.insert(k.into(), v);
        }
    }
    mistakes.extend(p.finish(&|_| None));
    let stand_in = PayloadParams {
        mass_kg,
        disk_radius_m: 1.0,
        body: None,
    };
    let checked = toml::Value::Table(raw)
        .try_into::<RawPayload>()
        .map_err(|e| FieldError::new("payload", "(a table)", e.message().to_string()))
        .and_then(RawPayload::checked);
    match checked {
        Ok(mut payload) => {
            payload.mass_kg = mass_kg;
            payload
        }
        Err(e) => {
            if !mistakes.iter().any(|m| m.key == e.key) {
                mistakes.push(e);
            }
            stand_in
        }
    }
}

fn read_arm(t: toml::Table) -> (ArmParams, Mistakes) {
    let mut k = Keys::new(t, "arm", "[arm]");
    let base_joint_m = k.point("base_joint_m", "O, the arm's base joint, m");
    let elbow_branch = match k.value("elbow_branch", "\"positive\" or \"negative\"") {
        Some(toml::Value::String(s)) if s == "positive" => ElbowBranch::Positive,
        Some(toml::Value::String(s)) if s == "negative" => ElbowBranch::Negative,
        Some(v) => {
            k.mistake(
                "elbow_branch",
                super::keys::shown(&v),
                "must be \"positive\" (the elbow clockwise of the line from O to the payload) or \"negative\"",
            );
            ElbowBranch::Positive
        }
        None => ElbowBranch::Positive,
    };
    let a = ArmParams {
        base_joint_m,
        elbow_branch,
        link1_length_m: k.float("link1_length_m", "z1, m"),
        link2_length_m: k.float("link2_length_m", "z2, m"),
        link1_cog_m: k.float("link1_cog_m", "zG1, link 1's centre of gravity from O, m"),
        link2_cog_m: k.float("link2_cog_m", "zG2, link 2's centre of gravity from the elbow, m"),
        link1_mass_kg: k.float("link1_mass_kg", "m1, kg"),
        link2_mass_kg: k.float("link2_mass_kg", "m2, kg"),
        elbow_encoder_mass_kg: k.float("elbow_encoder_mass_kg", "m_enc2, a point mass at the elbow, kg"),
        link1_inertia_o_kgm2: k.float("link1_inertia_o_kgm2", "I1_O, link 1 about O, kg m^2"),
        link2_inertia_g_kgm2: k.float(
            "link2_inertia_g_kgm2",
            "I2_G2, link 2 about its centre of gravity, kg m^2",
        ),
        link_encoder_counts_per_rev: k.count("link_encoder_counts_per_rev", "counts per revolution"),
    };
    (a, k.finish(&|_| None))
}
