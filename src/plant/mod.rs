//! The `[plant]` table: changes to the simulated machine only. The planner and the controller keep
//! the scenario's `robot` (with `[overrides]`); the world and the encoders are built from
//! `plant_robot` (default: the same file) with `[overrides]` and then `[plant]` applied.
//!
//! Every key is a scalar, so `taut sweep --vary plant.KEY=a..b:n` can vary it: a payload or arm
//! key ([`plant_keys`]), a cable key for every cable (`cable_KEY`), or for one cable by its index
//! in the robot file (`cables.I.KEY`, `0 <= I < m`; on the command line also `cables[I].KEY`).
//! [`plant_keys`] and [`CABLE_FIELDS`] are the one table of (plant key -> robot-file key(s));
//! every value is set and validated through [`RobotParams::with_scalar`] under the plant key
//! (`` `plant.payload_mass_kg` = -1: must be a finite number > 0 ``). See `docs/scenarios.md`.

use std::collections::BTreeMap;
use taut_robot::params::RobotParams;
use taut_robot::FieldError;

mod keys;

pub use keys::{cable_field, CableField, PlantKey, PlantOp, CABLE_FIELDS};
use keys::{set, ARM_KEYS};

/// `drive_coulomb_friction_nm` without a cable prefix: every drive.
const EVERY_DRIVE: PlantKey = set(
    "drive_coulomb_friction_nm",
    "N m",
    "[0, 100]",
    "cables[*].drive_coulomb_friction_nm",
    "dry (Coulomb) friction of every drive (as `cable_drive_coulomb_friction_nm`)",
);

/// The scalar keys of the `[plant]` table that are not `cables.I.FIELD`, in the order they are
/// applied: the arm and payload, then the every-cable keys (`cable_FIELD`, robot key
/// `cables[*].FIELD`).
pub fn plant_keys() -> &'static [PlantKey] {
    static KEYS: std::sync::OnceLock<Vec<PlantKey>> = std::sync::OnceLock::new();
    KEYS.get_or_init(|| {
        let mut v: Vec<PlantKey> = ARM_KEYS.to_vec();
        v.push(EVERY_DRIVE);
        for f in &CABLE_FIELDS {
            let name: &'static str = Box::leak(format!("cable_{}", f.field).into_boxed_str());
            let robot_key: &'static str = Box::leak(format!("cables[*].{}", f.robot_key).into_boxed_str());
            v.push(PlantKey {
                name,
                unit: f.unit,
                valid: f.valid,
                robot_key,
                op: f.op,
                meaning: f.meaning,
            });
        }
        v
    })
}

/// A `[plant]` entry resolved to its robot-file keys: (plant key, value, (cable, robot key) of each
/// field it sets, how).
type Keyed = (String, f64, Vec<(Option<usize>, String)>, PlantOp);

/// Why `name` is not a `[plant]` key, with the valid ones (and the spelling of an earlier
/// per-cable key).
fn unknown_reason(name: &str) -> String {
    if crate::chain_keys::is_chain_key(name) {
        return crate::chain_keys::unknown_reason("plant");
    }
    for (prefix, i) in [("cable1_", 0), ("cable2_", 1)] {
        if let Some(field) = name.strip_prefix(prefix) {
            if cable_field(field).is_some() {
                return format!(
                    "one cable's key is spelt `cables.{i}.{field}` (the robot file's cables[{i}]; indices from 0)"
                );
            }
        }
    }
    format!(
        "not a [plant] key; valid: {}, and cables.I.{{{}}} for cable index I",
        plant_keys().iter().map(|k| k.name).collect::<Vec<_>>().join(", "),
        CABLE_FIELDS
            .iter()
            .map(|f| f.field)
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The keys of a passive chain's links, `chain.links.K.FIELD` ([`crate::chain_keys`]), as plant
/// keys (`K` for any index).
pub fn link_plant_keys() -> &'static [PlantKey] {
    static KEYS: std::sync::OnceLock<Vec<PlantKey>> = std::sync::OnceLock::new();
    KEYS.get_or_init(|| {
        crate::chain_keys::LINK_FIELDS
            .iter()
            .map(|f| {
                let name: &'static str = Box::leak(format!("chain.links.K.{}", f.field).into_boxed_str());
                let robot_key: &'static str =
                    Box::leak(format!("chain.links[K].{}", f.robot_key).into_boxed_str());
                set(name, f.unit, f.valid, robot_key, f.meaning)
            })
            .collect()
    })
}

/// The plant key `name`, if it is one: a key of [`plant_keys`], `cables.I.FIELD` with a
/// per-cable field or `chain.links.K.FIELD` with a link's field (any index; the robot's cable and
/// link counts are checked when the table is applied).
pub fn plant_key(name: &str) -> Option<&'static PlantKey> {
    if let Some(k) = plant_keys().iter().find(|k| k.name == name) {
        return Some(k);
    }
    if let Some((_, f)) = crate::chain_keys::link_key(name) {
        return link_plant_keys()
            .iter()
            .find(|k| k.name.rsplit('.').next() == Some(f.field));
    }
    let (_, field) = cable_index_key(name)?;
    plant_keys()
        .iter()
        .find(|k| k.name.strip_prefix("cable_") == Some(field.field))
}

/// `cables.I.FIELD` (or `cables[I].FIELD`) -> `(I, FIELD)`.
pub fn cable_index_key(name: &str) -> Option<(usize, &'static CableField)> {
    let rest = name.strip_prefix("cables")?;
    let (index, field) = if let Some(r) = rest.strip_prefix('.') {
        r.split_once('.')?
    } else {
        let r = rest.strip_prefix('[')?;
        let (i, f) = r.split_once(']')?;
        (i, f.strip_prefix('.')?)
    };
    if index.is_empty() || index.len() > 9 || !index.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((index.parse().ok()?, cable_field(field)?))
}

/// Largest magnitude of a `[plant]` value, in its unit (far beyond any machine, yet far from
/// where `f64` arithmetic in the simulation overflows).
pub const MAX_MAGNITUDE: f64 = 1e12;
/// Smallest nonzero magnitude of a `[plant]` value, in its unit.
pub const MIN_MAGNITUDE: f64 = 1e-12;

/// The `[plant]` table as written: plant key -> value. Unknown keys are reported by
/// [`PlantSpec::apply`] with the list of valid ones. Nested tables (`cables.2.FIELD = v`,
/// `[plant.cables.2]`) are read as their dotted keys.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlantSpec(pub BTreeMap<String, f64>);

impl<'de> serde::Deserialize<'de> for PlantSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        fn walk<E: serde::de::Error>(
            prefix: &str,
            t: &toml::Table,
            depth: usize,
            out: &mut BTreeMap<String, f64>,
        ) -> Result<(), E> {
            for (k, v) in t {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                match v {
                    toml::Value::Float(x) => {
                        out.insert(key, *x);
                    }
                    toml::Value::Integer(i) => {
                        out.insert(key, *i as f64);
                    }
                    toml::Value::Table(inner) if depth < 3 => walk(&key, inner, depth + 1, out)?,
                    other => {
                        return Err(E::custom(format!(
                            "plant.{key}: expected a number, found {}",
                            other.type_str()
                        )))
                    }
                }
            }
            Ok(())
        }
        let t = toml::Table::deserialize(d)?;
        let mut out = BTreeMap::new();
        walk("", &t, 0, &mut out)?;
        Ok(PlantSpec(out))
    }
}

impl PlantSpec {
    /// Nothing set: the plant is the robot.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// `params` (the plant robot file with `[overrides]` applied) with every key of this table set,
    /// each through [`RobotParams::with_scalar`] with errors under `plant.KEY`.
    ///
    /// A per-cable key wins over a both-cable key for its cable. Keys whose validity depends on
    /// another key being set first (a centre of gravity on a link made shorter, a breakaway above a
    /// raised Coulomb level) are applied in whatever order makes them valid: every pending key is
    /// tried, the ones that fail are tried again once another one has gone in, and if none goes in
    /// the first failure (in [`plant_keys`] order) is the error.
    pub fn apply(&self, params: &RobotParams) -> Result<RobotParams, FieldError> {
        let m = params.cables.len();
        // unknown keys first, with the list of valid ones
        if let Some((name, v)) = self.0.iter().find(|(n, _)| plant_key(n).is_none()) {
            return Err(FieldError::new(format!("plant.{name}"), v, unknown_reason(name)));
        }
        // then keys the robot cannot take: an arm key without an arm, a cable index beyond m
        for (name, v) in &self.0 {
            if let Some((i, _)) = cable_index_key(name) {
                if i >= m {
                    return Err(FieldError::new(
                        format!("plant.{name}"),
                        v,
                        format!(
                            "cable index {i}, but the plant robot has {m} cables (indices 0 to {})",
                            m - 1
                        ),
                    ));
                }
            } else if crate::chain_keys::link_key(name).is_some() {
                // the chain's presence and its link count, checked as the robot file would
                crate::chain_keys::link_target(params, name, *v, &format!("plant.{name}"))?;
            } else if params.arm.is_none() && plant_key(name).is_some_and(|k| k.robot_key.starts_with("arm."))
            {
                return Err(FieldError::new(
                    format!("plant.{name}"),
                    v,
                    "is a key of the passive arm, and the plant robot has no [arm]",
                ));
            }
        }
        // one assignment per concrete robot-file key: (robot key, value, plant key), the
        // every-cable keys before the per-cable ones (which win for their cable)
        let per_cable = self
            .0
            .iter()
            .filter_map(|(name, v)| cable_index_key(name).map(|(i, f)| (name.clone(), *v, i, f)));
        let mut keyed: Vec<Keyed> = Vec::new();
        for key in plant_keys() {
            let Some(&v) = self.0.get(key.name) else {
                continue;
            };
            let cables: Vec<(Option<usize>, String)> = match key.robot_key.strip_prefix("cables[*].") {
                Some(field) => (0..m)
                    .map(|i| (Some(i), format!("cables[{i}].{field}")))
                    .collect(),
                None => vec![(None, key.robot_key.to_string())],
            };
            keyed.push((key.name.to_string(), v, cables, key.op));
        }
        for (name, v) in &self.0 {
            if crate::chain_keys::link_key(name).is_some() {
                let key = crate::chain_keys::link_target(params, name, *v, &format!("plant.{name}"))?;
                keyed.push((name.clone(), *v, vec![(None, key)], PlantOp::Set));
            }
        }
        for (name, v, i, f) in per_cable {
            keyed.push((
                name,
                v,
                vec![(Some(i), format!("cables[{i}].{}", f.robot_key))],
                f.op,
            ));
        }
        // one assignment per concrete robot-file key: (robot key, value, plant key, value written)
        let mut assign: Vec<(String, f64, String, f64)> = Vec::new();
        for (name, v, cables, op) in keyed {
            let user = format!("plant.{name}");
            if !v.is_finite() {
                return Err(FieldError::new(user, v, "must be a finite number"));
            }
            if v.abs() > MAX_MAGNITUDE || (v != 0.0 && v.abs() < MIN_MAGNITUDE) {
                let (unit, valid) = plant_key(&name).map_or(("", ""), |k| (k.unit, k.valid));
                return Err(FieldError::new(
                    user,
                    short_number(v),
                    format!(
                        "is outside what taut simulates: magnitudes from {MIN_MAGNITUDE:e} to {MAX_MAGNITUDE:e} {unit} (or 0 where \
                         the key allows it); valid: {valid}"
                    ),
                ));
            }
            for (i, robot_key) in cables {
                let value = match op {
                    PlantOp::Set => v,
                    PlantOp::Offset => {
                        let c = &params.cables[i.expect("offsets are cable keys")];
                        let axis = if robot_key.ends_with("[0]") { 0 } else { 1 };
                        c.exit_point_m[axis] + v
                    }
                };
                // a later (more specific) key replaces an earlier assignment of the same field
                assign.retain(|(k, ..)| k != &robot_key);
                assign.push((robot_key, value, user.clone(), v));
            }
        }
        let mut p = params.clone();
        let mut pending = assign;
        while !pending.is_empty() {
            let before = pending.len();
            let mut failed = Vec::new();
            let mut first_err = None;
            for (key, value, user, written) in pending {
                match p.with_scalar(&key, value, &user) {
                    Ok(q) => p = q,
                    Err(e) => {
                        first_err.get_or_insert_with(|| under_plant_key(e, &user, written));
                        failed.push((key, value, user, written));
                    }
                }
            }
            if let Some(e) = first_err {
                if failed.len() == before {
                    // no key went in: none of the remaining ones can
                    return Err(e);
                }
            }
            pending = failed;
        }
        Ok(p)
    }
}

/// A number as a message shows it: shortest form, scientific when that is long (`1e300`, not
/// 301 digits).
pub fn short_number(v: f64) -> String {
    let plain = format!("{v}");
    if plain.len() > 16 || (v != 0.0 && !(1e-4..1e6).contains(&v.abs())) {
        format!("{v:e}")
    } else {
        plain
    }
}

/// An error from setting the plant key `user` to `written`, reported under that key with the
/// value as written: a rule that involves another robot-file key (an inertia below `m zG^2`, a
/// centre of gravity beyond a link, coincident exits) names that key as the rule it breaks.
fn under_plant_key(e: FieldError, user: &str, written: f64) -> FieldError {
    let value = short_number(written);
    if e.key == user {
        return FieldError::new(user, value, e.reason);
    }
    let shown = match e.value.parse::<f64>() {
        Ok(x) => short_number(x),
        Err(_) => e.value.chars().take(60).collect(),
    };
    FieldError::new(
        user,
        value,
        format!(
            "with it the simulated robot breaks a rule of its robot file: `{}` = {shown}: {}",
            e.key, e.reason
        ),
    )
}
