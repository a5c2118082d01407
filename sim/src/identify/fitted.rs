//! The fitted robot file: the given one with the identified values replaced (`payload.mass_kg`,
//! a rigid body's or a chain's body's `payload.inertia_kgm2`, each component of a rigid body's
//! `payload.com_body_m`, and per
//! cable `pulley_inertia_kgm2`, `pulley_damping_nms`, `drive_coulomb_friction_nm`, set in each
//! `[[cables]]` table, where they override `[cable_defaults]`). Parameters the log did not
//! identify keep the given value; estimates that are not robot-file keys (a torque offset, a
//! body's first moment and inertia about its origin) are not written. The file is re-serialised (comments are not kept) under a
//! comment naming the log and listing what was replaced.

use super::Fit;

/// The fitted robot file's text, from the given file's `text`; `source` names the log.
pub fn fitted_robot_toml(text: &str, fit: &Fit, source: &str) -> Result<String, String> {
    let mut doc: toml::Table =
        toml::from_str(text).map_err(|e| format!("the robot file does not parse: {e}"))?;
    let mut replaced = Vec::new();
    for e in fit.estimates.iter().filter(|e| e.identified && file_key(&e.key)) {
        let v = toml::Value::Float(e.value);
        if let Some(key) = e.key.strip_prefix("payload.") {
            let p = doc
                .entry("payload")
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            let Some(t) = p.as_table_mut() else {
                return Err("the robot file's `payload` is not a table".into());
            };
            match key.strip_prefix("com_body_m[").and_then(|k| k.strip_suffix(']')) {
                Some(k) => {
                    let k: usize = k.parse().map_err(|_| format!("no robot-file key {}", e.key))?;
                    let c = t.entry("com_body_m").or_insert_with(|| {
                        toml::Value::Array(vec![toml::Value::Float(0.0), toml::Value::Float(0.0)])
                    });
                    let slot = c.as_array_mut().and_then(|a| a.get_mut(k)).ok_or_else(|| {
                        "the robot file's `payload.com_body_m` is not a pair [x, y]".to_string()
                    })?;
                    *slot = v;
                }
                None => {
                    t.insert(key.to_string(), v);
                }
            }
            replaced.push(e.key.clone());
            continue;
        }
        let Some((i, key)) = cable_key(&e.key) else {
            continue;
        };
        let cable = doc
            .get_mut("cables")
            .and_then(|c| c.as_array_mut())
            .and_then(|c| c.get_mut(i))
            .and_then(|c| c.as_table_mut())
            .ok_or_else(|| format!("the robot file has no cables[{i}] table"))?;
        cable.insert(key.to_string(), v);
        replaced.push(e.key.clone());
    }
    let body = toml::to_string(&doc).map_err(|e| format!("cannot write the fitted file: {e}"))?;
    let mut head = format!(
        "# Fitted by `taut identify` from {source}: {} replaced by their estimates ({}).\n",
        replaced.len(),
        replaced.join(", ")
    );
    let kept: Vec<&str> = fit
        .estimates
        .iter()
        .filter(|e| !e.identified && file_key(&e.key))
        .map(|e| e.key.as_str())
        .collect();
    if let Some(fc) = fit.friction_feedforward_nm() {
        head.push_str(&format!(
            "# For a scenario with this robot: controller.friction_compensation_nm = {fc:.4} (the smallest identified Coulomb level).\n"
        ));
    }
    if !kept.is_empty() {
        head.push_str(&format!(
            "# Not identified, kept as given: {}.\n",
            kept.join(", ")
        ));
    }
    Ok(head + &body)
}

/// `cables[I].KEY` as `(I, KEY)`.
fn cable_key(key: &str) -> Option<(usize, &str)> {
    key.strip_prefix("cables[")
        .and_then(|r| r.split_once("]."))
        .and_then(|(i, k)| i.parse::<usize>().ok().map(|i| (i, k)))
}

/// Is the estimate's `key` a robot-file key (written to the fitted file)?
fn file_key(key: &str) -> bool {
    const PAYLOAD: [&str; 4] = [
        "payload.mass_kg",
        "payload.inertia_kgm2",
        "payload.com_body_m[0]",
        "payload.com_body_m[1]",
    ];
    const CABLE: [&str; 3] = [
        "pulley_inertia_kgm2",
        "pulley_damping_nms",
        "drive_coulomb_friction_nm",
    ];
    PAYLOAD.contains(&key) || cable_key(key).is_some_and(|(_, k)| CABLE.contains(&k))
}
