//! A scenario file with keys set: `taut run --set` (numbers, booleans and words), `taut sweep
//! --vary` and the samples of `taut robust` (numbers) all load a copy of the file with some dotted
//! keys replaced. The file itself is
//! checked first (errors point into it, with line and column); an error that only the copy has
//! names the flag and the key that caused it, never a position in the copy.

use crate::scenario::{Scenario, ScenarioError};
use std::path::{Path, PathBuf};

/// Longest dotted key accepted from the command line, characters.
pub const MAX_KEY_LEN: usize = 200;
/// Most parts of a dotted key (most numeric scenario keys have two, `table.key`; a chain link's
/// has five, `plant.chain.links.0.mass_kg`).
pub const MAX_KEY_DEPTH: usize = 5;

/// Check a dotted scenario key given with `flag` (`--set`, `--vary`): non-empty parts, at most
/// [`MAX_KEY_LEN`] characters and [`MAX_KEY_DEPTH`] parts, and not in `[uncertainty]` (which holds
/// distributions, not numbers).
pub fn check_key(flag: &str, key: &str, example: &str) -> Result<(), String> {
    let shown: String = key.chars().take(60).collect();
    let shown = if shown.len() < key.len() {
        format!("{shown}...")
    } else {
        shown
    };
    if key.len() > MAX_KEY_LEN {
        return Err(format!(
            "{flag} `{shown}`: the key has {} characters, more than {MAX_KEY_LEN}; scenario keys are `table.key`, \
             e.g. {example}",
            key.len()
        ));
    }
    let depth = key.split('.').count();
    if depth > MAX_KEY_DEPTH {
        return Err(format!(
            "{flag} `{shown}`: the key has {depth} dotted parts, more than {MAX_KEY_DEPTH}; scenario keys are \
             `table.key`, e.g. {example}"
        ));
    }
    if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
        return Err(format!(
            "{flag} `{shown}`: the key must be a dotted scenario key such as {example}"
        ));
    }
    if key.split('.').next() == Some("uncertainty") {
        return Err(format!(
            "{flag} `{shown}`: [uncertainty] holds distributions, not numbers; edit the file, or set the \
             [plant] key itself (plant.{})",
            key.split('.').nth(1).unwrap_or("KEY")
        ));
    }
    Ok(())
}

/// Set a dotted key in a TOML document, creating tables as needed. Whole numbers go in as
/// integers, which integer keys (`grid_points`, `seed`) need and float keys accept.
pub fn set_key(doc: &mut toml::Table, key: &str, value: f64) -> Result<(), String> {
    set_value(doc, key, &SetValue::Number(value))
}

/// [`set_key`] of any value of `--set`.
pub fn set_value(doc: &mut toml::Table, key: &str, value: &SetValue) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let mut t = doc;
    for p in &parts[..parts.len() - 1] {
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{p}` is not a table in the scenario"))?;
    }
    let last = parts[parts.len() - 1];
    t.insert(last.to_string(), value.toml());
    Ok(())
}

/// A value of `taut run --set KEY=V`: a number, `true`/`false`, or a word (`computed_torque`,
/// `"time-optimal"`, quoted or not).
#[derive(Debug, Clone, PartialEq)]
pub enum SetValue {
    Number(f64),
    Bool(bool),
    Text(String),
}

impl SetValue {
    /// The TOML value (a whole number as an integer).
    fn toml(&self) -> toml::Value {
        match self {
            SetValue::Number(x) if x.fract() == 0.0 && x.abs() < 9.0e15 => toml::Value::Integer(*x as i64),
            SetValue::Number(x) => toml::Value::Float(*x),
            SetValue::Bool(b) => toml::Value::Boolean(*b),
            SetValue::Text(t) => toml::Value::String(t.clone()),
        }
    }
}

/// One key set in a copy by `--set` (any [`SetValue`]), and where it came from, for messages.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub key: String,
    pub value: SetValue,
    pub origin: String,
}

impl From<&Assignment> for Setting {
    fn from(a: &Assignment) -> Self {
        Setting {
            key: a.key.clone(),
            value: SetValue::Number(a.value),
            origin: a.origin.clone(),
        }
    }
}

fn settings(sets: &[Assignment]) -> Vec<Setting> {
    sets.iter().map(Setting::from).collect()
}

/// A scenario file, checked, ready for copies with keys set.
#[derive(Debug, Clone)]
pub struct Editable {
    doc: toml::Table,
    /// The file as given (copies load as if they were this file: robot paths resolve from it).
    pub path: PathBuf,
    /// The file as it is.
    pub base: Scenario,
}

/// One key set in a copy, and where it came from (`--set plant.payload_mass_kg=2.1`), for messages.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    pub key: String,
    pub value: f64,
    pub origin: String,
}

impl Editable {
    /// Read and load the file (its own errors point into it).
    pub fn load(path: &Path) -> Result<Editable, ScenarioError> {
        Self::from_text(&crate::scenario::read(path)?, path)
    }

    /// Load a scenario's text as if it were the file at `path` (robot paths resolve from there).
    pub fn from_text(text: &str, path: &Path) -> Result<Editable, ScenarioError> {
        let base = Scenario::load_text(text, path)?;
        let doc = crate::scenario::document(text, &base.file)?;
        Ok(Editable {
            doc,
            path: path.to_path_buf(),
            base,
        })
    }

    /// The scenario's document as a TOML table (the file's keys, as parsed).
    pub fn document(&self) -> &toml::Table {
        &self.doc
    }

    /// The text of the copy with `sets` applied (the file as TOML with those keys replaced); it
    /// is not loaded: [`Editable::scenario`] checks it.
    pub fn text_with(&self, sets: &[Assignment]) -> Result<String, ScenarioError> {
        self.copy(&settings(sets))
    }

    fn copy(&self, sets: &[Setting]) -> Result<String, ScenarioError> {
        let mut doc = self.doc.clone();
        for a in sets {
            set_value(&mut doc, &a.key, &a.value).map_err(|e| self.error(a, &e))?;
        }
        toml::to_string(&doc).map_err(|e| ScenarioError::Syntax {
            file: self.base.file.clone(),
            message: format!("the copy with {} set: {e}", origins(sets)),
        })
    }

    fn error(&self, a: &Setting, reason: &str) -> ScenarioError {
        ScenarioError::Syntax {
            file: self.base.file.clone(),
            message: format!("{}: {reason}", a.origin),
        }
    }

    /// The scenario with `sets` applied. A key that is not a scenario key, or a value of the wrong
    /// type for its key, is reported under the assignment that caused it.
    pub fn scenario(&self, sets: &[Assignment]) -> Result<Scenario, ScenarioError> {
        self.scenario_set(&settings(sets))
    }

    /// [`Editable::scenario`] with keys of any type set (`taut run --set`).
    pub fn scenario_set(&self, sets: &[Setting]) -> Result<Scenario, ScenarioError> {
        let text = self.copy(sets)?;
        match Scenario::load_text(&text, &self.path) {
            Err(ScenarioError::Syntax { .. }) => Err(self.culprit(sets, &text)),
            r => r,
        }
    }

    /// The assignment whose copy alone does not parse (the file itself does), with serde's
    /// message without the copy's positions.
    fn culprit(&self, sets: &[Setting], text: &str) -> ScenarioError {
        let parse = |t: &str| toml::from_str::<crate::scenario::ScenarioFile>(t).err();
        for a in sets {
            if let Ok(text) = self.copy(std::slice::from_ref(a)) {
                if let Some(e) = parse(&text) {
                    let reason = e.message().trim_end().to_string();
                    let valid = self
                        .valid_words(a)
                        .filter(|_| !reason.contains("unknown variant"));
                    let reason = match valid {
                        Some(v) => format!("{reason}; valid values: {v}"),
                        None => reason,
                    };
                    return self.error(a, &reason);
                }
            }
        }
        ScenarioError::Syntax {
            file: self.base.file.clone(),
            message: format!(
                "{}: {}",
                origins(sets),
                parse(text)
                    .map(|e| e.message().trim_end().to_string())
                    .unwrap_or_default()
            ),
        }
    }
}

impl Editable {
    /// The words a key takes, when it takes a word (`controller.structure`: `computed_torque` or
    /// `cascaded`), from the loader's answer to a word no key takes.
    fn valid_words(&self, a: &Setting) -> Option<String> {
        let probe = Setting {
            value: SetValue::Text("\u{1}".into()),
            ..a.clone()
        };
        let text = self.copy(std::slice::from_ref(&probe)).ok()?;
        let e = toml::from_str::<crate::scenario::ScenarioFile>(&text).err()?;
        let m = e.message();
        m.contains("unknown variant")
            .then(|| m.split_once("expected ").map(|(_, v)| v.trim_end().to_string()))
            .flatten()
    }
}

/// `KEY=V` of `taut run --set`: a number, `true` or `false`, or a word (quoted or not).
pub fn parse_setting(s: &str) -> Result<Setting, String> {
    let example = "plant.payload_mass_kg";
    let shown: String = s.chars().take(80).collect();
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("--set {shown:?}: expected KEY=V, e.g. {example}=2.1"))?;
    let (k, v) = (k.trim(), v.trim());
    check_key("--set", k, example)?;
    let word = |w: &str| !w.is_empty() && w.chars().all(|c| c.is_ascii_alphanumeric() || "_-".contains(c));
    let value = match v {
        "true" => SetValue::Bool(true),
        "false" => SetValue::Bool(false),
        _ => match v.parse::<f64>() {
            Ok(x) if x.is_finite() => SetValue::Number(x),
            Ok(_) => return Err(format!("--set {k}={v}: the value is not a finite number")),
            Err(_) => match v.strip_prefix('"').and_then(|q| q.strip_suffix('"')) {
                Some(q) if !q.contains(['"', '\\']) && q.len() <= MAX_KEY_LEN => {
                    SetValue::Text(q.to_string())
                }
                None if word(v) && v.len() <= MAX_KEY_LEN => SetValue::Text(v.to_string()),
                _ => {
                    let shown: String = v.chars().take(60).collect();
                    return Err(format!(
                        "--set {k}={shown}: the value must be a finite number, true or false, or a word of \
                         letters, digits, `_` and `-` (quote it, \"...\", for other text)"
                    ));
                }
            },
        },
    };
    Ok(Setting {
        key: k.to_string(),
        value,
        origin: format!("--set {k}={v}"),
    })
}

/// `KEY=V` of `taut run --set` with a numeric `V`.
pub fn parse_set(s: &str) -> Result<Assignment, String> {
    let example = "plant.payload_mass_kg";
    let shown: String = s.chars().take(80).collect();
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("--set {shown:?}: expected KEY=V, e.g. {example}=2.1"))?;
    let k = k.trim();
    check_key("--set", k, example)?;
    let value: f64 = v
        .trim()
        .parse()
        .ok()
        .filter(|x: &f64| x.is_finite())
        .ok_or_else(|| format!("--set {k}={}: the value is not a finite number", v.trim()))?;
    Ok(Assignment {
        key: k.to_string(),
        value,
        origin: format!("--set {k}={}", v.trim()),
    })
}

/// The scenario at `path` with each `KEY=V` of `sets` written into it first (`taut run --set`,
/// the replay of a `taut robust` sample): loaded exactly like a sample of a study. A key given
/// twice is refused (which value would count is not obvious).
pub fn load_with_sets(path: &Path, sets: &[String]) -> anyhow::Result<Scenario> {
    let sets = sets
        .iter()
        .map(|s| parse_setting(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(anyhow::Error::msg)?;
    for (i, a) in sets.iter().enumerate() {
        if let Some(b) = sets[..i].iter().find(|b| b.key == a.key) {
            anyhow::bail!("{} and {}: the key `{}` is set twice", b.origin, a.origin, a.key);
        }
    }
    let file = Editable::load(path)?;
    file.scenario_set(&sets).map_err(|e| {
        // a value out of its key's range is reported by the loader under the key; name the flag
        // that set it too
        let msg = e.to_string();
        match sets.iter().find(|a| msg.contains(&format!("`{}`", a.key))) {
            Some(a) if !msg.contains(&a.origin) => anyhow::Error::from(e).context(a.origin.clone()),
            _ => e.into(),
        }
    })
}

fn origins(sets: &[Setting]) -> String {
    sets.iter()
        .map(|a| a.origin.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_bounded_and_uncertainty_is_refused() {
        let ex = "plant.payload_mass_kg";
        assert!(check_key("--set", "plant.payload_mass_kg", ex).is_ok());
        let deep = vec!["a"; 20_000].join(".");
        let e = check_key("--set", &deep, ex).unwrap_err();
        assert!(e.contains("characters") && e.len() < 400, "{e}");
        assert!(check_key("--vary", "plant.chain.links.0.mass_kg", ex).is_ok());
        let e = check_key("--vary", "a.b.c.d.e.f", ex).unwrap_err();
        assert!(e.contains("6 dotted parts"), "{e}");
        assert!(check_key("--set", "a..b", ex).unwrap_err().contains("dotted"));
        let e = check_key("--set", "uncertainty.payload_mass_kg", ex).unwrap_err();
        assert!(e.contains("plant.payload_mass_kg"), "{e}");
    }
}
