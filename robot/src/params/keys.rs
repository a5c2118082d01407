//! Reading one table of a robot file key by key: every key asked for is taken out of the table,
//! a missing or mistyped key becomes a [`FieldError`] and the reading goes on (with a stand-in
//! value that is never used), and what is left at the end is an unknown key, reported with the
//! nearest valid key. So one run reports every mistake of a file.

use crate::field::FieldError;

/// The mistakes found so far, in the order they were found.
pub(crate) type Mistakes = Vec<FieldError>;

/// One table being read. `path` is its dotted key (`""` at the top level, `arm`, `cables[2]`);
/// `inherited` are the keys that came from `[cable_defaults]` (a mistake in one is reported
/// under `cable_defaults.KEY`).
pub(crate) struct Keys {
    table: toml::Table,
    path: String,
    title: &'static str,
    /// Said after a missing key's reason (where else it may be set).
    missing_hint: &'static str,
    /// Missing keys are not mistakes (the table itself is missing, and that was reported).
    quiet: bool,
    asked: Vec<&'static str>,
    inherited: Vec<String>,
    mistakes: Mistakes,
}

/// How a value is shown in a message: short, as TOML writes it.
pub(crate) fn shown(v: &toml::Value) -> String {
    let s = match v {
        toml::Value::String(s) => format!("\"{s}\""),
        toml::Value::Table(_) => "(a table)".into(),
        other => other.to_string(),
    };
    if s.chars().count() > 60 {
        s.chars().take(60).collect::<String>() + "..."
    } else {
        s
    }
}

fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a float",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

/// The valid key nearest to `key` by edit distance, if it is near enough to be a likely typo.
pub(crate) fn nearest<'k>(key: &str, valid: &[&'k str]) -> Option<&'k str> {
    valid
        .iter()
        .map(|v| (strsim::jaro_winkler(key, v), *v))
        .filter(|(score, _)| *score > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, v)| v)
}

impl Keys {
    /// Read `table` found at `path` (`title` names it in messages: `[[cables]]`).
    pub(crate) fn new(table: toml::Table, path: &str, title: &'static str) -> Self {
        Keys {
            table,
            path: path.to_string(),
            title,
            missing_hint: "",
            quiet: false,
            asked: Vec::new(),
            inherited: Vec::new(),
            mistakes: Mistakes::new(),
        }
    }

    /// A stand-in for a missing table: its keys are read, but a missing one is no mistake.
    pub(crate) fn quiet(mut self) -> Self {
        self.quiet = true;
        self
    }

    /// What a missing key's message adds (`; or set it once in [cable_defaults]`).
    pub(crate) fn when_missing(mut self, hint: &'static str) -> Self {
        self.missing_hint = hint;
        self
    }

    /// The keys that came from `[cable_defaults]`.
    pub(crate) fn inherit(mut self, keys: Vec<String>) -> Self {
        self.inherited = keys;
        self
    }

    /// The dotted key of `k` in this table, as a message shows it.
    pub(crate) fn key(&self, k: &str) -> String {
        if self.inherited.iter().any(|i| i == k) {
            format!("cable_defaults.{k}")
        } else if self.path.is_empty() {
            k.to_string()
        } else {
            format!("{}.{k}", self.path)
        }
    }

    /// A mistake about key `k` with its value as written.
    pub(crate) fn mistake(&mut self, k: &str, value: impl std::fmt::Display, reason: impl Into<String>) {
        let e = FieldError::new(self.key(k), value, reason);
        if !self.mistakes.contains(&e) {
            self.mistakes.push(e);
        }
    }

    fn take(&mut self, k: &'static str, what: &str) -> Option<toml::Value> {
        self.asked.push(k);
        let v = self.table.remove(k);
        if v.is_none() && !what.is_empty() && !self.quiet {
            let reason = format!(
                "missing: a required key of {} ({what}){}",
                self.title, self.missing_hint
            );
            self.mistake(k, "(missing)", reason);
        }
        v
    }

    fn wrong(&mut self, k: &str, v: &toml::Value, want: &str) {
        let reason = format!("must be {want}, not {}", type_name(v));
        self.mistake(k, shown(v), reason);
    }

    /// A required number (a TOML float or integer); `what` says what it is, with its unit.
    pub(crate) fn float(&mut self, k: &'static str, what: &str) -> f64 {
        match self.take(k, what) {
            Some(v) => self.as_float(k, &v),
            None => f64::NAN,
        }
    }

    /// An optional number with its default.
    pub(crate) fn float_or(&mut self, k: &'static str, default: f64) -> f64 {
        match self.take(k, "") {
            Some(v) => self.as_float(k, &v),
            None => default,
        }
    }

    fn as_float(&mut self, k: &str, v: &toml::Value) -> f64 {
        match v {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            _ => {
                self.wrong(k, v, "a number");
                f64::NAN
            }
        }
    }

    /// A required whole number in `1 ..= u32::MAX`.
    pub(crate) fn count(&mut self, k: &'static str, what: &str) -> u32 {
        match self.take(k, what) {
            Some(toml::Value::Integer(i)) if (1..=u32::MAX as i64).contains(&i) => i as u32,
            Some(v @ toml::Value::Integer(_)) => {
                self.mistake(
                    k,
                    shown(&v),
                    format!("must be a whole number from 1 to {}", u32::MAX),
                );
                1
            }
            Some(v) => {
                self.wrong(k, &v, "a whole number (an integer, e.g. 8192)");
                1
            }
            None => 1,
        }
    }

    /// A required point `[x, y]` of two numbers.
    pub(crate) fn point(&mut self, k: &'static str, what: &str) -> [f64; 2] {
        match self.take(k, what) {
            Some(v) => self.as_point(k, &v, "a point [x, y] of two numbers"),
            None => [f64::NAN; 2],
        }
    }

    /// `v` as `[x, y]`, or a mistake that says `want`.
    pub(crate) fn as_point(&mut self, k: &str, v: &toml::Value, want: &str) -> [f64; 2] {
        let xy = v.as_array().filter(|a| a.len() == 2).and_then(|a| {
            let n = |x: &toml::Value| x.as_float().or(x.as_integer().map(|i| i as f64));
            Some([n(&a[0])?, n(&a[1])?])
        });
        xy.unwrap_or_else(|| {
            self.mistake(k, shown(v), format!("must be {want}"));
            [f64::NAN; 2]
        })
    }

    /// A required string.
    pub(crate) fn string(&mut self, k: &'static str, what: &str) -> String {
        self.string_value(k, what).unwrap_or_default()
    }

    /// An optional string.
    pub(crate) fn string_or(&mut self, k: &'static str, default: String) -> String {
        self.string_value(k, "").unwrap_or(default)
    }

    fn string_value(&mut self, k: &'static str, what: &str) -> Option<String> {
        match self.take(k, what)? {
            toml::Value::String(s) => Some(s),
            v => {
                self.wrong(k, &v, "a string in quotes");
                None
            }
        }
    }

    /// A key's raw value (for keys of several shapes); `what` as for [`Keys::float`].
    pub(crate) fn value(&mut self, k: &'static str, what: &str) -> Option<toml::Value> {
        self.take(k, what)
    }

    /// A sub-table: `Some` if present and a table (a mistake if present and not a table, or
    /// missing and `what` is not empty).
    pub(crate) fn table(&mut self, k: &'static str, what: &str) -> Option<toml::Table> {
        match self.take(k, what)? {
            toml::Value::Table(t) => Some(t),
            v => {
                self.wrong(k, &v, "a table");
                None
            }
        }
    }

    /// The keys this table knows (every key asked for so far).
    pub(crate) fn known(&self) -> &[&'static str] {
        &self.asked
    }

    /// End the table: every key not asked for is unknown (with the nearest valid key); `hint`
    /// adds a reason for a key by name (a key of another table, say).
    pub(crate) fn finish(mut self, hint: &dyn Fn(&str) -> Option<String>) -> Mistakes {
        let left: Vec<(String, toml::Value)> = std::mem::take(&mut self.table).into_iter().collect();
        for (k, v) in left {
            let reason = match (hint(&k), nearest(&k, &self.asked)) {
                (Some(h), _) => h,
                (None, Some(n)) => format!("unknown key in {}; did you mean `{n}`?", self.title),
                (None, None) => format!(
                    "unknown key in {}; valid keys: {}",
                    self.title,
                    self.asked.join(", ")
                ),
            };
            let e = FieldError::new(
                if self.path.is_empty() {
                    k.clone()
                } else {
                    format!("{}.{k}", self.path)
                },
                shown(&v),
                reason,
            );
            self.mistakes.push(e);
        }
        self.mistakes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_typo_finds_its_key_and_nonsense_finds_none() {
        let valid = ["pulley_radius_m", "pulley_inertia_kgm2", "diameter_m"];
        assert_eq!(nearest("pulley_inertia_kgm", &valid), Some("pulley_inertia_kgm2"));
        assert_eq!(nearest("pulley_raduis_m", &valid), Some("pulley_radius_m"));
        assert_eq!(nearest("colour", &valid), None);
    }

    #[test]
    fn every_mistake_of_a_table_is_kept() {
        let t: toml::Table = toml::from_str("a = \"x\"\nc = 2\nzz = 1").unwrap();
        let mut k = Keys::new(t, "cables[1]", "[[cables]]");
        assert!(k.float("a", "metres").is_nan());
        k.float("b", "metres");
        assert_eq!(k.float("c", "metres"), 2.0);
        let m = k.finish(&|_| None);
        let keys: Vec<&str> = m.iter().map(|e| e.key.as_str()).collect();
        assert_eq!(keys, ["cables[1].a", "cables[1].b", "cables[1].zz"]);
        assert!(m[1].value.contains("missing"));
    }
}
