//! The partial result of a shard (`taut robust --shard K/N --out PART`) and its merge: the
//! study's identity (with a digest of the files it was run on), the shard's slice and its raw
//! records. A part is checked number by number against what it claims before anything is sized
//! from it, and parts merge only when they are slices of one study that together hold every
//! sample exactly once.

use super::MAX_SAMPLES;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::Path;

/// The format version this taut writes and reads.
pub const PART_FORMAT: u32 = 2;

/// Largest partial result read, bytes (a record is at most about 450 bytes, and a study has at most
/// [`MAX_SAMPLES`] of them).
pub const MAX_PART_BYTES: u64 = 512 << 20;

/// Longest message kept for a sample that could not run, characters.
pub const MAX_ERROR_CHARS: usize = 300;

/// Numbers of a partial result as strings in Rust's shortest round-trip form, read back with
/// `str::parse` (exact): a JSON number read by serde_json can be one ulp off, and a merged
/// study must give the unsharded summary bit for bit.
mod exact {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    fn text(x: f64) -> String {
        format!("{x:?}")
    }
    fn num<E: serde::de::Error>(s: &str) -> Result<f64, E> {
        s.parse().map_err(|_| E::custom(format!("{s:?} is not a number")))
    }
    pub mod vec {
        use super::*;
        pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
            v.iter().map(|&x| text(x)).collect::<Vec<_>>().serialize(s)
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
            Vec::<String>::deserialize(d)?.iter().map(|x| num(x)).collect()
        }
    }
    pub mod opt {
        use super::*;
        pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
            v.map(text).serialize(s)
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
            Option::<String>::deserialize(d)?.map(|x| num(&x)).transpose()
        }
    }
    pub mod opt_vec {
        use super::*;
        pub fn serialize<S: Serializer>(v: &Option<Vec<f64>>, s: S) -> Result<S::Ok, S::Error> {
            v.as_ref()
                .map(|p| p.iter().map(|x| text(*x)).collect::<Vec<_>>())
                .serialize(s)
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
            match Option::<Vec<String>>::deserialize(d)? {
                None => Ok(None),
                Some(v) => v
                    .iter()
                    .map(|x| num(x))
                    .collect::<Result<Vec<f64>, _>>()
                    .map(Some),
            }
        }
    }
}

/// What one sample gave: the raw record that shards write and `merge` reads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// The sample's index k in `0..samples`.
    pub index: usize,
    /// Its parameter values, in sorted key order.
    #[serde(with = "exact::vec")]
    pub params: Vec<f64>,
    /// Minimum simulated tension of each cable, N (none if the sample could not run).
    #[serde(with = "exact::opt_vec")]
    pub tension_min_n: Option<Vec<f64>>,
    /// Whether each cable went slack.
    pub slack: Vec<bool>,
    #[serde(with = "exact::opt")]
    pub tracking_error_max_m: Option<f64>,
    /// A rigid body's largest orientation error, rad (none for a point payload, or if the
    /// sample could not run).
    #[serde(default, with = "exact::opt")]
    pub orientation_error_max_rad: Option<f64>,
    /// Why the sample could not run.
    pub error: Option<String>,
    /// The scenario's checks judged on the sample, by name: whether each passed (none if the
    /// sample could not run).
    #[serde(default)]
    pub checks: std::collections::BTreeMap<String, bool>,
}

impl Record {
    /// `Err(why)` unless the record is one a study writes: `keys` finite parameters, and either
    /// finite results (a tracking error >= 0) or an error message, not both.
    fn check(&self, keys: usize) -> Result<(), String> {
        if self.params.len() != keys {
            return Err(format!(
                "has {} parameter values for the study's {keys} keys",
                self.params.len()
            ));
        }
        if let Some(v) = self.params.iter().find(|v| !v.is_finite()) {
            return Err(format!("has the parameter value {v}: must be finite"));
        }
        match (&self.error, &self.tension_min_n, self.tracking_error_max_m) {
            (None, Some(t), Some(e)) => {
                if t.len() != self.slack.len() {
                    return Err(format!(
                        "has {} minimum tensions and {} slack flags: one of each per cable",
                        t.len(),
                        self.slack.len()
                    ));
                }
                if let Some(v) = t.iter().find(|v| !v.is_finite()) {
                    return Err(format!("has the minimum tension {v}: must be finite"));
                }
                if !(e.is_finite() && e >= 0.0) {
                    return Err(format!("has the tracking error {e}: must be finite and >= 0"));
                }
                Ok(())
            }
            (Some(m), None, None) if self.slack.iter().all(|s| !s) && self.checks.is_empty() => {
                if m.chars().count() > MAX_ERROR_CHARS {
                    return Err(format!(
                        "has an error message longer than {MAX_ERROR_CHARS} characters"
                    ));
                }
                Ok(())
            }
            _ => Err("must hold either results (tensions and tracking error) or an error message".into()),
        }
    }
}

/// A sample's error message cut to [`MAX_ERROR_CHARS`].
pub fn short_error(m: String) -> String {
    if m.chars().count() <= MAX_ERROR_CHARS {
        m
    } else {
        m.chars().take(MAX_ERROR_CHARS - 3).collect::<String>() + "..."
    }
}

/// What identifies a study: a shard's records merge only with the same study's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Meta {
    /// Scenario name.
    pub scenario: String,
    /// The scenario file as given on the command line (shown in the summary; not part of the
    /// identity: `./s.toml` and `/abs/s.toml` are the same study).
    pub file: String,
    /// SHA-256 (hex) of the contents of the scenario file, its robot file and its plant robot
    /// file ([`digest`]).
    pub digest: String,
    pub seed: u64,
    pub samples: usize,
    /// The uncertain `[plant]` keys, sorted.
    pub keys: Vec<String>,
    /// The scenario's `checks.slack_probability_max`, the study's verdict.
    #[serde(with = "exact::opt")]
    pub slack_probability_max: Option<f64>,
    /// `--allow-sample-errors`: samples that could not run do not fail the study.
    pub allow_sample_errors: bool,
}

impl Meta {
    /// Whether `other` describes the same study (everything but the spelling of the file).
    pub fn same_study(&self, other: &Meta) -> bool {
        Meta {
            file: other.file.clone(),
            ..self.clone()
        } == *other
    }

    fn check(&self) -> Result<(), String> {
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            return Err(format!(
                "samples = {}: must be between 1 and {MAX_SAMPLES}",
                self.samples
            ));
        }
        if self.keys.is_empty() {
            return Err("names no uncertain keys".into());
        }
        if let Some(k) = self.keys.iter().find(|k| crate::plant::plant_key(k).is_none()) {
            return Err(format!("names the key `{k}`, which is not a [plant] key"));
        }
        if self.keys.windows(2).any(|w| w[0] >= w[1]) {
            return Err("its keys are not sorted and distinct".into());
        }
        if !(self.digest.len() == 64 && self.digest.bytes().all(|b| b.is_ascii_hexdigit())) {
            return Err("has no valid digest of the scenario's files".into());
        }
        if let Some(p) = self.slack_probability_max {
            if !(p > 0.0 && p <= 1.0) {
                return Err(format!("slack_probability_max = {p}: must be in (0, 1]"));
            }
        }
        Ok(())
    }
}

/// SHA-256 of the scenario file at `path` and the robot files it names (`robot`, `plant_robot`),
/// each preceded by its length: a study's identity is what its files say, not where they are.
pub fn digest(path: &Path) -> Result<String, String> {
    let mut files = vec![path.to_path_buf()];
    files.extend(crate::input::scenario_parts(path).into_iter().map(|(_, p)| p));
    let mut h = Sha256::new();
    for f in &files {
        let text = crate::input::read_text(f, crate::input::MAX_TEXT_BYTES)
            .map_err(|e| format!("{}: {e}", f.display()))?;
        h.update((text.len() as u64).to_le_bytes());
        h.update(text.as_bytes());
    }
    Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// A shard's output: the study's identity, its slice and its raw records.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Partial {
    pub taut_robust_partial: u32,
    pub meta: Meta,
    /// `[K, N]`.
    pub shard: [usize; 2],
    pub records: Vec<Record>,
}

impl Partial {
    /// The slice of the study this part claims, if its shard numbers are possible.
    pub fn range(&self) -> Result<std::ops::Range<usize>, String> {
        let [k, n] = self.shard;
        if !(1 <= k && k <= n && n <= self.meta.samples) {
            return Err(format!(
                "shard [{k}, {n}] is impossible for {} samples (need 1 <= K <= N <= samples)",
                self.meta.samples
            ));
        }
        Ok(crate::sweep::Shard { k, n }.range(self.meta.samples))
    }

    /// Every number checked against what the part claims: the format, the identity, the shard,
    /// and that its records are exactly the samples of its slice, in order, each well formed.
    pub fn check(&self) -> Result<(), String> {
        if self.taut_robust_partial != PART_FORMAT {
            return Err(format!(
                "format version {}; this taut reads version {PART_FORMAT}: run the shards again with it",
                self.taut_robust_partial
            ));
        }
        self.meta.check()?;
        let range = self.range()?;
        if self.records.len() != range.len() {
            return Err(format!(
                "shard {}/{} of {} samples holds samples {}..{} ({} of them), but the part has {} records",
                self.shard[0],
                self.shard[1],
                self.meta.samples,
                range.start,
                range.end,
                range.len(),
                self.records.len()
            ));
        }
        for (r, k) in self.records.iter().zip(range) {
            if r.index != k {
                return Err(format!(
                    "record of sample {} where sample {k} belongs (records are in sample order)",
                    r.index
                ));
            }
            r.check(self.meta.keys.len())
                .map_err(|e| format!("sample {k} {e}"))?;
        }
        Ok(())
    }
}

/// Read and check one partial result file.
pub fn read(path: &Path) -> Result<Partial, String> {
    let name = path.display().to_string();
    let text = crate::input::read_text(path, MAX_PART_BYTES).map_err(|e| format!("{name}: {e}"))?;
    let part: Partial = serde_json::from_str(&text)
        .map_err(|e| format!("{name}: not a partial result of `taut robust --shard`: {e}"))?;
    part.check().map_err(|e| format!("{name}: {e}"))?;
    Ok(part)
}

/// Merge shards of one study: checked parts, the same study, and together every sample exactly
/// once. The identity is the first part's (its spelling of the file).
pub fn merge(parts: &[(String, Partial)]) -> Result<(Meta, Vec<Record>), String> {
    let (first_name, first) = parts.first().ok_or("no partial results given")?;
    let meta = first.meta.clone();
    let mut ranges = Vec::with_capacity(parts.len());
    for (name, p) in parts {
        p.check().map_err(|e| format!("{name}: {e}"))?;
        if !p.meta.same_study(&meta) {
            let what = if p.meta.digest != meta.digest {
                "the scenario or its robot files differ (their digests do not match)".to_string()
            } else {
                "the scenario name, seed, samples, keys, slack limit or --allow-sample-errors differ".into()
            };
            return Err(format!(
                "{name}: a shard of another study than {first_name}: {what}"
            ));
        }
        ranges.push((p.range()?, name));
    }
    ranges.sort_by_key(|(r, _)| (r.start, r.end));
    let mut next = 0;
    for (r, name) in &ranges {
        if r.is_empty() {
            continue;
        }
        if r.start < next {
            return Err(format!(
                "{name}: samples {}..{} are given twice (another part holds sample {})",
                r.start, r.end, r.start
            ));
        }
        if r.start > next {
            return Err(missing(next, r.start, meta.samples));
        }
        next = r.end;
    }
    if next < meta.samples {
        return Err(missing(next, meta.samples, meta.samples));
    }
    let records = parts
        .iter()
        .flat_map(|(_, p)| p.records.iter().cloned())
        .collect();
    Ok((meta, records))
}

fn missing(from: usize, to: usize, samples: usize) -> String {
    format!("samples {from}..{to} of {samples} are missing (the first is {from}): give every shard")
}
