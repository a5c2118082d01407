//! One scalar of a robot file set by its dotted key, validated, with the error under the caller's
//! key: the scenario's `[overrides]`, a sweep's varied key and a `[plant]` table of scalar keys all
//! change a robot through [`RobotParams::with_scalar`], so no caller renames keys by matching
//! strings.
//!
//! Keys (robot-file spelling): `gravity_mps2[0]` / `[1]` (the components of the gravity vector),
//! `base.width_m`, `base.height_m`, `arm.base_joint_m[0]` / `[1]` and every `f64` key of `[arm]`
//! (robots with an arm), every `f64` key of `[payload]`, `limits.tension_min_n`,
//! `limits.tension_max_n`, per cable `cables[i].KEY` (`0 <= i < m`) or `cables[*].KEY` (every
//! cable), where `KEY` is `exit_point_m[0]`, `exit_point_m[1]` or any `f64` key of a `[[cables]]`
//! table ([`CABLE_KEYS`]), and per link of a passive chain `chain.links[k].KEY` (`0 <= k < n`),
//! where `KEY` is one of [`LINK_KEYS`].

use crate::field::FieldError;
use crate::params::{CableParams, RobotParams};

/// The scalar keys outside `[limits]` and `[[cables]]` ([`RobotParams::with_scalar`]).
pub const ROBOT_KEYS: &[&str] = &[
    "gravity_mps2[0]",
    "gravity_mps2[1]",
    "base.width_m",
    "base.height_m",
    "arm.base_joint_m[0]",
    "arm.base_joint_m[1]",
    "arm.link1_length_m",
    "arm.link2_length_m",
    "arm.link1_cog_m",
    "arm.link2_cog_m",
    "arm.link1_mass_kg",
    "arm.link2_mass_kg",
    "arm.elbow_encoder_mass_kg",
    "arm.link1_inertia_o_kgm2",
    "arm.link2_inertia_g_kgm2",
    "payload.mass_kg",
    "payload.disk_radius_m",
    "limits.tension_min_n",
    "limits.tension_max_n",
];

/// The scalar keys of one cable, after `cables[i].` or `cables[*].`.
pub const CABLE_KEYS: &[&str] = &[
    "exit_point_m[0]",
    "exit_point_m[1]",
    "route_length_m",
    "youngs_modulus_pa",
    "diameter_m",
    "damping_ns_per_m",
    "pulley_radius_m",
    "pulley_inertia_kgm2",
    "pulley_damping_nms",
    "motor_torque_max_nm",
    "motor_rated_torque_nm",
    "motor_rated_speed_rpm",
    "drive_coulomb_friction_nm",
    "drive_stiction_nm",
    "guide_pulley_radius_m",
    "guide_arrival_deg",
    "guide_pulley_efficiency",
];

/// The scalar keys of one link of a passive `[chain]`, after `chain.links[k].`.
pub const LINK_KEYS: &[&str] = &["length_m", "mass_kg", "com_m[0]", "com_m[1]", "inertia_kgm2"];

fn link_slot<'a>(l: &'a mut crate::chain::LinkParams, key: &str) -> Option<&'a mut f64> {
    Some(match key {
        "length_m" => &mut l.length_m,
        "mass_kg" => &mut l.mass_kg,
        "com_m[0]" => &mut l.com_m[0],
        "com_m[1]" => &mut l.com_m[1],
        "inertia_kgm2" => &mut l.inertia_kgm2,
        _ => return None,
    })
}

/// `chain.links[2].mass_kg` -> (2, `mass_kg`).
fn link_key(key: &str) -> Option<(usize, &str)> {
    let rest = key.strip_prefix("chain.links[")?;
    let (index, field) = rest.split_once("].")?;
    if index.is_empty() || index.len() > 9 || !index.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((index.parse().ok()?, field))
}

/// Set the link key `key` of the chain of `p` (`Ok(false)`: not a link key), the key the
/// validators name pushed to `set_keys`.
fn set_link(
    p: &mut RobotParams,
    key: &str,
    value: f64,
    user_key: &str,
    set_keys: &mut Vec<String>,
) -> Result<bool, FieldError> {
    let Some((k, field)) = link_key(key) else {
        return Ok(false);
    };
    let Some(chain) = p.chain.as_mut() else {
        return Err(FieldError::new(
            user_key,
            value,
            format!("`{key}` is a key of a passive [chain], and this robot has no chain"),
        ));
    };
    let n = chain.links.len();
    let Some(link) = chain.links.get_mut(k) else {
        return Err(FieldError::new(
            user_key,
            value,
            format!(
                "`{key}` names link index {k}, but the chain has {n} links (indices 0 to {})",
                n - 1
            ),
        ));
    };
    let slot = link_slot(link, field).ok_or_else(|| unknown(key, value, user_key))?;
    *slot = value;
    set_keys.push(format!("chain.links[{k}].{}", checked_key(field)));
    Ok(true)
}

/// Where `key` lives: `Ok(None)` for a key that is not a robot scalar, `Err` (why) for an `[arm]`
/// key of a robot without an arm or a point's key of a rigid-body payload.
fn robot_slot<'a>(p: &'a mut RobotParams, key: &str) -> Result<Option<&'a mut f64>, &'static str> {
    Ok(Some(match key {
        "gravity_mps2[0]" => &mut p.gravity_mps2.0[0],
        "gravity_mps2[1]" => &mut p.gravity_mps2.0[1],
        "base.width_m" => &mut p.base.width_m,
        "base.height_m" => &mut p.base.height_m,
        "payload.mass_kg" => &mut p.payload.mass_kg,
        "payload.disk_radius_m" if p.payload.body.is_some() => {
            return Err(
                "a key of a point payload, and this robot's payload is a rigid body (drawn by its outline)",
            )
        }
        "payload.disk_radius_m" => &mut p.payload.disk_radius_m,
        _ if key.starts_with("arm.") => match p.arm.as_mut() {
            Some(a) => return Ok(arm_slot(a, key)),
            None => return Err("a key of the [arm] table, and this robot has no arm"),
        },
        _ => return Ok(None),
    }))
}

fn arm_slot<'a>(a: &'a mut crate::params::ArmParams, key: &str) -> Option<&'a mut f64> {
    Some(match key {
        "arm.base_joint_m[0]" => &mut a.base_joint_m[0],
        "arm.base_joint_m[1]" => &mut a.base_joint_m[1],
        "arm.link1_length_m" => &mut a.link1_length_m,
        "arm.link2_length_m" => &mut a.link2_length_m,
        "arm.link1_cog_m" => &mut a.link1_cog_m,
        "arm.link2_cog_m" => &mut a.link2_cog_m,
        "arm.link1_mass_kg" => &mut a.link1_mass_kg,
        "arm.link2_mass_kg" => &mut a.link2_mass_kg,
        "arm.elbow_encoder_mass_kg" => &mut a.elbow_encoder_mass_kg,
        "arm.link1_inertia_o_kgm2" => &mut a.link1_inertia_o_kgm2,
        "arm.link2_inertia_g_kgm2" => &mut a.link2_inertia_g_kgm2,
        _ => return None,
    })
}

fn cable_slot<'a>(c: &'a mut CableParams, key: &str) -> Option<&'a mut f64> {
    Some(match key {
        "exit_point_m[0]" => &mut c.exit_point_m[0],
        "exit_point_m[1]" => &mut c.exit_point_m[1],
        "route_length_m" => &mut c.route_length_m,
        "youngs_modulus_pa" => &mut c.youngs_modulus_pa,
        "diameter_m" => &mut c.diameter_m,
        "damping_ns_per_m" => &mut c.damping_ns_per_m,
        "pulley_radius_m" => &mut c.pulley_radius_m,
        "pulley_inertia_kgm2" => &mut c.pulley_inertia_kgm2,
        "pulley_damping_nms" => &mut c.pulley_damping_nms,
        "motor_torque_max_nm" => &mut c.motor_torque_max_nm,
        "motor_rated_torque_nm" => &mut c.motor_rated_torque_nm,
        "motor_rated_speed_rpm" => &mut c.motor_rated_speed_rpm,
        "drive_coulomb_friction_nm" => &mut c.drive_coulomb_friction_nm,
        "drive_stiction_nm" => &mut c.drive_stiction_nm,
        "guide_pulley_radius_m" => &mut c.guide_pulley_radius_m,
        "guide_arrival_deg" => &mut c.guide_arrival_deg,
        "guide_pulley_efficiency" => &mut c.guide_pulley_efficiency,
        _ => return None,
    })
}

/// Which cables a `cables[...]` key names.
enum Cables {
    /// `cables[*]`: every cable.
    All,
    /// `cables[i]`.
    One(usize),
}

/// `cables[3].diameter_m` -> (`One(3)`, `diameter_m`); `cables[*].diameter_m` -> (`All`, ...).
fn cable_key(key: &str) -> Option<(Cables, &str)> {
    let rest = key.strip_prefix("cables[")?;
    let (index, field) = rest.split_once("].")?;
    let which = match index {
        "*" => Cables::All,
        // at most 9 digits: a cable count is small, and no index can overflow
        i if !i.is_empty() && i.len() <= 9 && i.bytes().all(|b| b.is_ascii_digit()) => {
            Cables::One(i.parse().ok()?)
        }
        _ => return None,
    };
    Some((which, field))
}

/// The key a validator names for `key`: a point's coordinate is checked as the point.
fn checked_key(key: &str) -> &str {
    key.strip_suffix("[0]")
        .or_else(|| key.strip_suffix("[1]"))
        .unwrap_or(key)
}

fn unknown(key: &str, value: f64, user_key: &str) -> FieldError {
    FieldError::new(
        user_key,
        value,
        format!(
            "`{key}` is not a scalar robot key; valid: {}, cables[i|*].{{{}}} (i a cable index from 0), or \
             chain.links[k].{{{}}} (k a link index from 0)",
            ROBOT_KEYS.join(", "),
            CABLE_KEYS.join(", "),
            LINK_KEYS.join(", ")
        ),
    )
}

impl RobotParams {
    /// These parameters with the scalar `key` (robot-file spelling, see the [module](self) doc) set
    /// to `value`, validated like a robot file. An error about the value set is reported under
    /// `user_key` (e.g. `overrides.cable_diameter_m`); an error about another key that the new
    /// value breaks (a centre of gravity beyond a shortened link, say) keeps that key.
    pub fn with_scalar(&self, key: &str, value: f64, user_key: &str) -> Result<RobotParams, FieldError> {
        let mut p = self.clone();
        let mut set_keys: Vec<String> = Vec::with_capacity(2);
        let rename = |e: FieldError, set_keys: &[String]| {
            if set_keys.iter().any(|k| k == &e.key) {
                e.with_key(user_key)
            } else {
                e
            }
        };
        match key {
            "limits.tension_min_n" => {
                p.limits = p.limits.with_min_n(value).map_err(|e| rename(e, &[key.into()]))?;
            }
            "limits.tension_max_n" => {
                p.limits = p.limits.with_max_n(value).map_err(|e| rename(e, &[key.into()]))?;
            }
            _ if set_link(&mut p, key, value, user_key, &mut set_keys)? => {}
            _ => {
                let m = p.cables.len();
                match robot_slot(&mut p, key) {
                    Err(why) => return Err(FieldError::new(user_key, value, format!("`{key}` is {why}"))),
                    Ok(Some(slot)) => {
                        *slot = value;
                        set_keys.push(checked_key(key).to_string());
                    }
                    Ok(None) => {
                        let Some((which, field)) = cable_key(key) else {
                            return Err(unknown(key, value, user_key));
                        };
                        let indices: Vec<usize> = match which {
                            Cables::All => (0..m).collect(),
                            Cables::One(i) if i < m => vec![i],
                            Cables::One(i) => {
                                return Err(FieldError::new(
                                    user_key,
                                    value,
                                    format!(
                                        "`{key}` names cable index {i}, but the robot has {m} cables (indices 0 to {})",
                                        m - 1
                                    ),
                                ))
                            }
                        };
                        for i in indices {
                            let slot = cable_slot(&mut p.cables[i], field)
                                .ok_or_else(|| unknown(key, value, user_key))?;
                            *slot = value;
                            set_keys.push(format!("cables[{i}].{}", checked_key(field)));
                        }
                    }
                }
            }
        }
        p.chain = p.chain.as_ref().map(|c| c.with_payload_of(&p));
        p.check().map_err(|e| rename(e, &set_keys))?;
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn padova() -> RobotParams {
        RobotParams::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/robots/padova_2cable.toml"
        )))
        .unwrap()
    }

    #[test]
    fn every_listed_key_sets_exactly_its_field() {
        let p = padova();
        let keys = ROBOT_KEYS.iter().map(|k| k.to_string()).chain(
            CABLE_KEYS
                .iter()
                .flat_map(|k| (0..2).map(move |i| format!("cables[{i}].{k}"))),
        );
        let before = flatten(&toml::Value::try_from(&p).unwrap());
        for key in keys {
            // the serialised file names every scalar `.` + its key
            let path = format!(".{key}");
            let old = before
                .iter()
                .find(|(k, _)| *k == path)
                .unwrap_or_else(|| panic!("{key}"))
                .1;
            // a value the validators accept: the current one, nudged up or down by 1e-6 relative
            let (up, down) = if old == 0.0 {
                (1e-6, 1e-6)
            } else {
                (old * (1.0 + 1e-6), old * (1.0 - 1e-6))
            };
            let (new, set) = match p.with_scalar(&key, up, "x") {
                Ok(set) => (up, set),
                Err(_) => (
                    down,
                    p.with_scalar(&key, down, "x")
                        .unwrap_or_else(|e| panic!("{key}: {e}")),
                ),
            };
            let after = flatten(&toml::Value::try_from(&set).unwrap());
            let changed: Vec<_> = before.iter().zip(&after).filter(|(x, y)| x != y).collect();
            assert_eq!(changed.len(), 1, "{key}: {changed:?}");
            assert_eq!(changed[0].1, &(path, new), "{key}");
        }
    }

    fn flatten(v: &toml::Value) -> Vec<(String, f64)> {
        fn walk(prefix: String, v: &toml::Value, out: &mut Vec<(String, f64)>) {
            match v {
                toml::Value::Table(t) => t.iter().for_each(|(k, v)| walk(format!("{prefix}.{k}"), v, out)),
                toml::Value::Array(a) => a
                    .iter()
                    .enumerate()
                    .for_each(|(i, v)| walk(format!("{prefix}[{i}]"), v, out)),
                toml::Value::Float(x) => out.push((prefix, *x)),
                toml::Value::Integer(x) => out.push((prefix, *x as f64)),
                _ => {}
            }
        }
        let mut out = Vec::new();
        walk(String::new(), v, &mut out);
        out
    }

    #[test]
    fn both_cables_and_errors_under_the_callers_key() {
        let p = padova();
        let q = p
            .with_scalar("cables[*].diameter_m", 0.002, "overrides.cable_diameter_m")
            .unwrap();
        assert_eq!((q.cables[0].diameter_m, q.cables[1].diameter_m), (0.002, 0.002));
        let e = p
            .with_scalar("cables[*].diameter_m", -1.0, "overrides.cable_diameter_m")
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "`overrides.cable_diameter_m` = -1: must be a finite number > 0"
        );
        let e = p
            .with_scalar("payload.mass_kg", 0.0, "plant.payload_mass_kg")
            .unwrap_err();
        assert_eq!(e.key, "plant.payload_mass_kg");
        let e = p
            .with_scalar("limits.tension_max_n", -5.0, "limits.tension_max_n")
            .unwrap_err();
        assert_eq!(e.reason, "must be a finite number > 0");
        // a coordinate is checked as its point, and reported under the caller's key
        let e = p
            .with_scalar("cables[1].exit_point_m[0]", f64::NAN, "plant.cable2_exit_x_m")
            .unwrap_err();
        assert_eq!(e.key, "plant.cable2_exit_x_m");
        // another key broken by the new value keeps its own name: the cog beyond a shorter link
        let e = p
            .with_scalar("arm.link1_length_m", 1e-3, "plant.link1_length_m")
            .unwrap_err();
        assert_eq!(e.key, "arm.link1_cog_m");
        let e = p.with_scalar("arm.colour", 1.0, "plant.colour").unwrap_err();
        assert_eq!(e.key, "plant.colour");
        assert!(p.with_scalar("cables[2].diameter_m", 1.0, "k").is_err());
        assert!(p.with_scalar("cables[0].name", 1.0, "k").is_err());
    }

    #[test]
    fn chain_link_keys_set_their_field_and_are_validated() {
        let p = RobotParams::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/robots/hybrid_3link_welded_3cable.toml"
        )))
        .unwrap();
        let n = p.chain.as_ref().unwrap().links.len();
        for k in 0..n {
            for field in LINK_KEYS {
                let key = format!("chain.links[{k}].{field}");
                let mut old = p.clone();
                let before = *link_slot(&mut old.chain.as_mut().unwrap().links[k], field).unwrap();
                let new = before * 0.99 + 1e-4;
                let mut q = p
                    .with_scalar(&key, new, "x")
                    .unwrap_or_else(|e| panic!("{key}: {e}"));
                assert_eq!(
                    *link_slot(&mut q.chain.as_mut().unwrap().links[k], field).unwrap(),
                    new,
                    "{key}"
                );
                // every other link value unchanged
                let (a, b) = (p.chain.as_ref().unwrap(), q.chain.as_ref().unwrap());
                let mut changed = 0;
                for j in 0..n {
                    for f in LINK_KEYS {
                        let mut pa = a.links[j].clone();
                        let mut pb = b.links[j].clone();
                        if link_slot(&mut pa, f) != link_slot(&mut pb, f) {
                            changed += 1;
                        }
                    }
                }
                assert_eq!(changed, 1, "{key}");
            }
        }
        let e = p
            .with_scalar("chain.links[1].mass_kg", -1.0, "plant.chain.links.1.mass_kg")
            .unwrap_err();
        assert_eq!(e.key, "plant.chain.links.1.mass_kg");
        let e = p
            .with_scalar(
                "chain.links[0].com_m[1]",
                f64::NAN,
                "overrides.chain.links.0.com_off_m",
            )
            .unwrap_err();
        assert_eq!(e.key, "overrides.chain.links.0.com_off_m");
        let e = p.with_scalar("chain.links[3].mass_kg", 1.0, "k").unwrap_err();
        assert!(e.reason.contains("3 links (indices 0 to 2)"), "{e}");
        let e = p.with_scalar("chain.links[0].colour", 1.0, "k").unwrap_err();
        assert!(e.reason.contains("chain.links[k]"), "{e}");
        let e = padova()
            .with_scalar("chain.links[0].mass_kg", 1.0, "k")
            .unwrap_err();
        assert!(e.reason.contains("has no chain"), "{e}");
    }
}
