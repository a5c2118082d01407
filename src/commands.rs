//! The subcommands of `taut`, one file each: its flags (clap) and what it does. `main.rs` only
//! parses the command line and calls [`run`] of the chosen one.

pub mod check;
pub mod compare;
pub mod identify;
pub mod init;
pub mod plan;
pub mod run;
pub mod sew;
pub mod sweep;
pub mod timing;

/// `--samples N` and the like: a whole number >= 1 (a negative number is named as such, with
/// the flag, instead of being taken for a flag).
pub fn count(s: &str) -> Result<usize, String> {
    let t = s.trim();
    if t.starts_with('-') {
        return Err("must be a whole number >= 1, not a negative number".into());
    }
    match t.parse::<usize>() {
        Ok(0) => Err("must be a whole number >= 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err("must be a whole number >= 1".into()),
    }
}

/// `--seed S`: a whole number in 0 ..= 2^64 - 1.
pub fn seed(s: &str) -> Result<u64, String> {
    let t = s.trim();
    t.parse::<u64>()
        .map_err(|_| format!("must be a whole number from 0 to {}", u64::MAX))
}

/// A probability in [0, 1].
pub fn probability(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(p) if (0.0..=1.0).contains(&p) => Ok(p),
        _ => Err("must be a number in [0, 1]".into()),
    }
}
