//! The scenario keys of one link of a passive `[chain]`: `chain.links.K.FIELD` in `[overrides]`
//! (the model, the plan and the plant) and in `[plant]` (the simulated machine only), `K` the
//! link's index in the robot file (`chain.links[K]`, from 0; on the command line also
//! `chain.links[K].FIELD`). Each sets the robot-file key of [`LINK_FIELDS`] through
//! [`taut_robot::RobotParams::with_scalar`], validated like the robot file.

use taut_robot::params::RobotParams;
use taut_robot::FieldError;

/// One scalar of a chain link as a scenario names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LinkField {
    /// The field after `chain.links.K.`.
    pub field: &'static str,
    /// SI unit of the value.
    pub unit: &'static str,
    /// The valid range as the robot file checks it.
    pub valid: &'static str,
    /// The robot-file key within `chain.links[K]` (`with_scalar` spelling).
    pub robot_key: &'static str,
    /// What it is, for the documentation.
    pub meaning: &'static str,
}

/// The scalar keys of one link: the robot file's `[[chain.links]]` numbers (`com_m` by its two
/// coordinates).
pub const LINK_FIELDS: [LinkField; 5] = [
    LinkField {
        field: "length_m",
        unit: "m",
        valid: "finite > 0",
        robot_key: "length_m",
        meaning: "the link's length, joint to joint",
    },
    LinkField {
        field: "mass_kg",
        unit: "kg",
        valid: "finite > 0",
        robot_key: "mass_kg",
        meaning: "the link's mass",
    },
    LinkField {
        field: "com_along_m",
        unit: "m",
        valid: "finite",
        robot_key: "com_m[0]",
        meaning: "the centre of mass along the link from its proximal joint",
    },
    LinkField {
        field: "com_off_m",
        unit: "m",
        valid: "finite",
        robot_key: "com_m[1]",
        meaning: "the centre of mass off the link (counter-clockwise positive)",
    },
    LinkField {
        field: "inertia_kgm2",
        unit: "kg m^2",
        valid: "finite ≥ 0",
        robot_key: "inertia_kgm2",
        meaning: "the link's inertia about its centre of mass",
    },
];

/// `chain.links.K.FIELD` (or `chain.links[K].FIELD`) -> `(K, FIELD)`; `None` for any other key.
pub fn link_key(name: &str) -> Option<(usize, &'static LinkField)> {
    let rest = name.strip_prefix("chain.links")?;
    let (index, field) = if let Some(r) = rest.strip_prefix('.') {
        r.split_once('.')?
    } else {
        let (i, f) = rest.strip_prefix('[')?.split_once(']')?;
        (i, f.strip_prefix('.')?)
    };
    if index.is_empty() || index.len() > 9 || !index.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((
        index.parse().ok()?,
        LINK_FIELDS.iter().find(|f| f.field == field)?,
    ))
}

/// Whether `name` is meant as a chain link's key (it starts `chain.`), valid or not.
pub fn is_chain_key(name: &str) -> bool {
    name == "chain" || name.starts_with("chain.")
}

/// Why `name` (under `table`, `overrides` or `plant`) is not a link key, with the valid spelling.
pub fn unknown_reason(table: &str) -> String {
    format!(
        "not a key of a chain's link; valid: {table}.chain.links.K.{{{}}} for link index K (from 0)",
        LINK_FIELDS.iter().map(|f| f.field).collect::<Vec<_>>().join(", ")
    )
}

/// The robot-file key (`chain.links[K].FIELD`) that the link key `name` sets in `params`, errors
/// under `user` (`plant.chain.links.0.mass_kg`) with `value`: not a link key, a robot without a
/// chain and an index beyond its links are each refused with the reason.
pub fn link_target(params: &RobotParams, name: &str, value: f64, user: &str) -> Result<String, FieldError> {
    let table = user.split('.').next().unwrap_or("");
    let Some((k, f)) = link_key(name) else {
        return Err(FieldError::new(user, value, unknown_reason(table)));
    };
    let Some(chain) = &params.chain else {
        return Err(FieldError::new(
            user,
            value,
            "is a key of a passive [chain]'s link, and the robot has no [chain]",
        ));
    };
    let n = chain.links.len();
    if k >= n {
        return Err(FieldError::new(
            user,
            value,
            format!(
                "link index {k}, but the chain has {n} links (indices 0 to {})",
                n - 1
            ),
        ));
    }
    Ok(format!("chain.links[{k}].{}", f.robot_key))
}

/// `params` with the link key `name` (`chain.links.K.FIELD`) set to `value`, validated like the
/// robot file, errors under `user` ([`link_target`], then the value's range).
pub fn apply_link(
    params: &RobotParams,
    name: &str,
    value: f64,
    user: &str,
) -> Result<RobotParams, FieldError> {
    let key = link_target(params, name, value, user)?;
    params.with_scalar(&key, value, user)
}

/// The numbers of a nested table as dotted keys (`links.0.mass_kg`) with `prefix` before them;
/// anything but a number or a table is an error naming its key.
pub fn flatten(prefix: &str, t: &toml::Table, out: &mut Vec<(String, f64)>) -> Result<(), String> {
    for (k, v) in t {
        let key = format!("{prefix}.{k}");
        match v {
            toml::Value::Float(x) => out.push((key, *x)),
            toml::Value::Integer(i) => out.push((key, *i as f64)),
            toml::Value::Table(inner) if key.split('.').count() < 8 => flatten(&key, inner, out)?,
            other => return Err(format!("{key}: expected a number, found {}", other.type_str())),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_spellings_and_only_link_fields() {
        assert_eq!(
            link_key("chain.links.2.mass_kg").map(|(k, f)| (k, f.field)),
            Some((2, "mass_kg"))
        );
        assert_eq!(
            link_key("chain.links[0].com_off_m").map(|(k, f)| (k, f.robot_key)),
            Some((0, "com_m[1]"))
        );
        for bad in [
            "chain.links.x.mass_kg",
            "chain.links.0.colour",
            "chain.links..mass_kg",
            "chain.links.1234567890.mass_kg",
            "links.0.mass_kg",
        ] {
            assert!(link_key(bad).is_none(), "{bad}");
        }
    }
}
