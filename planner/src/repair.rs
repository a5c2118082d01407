//! Repair: the smallest time scale `lambda` with which a raw timing passes the dense
//! verification.
//!
//! Slowing a profile down by `lambda` keeps the path points and scales the dynamic part of every
//! tension by `1 / lambda^2` (see `verify.rs`), so the verification's samples give `lambda` in
//! closed form; it is re-verified, with bisection as a fallback. For timings whose tensions are
//! continuous in time (quintic, smooth) the between-samples bounds must stay inside too.

use crate::fastmodel::FastModel;
use crate::path::Path;
use crate::profile::Profile;
use crate::verify::{self, Verification, VerifyOptions};

/// Is the profile's tension continuous in time (so that the between-samples bounds of the
/// verification apply)? The time-optimal table jumps in acceleration at its knots.
fn continuous_tension(profile: &Profile) -> bool {
    match profile {
        Profile::Quintic(_) | Profile::Smooth(_) => true,
        // the rate-limited profile's tension is continuous but kinks where the jerk jumps (at
        // knots), where the second-difference allowance is loose (5 N at 1e6 N/s); its tensions
        // between samples are bounded by the dense rate check instead (`|dT| <= R dt / 2` past
        // the larger end sample)
        Profile::Table(_) | Profile::Jerk(_) => false,
        Profile::Segments(s) => s.pieces.iter().all(|p| continuous_tension(&p.profile)),
    }
}

/// The raw profile slowed down by the smallest time scale that passes the dense verification:
/// `(profile, lambda, verification)`. For profiles with continuous tensions the samples must also
/// keep the between-samples bounds inside the tension bounds: the scale then aims that far inside.
/// If nothing passes the raw profile comes back with its failing verification.
pub fn repair<P: Path + ?Sized>(
    model: &FastModel,
    path: &P,
    raw: &Profile,
    opts: &VerifyOptions,
) -> (Profile, f64, Verification) {
    const MAX_SCALE: f64 = 1e3;
    // a redundant robot's distributed tensions sit exactly on a bound wherever the distribution
    // makes it active, so the between-samples allowance would always reach past it: for it the
    // samples' facet test is the check (the wrench stays inside the zonotope where they pass)
    let continuous = continuous_tension(raw) && !model.is_redundant();
    let passes = |v: &Verification| v.ok && (!continuous || v.between_ok());
    let v0 = verify::verify_with(model, path, raw, opts);
    if passes(&v0) {
        return (raw.clone(), 1.0, v0);
    }
    // closed form from the samples, re-verified; a repaired profile's worst sample sits on a
    // bound, so later rounds aim inside by the between-samples allowance of the crossing intervals
    let mut lambda = 1.0;
    let mut v = v0.clone();
    let mut margin = 0.0f64;
    for _ in 0..6 {
        let l = if v.ok {
            margin = margin.max(1.25 * v.between_excursion_n);
            let aim = VerifyOptions {
                margin_n: margin,
                ..*opts
            };
            verify::verify_with(model, path, &raw.time_scaled(lambda), &aim).min_time_scale
        } else {
            v.min_time_scale
        };
        match l {
            Some(l) if l.is_finite() && lambda * l <= MAX_SCALE => {
                lambda *= l.max(1.0) * (1.0 + 1e-9);
                let p = raw.time_scaled(lambda);
                v = verify::verify_with(model, path, &p, opts);
                if passes(&v) {
                    return (p, lambda, v);
                }
            }
            _ => break,
        }
    }
    // fallback: double until it passes, then bisect
    let (mut lo, mut hi) = (lambda, lambda);
    let mut passing = None;
    while hi < MAX_SCALE {
        hi *= 2.0;
        let p = raw.time_scaled(hi);
        let vh = verify::verify_with(model, path, &p, opts);
        if passes(&vh) {
            passing = Some((p, vh));
            break;
        }
        lo = hi;
    }
    let Some(mut best) = passing else {
        return (raw.clone(), 1.0, v0);
    };
    for _ in 0..40 {
        if hi - lo <= 1e-9 * hi {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let p = raw.time_scaled(mid);
        let vm = verify::verify_with(model, path, &p, opts);
        if passes(&vm) {
            hi = mid;
            best = (p, vm);
        } else {
            lo = mid;
        }
    }
    (best.0, hi, best.1)
}
