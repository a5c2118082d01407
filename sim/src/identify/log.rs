//! The rig log: what a real machine records, and nothing else (the format of `docs/outputs.md`,
//! section "Rig log").
//!
//! A CSV file with `#` comment lines before the header. Comment lines of the form
//! `# KEY = V1, V2, ...` carry the log's constants; other comment lines are ignored:
//!
//! * `motor_encoder_counts_per_rev = c1, ..., cm` (required): one per cable;
//! * `home_x_m = x, y` (required): the payload position where the encoders were zeroed (homing);
//! * `home_phi_rad = phi` (a rigid-body payload only): its orientation at homing;
//! * `link_encoder_counts_per_rev = c` and `home_link_rad = phi1, phi2r` (robots with an arm
//!   only): the link encoders' resolution and the joint angles at homing;
//! * `joint_encoder_counts_per_rev = c1, ..., cn` (robots on a passive chain): per link, the
//!   resolution of the encoder on its proximal joint, or `none` where the link has none.
//!
//! Columns (any order; other columns are ignored): `time_s`, and per cable `i = 1..m`
//! `motor_torque{i}_nm` (the torque applied from this row's time until the next row's: the
//! command after saturation) and `motor_encoder{i}_counts` (the counter since homing); with an arm
//! `link_encoder1_counts` (`phi1`) and `link_encoder2_counts` (`phi2r = phi2 - phi1`); on a chain
//! `joint_encoder{k}_counts` for each link `k = 1..n` with an encoder (the absolute count of the
//! joint's angle: the first link's from +X, every other link's relative to the link before, in
//! `[count, count + 1)` resolutions, as [`taut_robot::chain::Chain::joints_from_encoders`] reads it).

use crate::recorder::{Recorder, TickSample};
use nalgebra::Vector2;
use std::fmt::Write as _;
use std::io::Write;
use taut_robot::Robot;

/// The first line `taut run --rig-log` writes.
pub const RIG_LOG_MAGIC: &str = "# taut rig log 1";

/// A parsed rig log (the validated shape: every series the same length, time strictly
/// increasing, every value finite).
#[derive(Debug, Clone, PartialEq)]
pub struct RigLog {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Per cable: the applied motor torque, N m.
    pub torque_nm: Vec<Vec<f64>>,
    /// Per cable: the motor encoder's counter since homing.
    pub motor_counts: Vec<Vec<f64>>,
    /// Per cable: the motor encoder's counts per revolution.
    pub motor_counts_per_rev: Vec<f64>,
    /// The payload position at homing (a rigid body's origin), m.
    pub home_x_m: Vector2<f64>,
    /// A rigid body's orientation at homing, rad (`None`: the log has no `home_phi_rad`).
    pub home_phi_rad: Option<f64>,
    /// The link encoders (robots with an arm).
    pub link: Option<LinkLog>,
    /// A passive chain's joint encoders (`None`: the log has no `joint_encoder_counts_per_rev`).
    pub joints: Option<JointLog>,
}

/// The joint encoders of a passive chain in a rig log.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLog {
    /// Per link: the counts per revolution of the encoder on its proximal joint (`None`: none).
    pub counts_per_rev: Vec<Option<f64>>,
    /// Per link: its encoder's absolute counts, one per row (empty for a link without one).
    pub counts: Vec<Vec<f64>>,
}

/// The link encoders of a rig log.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkLog {
    /// `phi1` and `phi2r` counters since homing.
    pub counts: [Vec<f64>; 2],
    /// Counts per revolution.
    pub counts_per_rev: f64,
    /// `phi1`, `phi2r` at homing, rad.
    pub home_rad: [f64; 2],
}

/// What is wrong with a rig log (the file name is added by the caller).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LogError {
    #[error("no header line (the first line that is not a `#` comment names the columns)")]
    NoHeader,
    #[error("missing column `{0}` (a rig log of this robot has {1})")]
    MissingColumn(String, String),
    #[error("missing `# {0} = ...` line ({1})")]
    MissingKey(&'static str, &'static str),
    #[error("`# {key} = {value}`: {why}")]
    BadKey { key: String, value: String, why: String },
    #[error("line {line}: {why}")]
    BadRow { line: usize, why: String },
    #[error("line {line}: time_s = {time_s} is not after the previous row's {previous} (time must increase strictly)")]
    NonMonotonicTime { line: usize, time_s: f64, previous: f64 },
}

fn parse_list(key: &str, value: &str) -> Result<Vec<f64>, LogError> {
    value
        .split(',')
        .map(|v| {
            let v = v.trim();
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| LogError::BadKey {
                    key: key.into(),
                    value: value.trim().into(),
                    why: format!("`{v}` is not a finite number"),
                })
        })
        .collect()
}

fn exactly(key: &str, value: &str, v: Vec<f64>, n: usize, what: &str) -> Result<Vec<f64>, LogError> {
    if v.len() != n {
        return Err(LogError::BadKey {
            key: key.into(),
            value: value.trim().into(),
            why: format!("{} values, expected {n} ({what})", v.len()),
        });
    }
    Ok(v)
}

/// `joint_encoder_counts_per_rev`: per link a resolution > 0 or `none`.
fn joint_resolutions(value: &str) -> Result<Vec<Option<f64>>, LogError> {
    const KEY: &str = "joint_encoder_counts_per_rev";
    let bad = |why: String| LogError::BadKey {
        key: KEY.into(),
        value: value.trim().into(),
        why,
    };
    let cpr: Vec<Option<f64>> = value
        .split(',')
        .map(|v| match v.trim() {
            "none" => Ok(None),
            v => match v.parse::<f64>() {
                Ok(c) if c.is_finite() && c > 0.0 => Ok(Some(c)),
                _ => Err(bad(format!(
                    "`{v}`: each link's value is its encoder's counts per revolution (> 0) or `none`"
                ))),
            },
        })
        .collect::<Result<_, _>>()?;
    if cpr.len() > taut_robot::chain::MAX_LINKS {
        return Err(bad(format!(
            "{} values: a chain has 1 to {} links",
            cpr.len(),
            taut_robot::chain::MAX_LINKS
        )));
    }
    Ok(cpr)
}

impl RigLog {
    /// The columns a rig log of a robot with `m` cables (and an arm if `arm`) must have.
    pub fn columns(m: usize, arm: bool) -> Vec<String> {
        let mut c = vec!["time_s".to_string()];
        c.extend((1..=m).map(|i| format!("motor_torque{i}_nm")));
        c.extend((1..=m).map(|i| format!("motor_encoder{i}_counts")));
        if arm {
            c.extend(["link_encoder1_counts".into(), "link_encoder2_counts".into()]);
        }
        c
    }

    /// The joint encoders' columns for the links' resolutions `cpr` (`None`: no encoder).
    pub fn joint_columns<T>(cpr: &[Option<T>]) -> Vec<String> {
        cpr.iter()
            .enumerate()
            .filter(|(_, c)| c.is_some())
            .map(|(k, _)| format!("joint_encoder{}_counts", k + 1))
            .collect()
    }

    /// Parse `text` as the rig log of a robot with `m` cables and an arm if `arm`.
    pub fn parse(text: &str, m: usize, arm: bool) -> Result<RigLog, LogError> {
        let mut keys: Vec<(String, String)> = Vec::new();
        let mut lines = text.lines().enumerate();
        let header = loop {
            let Some((_, line)) = lines.next() else {
                return Err(LogError::NoHeader);
            };
            let t = line.trim();
            if let Some(c) = t.strip_prefix('#') {
                if let Some((k, v)) = c.split_once('=') {
                    keys.push((k.trim().to_string(), v.to_string()));
                }
            } else if !t.is_empty() {
                break t;
            }
        };
        let key = |k: &'static str, why: &'static str| {
            keys.iter()
                .find(|(n, _)| n == k)
                .map(|(_, v)| v.as_str())
                .ok_or(LogError::MissingKey(k, why))
        };
        let v = key("motor_encoder_counts_per_rev", "one value per cable")?;
        let cpr = exactly(
            "motor_encoder_counts_per_rev",
            v,
            parse_list("motor_encoder_counts_per_rev", v)?,
            m,
            "one per cable of the robot",
        )?;
        if let Some(c) = cpr.iter().find(|c| **c <= 0.0) {
            return Err(LogError::BadKey {
                key: "motor_encoder_counts_per_rev".into(),
                value: v.trim().into(),
                why: format!("{c} counts per revolution: must be > 0"),
            });
        }
        let v = key("home_x_m", "the payload position at homing, x, y")?;
        let home = exactly("home_x_m", v, parse_list("home_x_m", v)?, 2, "x, y")?;
        let home_phi_rad = match keys.iter().find(|(n, _)| n == "home_phi_rad") {
            Some((_, v)) => {
                Some(exactly("home_phi_rad", v, parse_list("home_phi_rad", v)?, 1, "one value")?[0])
            }
            None => None,
        };
        let link_keys = if arm {
            let v = key("link_encoder_counts_per_rev", "the link encoders' resolution")?;
            let c = exactly(
                "link_encoder_counts_per_rev",
                v,
                parse_list("link_encoder_counts_per_rev", v)?,
                1,
                "one value",
            )?[0];
            if c <= 0.0 {
                return Err(LogError::BadKey {
                    key: "link_encoder_counts_per_rev".into(),
                    value: v.trim().into(),
                    why: "must be > 0".into(),
                });
            }
            let v = key("home_link_rad", "phi1, phi2r at homing")?;
            let h = exactly(
                "home_link_rad",
                v,
                parse_list("home_link_rad", v)?,
                2,
                "phi1, phi2r",
            )?;
            Some((c, [h[0], h[1]]))
        } else {
            None
        };
        let joint_cpr = match keys.iter().find(|(n, _)| n == "joint_encoder_counts_per_rev") {
            Some((_, v)) => Some(joint_resolutions(v)?),
            None => None,
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut want = Self::columns(m, arm);
        if let Some(c) = &joint_cpr {
            want.extend(Self::joint_columns(c));
        }
        let index = want
            .iter()
            .map(|w| {
                names.iter().position(|n| n == w).ok_or_else(|| {
                    LogError::MissingColumn(
                        w.clone(),
                        format!(
                            "{m} cables{}{}: {}",
                            if arm { " and an arm" } else { "" },
                            if joint_cpr.is_some() {
                                " and the joint encoders of its `# joint_encoder_counts_per_rev`"
                            } else {
                                ""
                            },
                            want.join(",")
                        ),
                    )
                })
            })
            .collect::<Result<Vec<usize>, LogError>>()?;
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); want.len()];
        for (n, line) in lines {
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = t.split(',').collect();
            if fields.len() != names.len() {
                return Err(LogError::BadRow {
                    line: n + 1,
                    why: format!("{} fields, the header has {}", fields.len(), names.len()),
                });
            }
            for (c, &j) in cols.iter_mut().zip(&index) {
                let f = fields[j].trim();
                let x = f
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| LogError::BadRow {
                        line: n + 1,
                        why: format!("{} = `{f}` is not a finite number", names[j]),
                    })?;
                c.push(x);
            }
            let t = &cols[0];
            if t.len() >= 2 && t[t.len() - 1] <= t[t.len() - 2] {
                return Err(LogError::NonMonotonicTime {
                    line: n + 1,
                    time_s: t[t.len() - 1],
                    previous: t[t.len() - 2],
                });
            }
        }
        let mut cols = cols.into_iter();
        let time_s = cols.next().unwrap_or_default();
        let torque_nm: Vec<Vec<f64>> = cols.by_ref().take(m).collect();
        let motor_counts: Vec<Vec<f64>> = cols.by_ref().take(m).collect();
        let link = link_keys.map(|(c, h)| LinkLog {
            counts: [cols.next().unwrap_or_default(), cols.next().unwrap_or_default()],
            counts_per_rev: c,
            home_rad: h,
        });
        let joints = joint_cpr.map(|cpr| JointLog {
            counts: cpr
                .iter()
                .map(|c| match c {
                    Some(_) => cols.next().unwrap_or_default(),
                    None => Vec::new(),
                })
                .collect(),
            counts_per_rev: cpr,
        });
        Ok(RigLog {
            time_s,
            torque_nm,
            motor_counts,
            motor_counts_per_rev: cpr,
            home_x_m: Vector2::new(home[0], home[1]),
            home_phi_rad,
            link,
            joints,
        })
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// No rows?
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }
}

/// Writes the rig log of a run (a [`Recorder`]): the header from the robot the encoders belong
/// to (the plant) and the first tick (the homing pose is the start, where the encoders are
/// zeroed), then one row per control tick. I/O errors are kept and returned by
/// [`RigLogWriter::finish_file`].
pub struct RigLogWriter<W: Write> {
    out: W,
    motor_cpr: Vec<u32>,
    link_cpr: Option<u32>,
    /// A chain's joint encoders, per link (empty without a chain).
    joint_cpr: Vec<Option<u32>>,
    name: String,
    started: bool,
    line: String,
    error: Option<std::io::Error>,
}

impl<W: Write> RigLogWriter<W> {
    /// A writer of the rig log of `plant` (its encoders' resolutions) into `out`.
    pub fn new(out: W, plant: &Robot) -> Self {
        RigLogWriter {
            out,
            motor_cpr: plant
                .params
                .cables
                .iter()
                .map(|c| c.motor_encoder_counts_per_rev)
                .collect(),
            link_cpr: plant.params.arm.as_ref().map(|a| a.link_encoder_counts_per_rev),
            joint_cpr: plant.params.chain.as_ref().map_or(Vec::new(), |c| {
                c.links.iter().map(|l| l.encoder_counts_per_rev).collect()
            }),
            name: plant.params.name.clone(),
            started: false,
            line: String::with_capacity(256),
            error: None,
        }
    }

    fn header(&mut self, s: &TickSample) -> std::io::Result<()> {
        let join = |v: &[u32]| v.iter().map(u32::to_string).collect::<Vec<_>>().join(", ");
        writeln!(self.out, "{RIG_LOG_MAGIC}")?;
        writeln!(
            self.out,
            "# robot: {} (simulated; sensor-level data only)",
            self.name
        )?;
        writeln!(
            self.out,
            "# motor_encoder_counts_per_rev = {}",
            join(&self.motor_cpr)
        )?;
        writeln!(self.out, "# home_x_m = {}, {}", s.true_x_m.x, s.true_x_m.y)?;
        if let Some(phi) = s.orientation_rad {
            writeln!(self.out, "# home_phi_rad = {phi}")?;
        }
        let arm = match (self.link_cpr, s.arm) {
            (Some(c), Some(a)) => {
                writeln!(self.out, "# link_encoder_counts_per_rev = {c}")?;
                writeln!(self.out, "# home_link_rad = {}, {}", a.phi1_rad, a.phi2r_rad)?;
                true
            }
            _ => false,
        };
        let mut columns = RigLog::columns(self.motor_cpr.len(), arm);
        if !self.joint_cpr.is_empty() {
            let cpr: Vec<String> = self
                .joint_cpr
                .iter()
                .map(|c| c.map_or("none".to_string(), |c| c.to_string()))
                .collect();
            writeln!(self.out, "# joint_encoder_counts_per_rev = {}", cpr.join(", "))?;
            columns.extend(RigLog::joint_columns(&self.joint_cpr));
        }
        writeln!(self.out, "{}", columns.join(","))
    }

    fn row(&mut self, s: &TickSample) -> std::io::Result<()> {
        if !self.started {
            self.started = true;
            self.header(s)?;
        }
        self.line.clear();
        let _ = write!(self.line, "{}", s.time_s);
        for u in &s.motor_torque_nm {
            let _ = write!(self.line, ",{u}");
        }
        for c in &s.motor_encoder_counts {
            let _ = write!(self.line, ",{c}");
        }
        if let (Some(l), Some(_)) = (s.link_encoder_counts, self.link_cpr) {
            let _ = write!(self.line, ",{},{}", l[0], l[1]);
        }
        for (k, c) in self.joint_cpr.iter().enumerate() {
            if c.is_some() {
                // a missing reading leaves the field empty: the parser refuses the row
                match s.joint_encoder_counts.get(k).copied().flatten() {
                    Some(n) => {
                        let _ = write!(self.line, ",{n}");
                    }
                    None => self.line.push(','),
                }
            }
        }
        writeln!(self.out, "{}", self.line)
    }

    /// Flush and hand back the writer, or the first I/O error.
    pub fn finish_file(mut self) -> std::io::Result<W> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.flush()?;
        Ok(self.out)
    }
}

impl<W: Write> Recorder for RigLogWriter<W> {
    fn tick(&mut self, s: &TickSample) {
        if self.error.is_none() {
            if let Err(e) = self.row(s) {
                self.error = Some(e);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "# motor_encoder_counts_per_rev = 8192\n# home_x_m = 0.1, -0.1\n";

    #[test]
    fn a_link_without_an_encoder_has_no_column_and_a_bad_resolution_is_refused() {
        let text = format!(
            "{HEAD}# joint_encoder_counts_per_rev = 20000, none, 4096\n\
             time_s,motor_torque1_nm,motor_encoder1_counts,joint_encoder3_counts,joint_encoder1_counts\n\
             0,0.1,0,-7,5\n0.001,0.2,1,-8,6\n"
        );
        let log = RigLog::parse(&text, 1, false).unwrap();
        let j = log.joints.unwrap();
        assert_eq!(j.counts_per_rev, vec![Some(20000.0), None, Some(4096.0)]);
        assert_eq!(j.counts, vec![vec![5.0, 6.0], vec![], vec![-7.0, -8.0]]);
        // the column of a link with an encoder is required
        let e = RigLog::parse(&text.replace(",joint_encoder3_counts", ",other"), 1, false).unwrap_err();
        assert!(
            matches!(&e, LogError::MissingColumn(c, _) if c == "joint_encoder3_counts"),
            "{e}"
        );
        for bad in ["20000, 0, 4096", "20000, x, 4096", "1, 1, 1, 1"] {
            let t = text.replace("20000, none, 4096", bad);
            let e = RigLog::parse(&t, 1, false).unwrap_err();
            assert!(
                matches!(&e, LogError::BadKey { key, .. } if key == "joint_encoder_counts_per_rev"),
                "{bad}: {e}"
            );
        }
        // a log without the key has no joint encoders
        let plain = format!("{HEAD}time_s,motor_torque1_nm,motor_encoder1_counts\n0,0.1,0\n");
        assert!(RigLog::parse(&plain, 1, false).unwrap().joints.is_none());
    }
}
