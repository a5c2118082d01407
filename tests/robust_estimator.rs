//! The slack-probability estimator against a known answer. With only the payload mass uncertain,
//! T1's cable 2 goes slack exactly when the plant's payload is lighter than a threshold m*
//! (found here by bisection on single runs). With the mass uniform on [m* - a, m* + b], the true
//! slack probability is the distribution's mass below m*, `a / (a + b)`; the study's Wilson 95 %
//! interval must contain it, and every sample away from m* must sit on the side its slack says.

use std::path::PathBuf;
use taut::robust::dist::Distribution;
use taut::robust::{simulate_sample, stats, Nominal, Study};

fn scenario(name: &str, uncertainty: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let t1 = std::fs::read_to_string(root.join("scenarios/paper_t1_line.toml")).unwrap();
    let robot = root.join("assets/robots/padova_2cable.toml");
    let text = t1.replace(
        "../assets/robots/padova_2cable.toml",
        &robot.display().to_string(),
    ) + "\n[uncertainty]\n"
        + uncertainty;
    let dir = std::env::temp_dir().join(format!("taut-robust-est-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn slack_probability_matches_the_tail_mass_beyond_the_slack_threshold() {
    let wide = Study::load(&scenario(
        "wide.toml",
        "payload_mass_kg = { uniform = [1.0, 2.6] }\n",
    ))
    .unwrap();
    let plan = Nominal::of(wide.base()).unwrap();
    let slack = |m: f64| {
        let sc = wide.scenario(&[m], None).unwrap();
        !simulate_sample(&sc, &plan, &mut taut_sim::NullRecorder)
            .unwrap()
            .slack_events
            .is_empty()
    };
    // bracket: a light payload slackens cable 2 (gravity no longer keeps it taut through the
    // acceleration), the nominal one does not
    let (mut lo, mut hi) = (1.0, 1.977);
    assert!(
        slack(lo) && !slack(hi),
        "T1 should slack at 1.0 kg and not at the nominal 1.977 kg"
    );
    while hi - lo > 1e-4 {
        let m = 0.5 * (lo + hi);
        if slack(m) {
            lo = m
        } else {
            hi = m
        }
    }
    let threshold = 0.5 * (lo + hi);
    let (a, b) = (0.2, 0.6);
    let text = format!(
        "payload_mass_kg = {{ uniform = [{}, {}] }}\n",
        threshold - a,
        threshold + b
    );
    let study = Study::load(&scenario("narrow.toml", &text)).unwrap();
    let n = 160;
    let recs = study.run(&plan, 11, 0..n, None, None, &|| {});
    let k = recs.iter().filter(|(r, _)| r.slack[0] || r.slack[1]).count();
    let truth = 1.0
        - Distribution::uniform(threshold - a, threshold + b, None)
            .unwrap()
            .tail_above(threshold);
    assert!((truth - a / (a + b)).abs() < 1e-9);
    let [ci_lo, ci_hi] = stats::wilson_interval(k, n, stats::Z95);
    eprintln!(
        "threshold {threshold:.5} kg; {k}/{n} slack, 95 % CI [{ci_lo:.4}, {ci_hi:.4}]; tail mass {truth:.4}"
    );
    assert!(
        ci_lo <= truth && truth <= ci_hi,
        "threshold {threshold:.4} kg: {k}/{n} slack, CI [{ci_lo:.3}, {ci_hi:.3}] misses the tail mass {truth:.3}"
    );
    // each sample on its side of the threshold, outside a band of +-0.06 kg: the minimum tension
    // carries the control-rate ripple (~0.05 N), so near m* slack is not monotone in the mass
    // (measured: alternating over a few 0.01 kg); the band is 15 % of the distribution's width
    for (r, _) in &recs {
        let m = r.params[0];
        if (m - threshold).abs() > 0.06 {
            assert_eq!(
                r.slack[0] || r.slack[1],
                m < threshold,
                "sample {} at {m} kg, threshold {threshold} kg",
                r.index
            );
        }
    }
}

#[test]
fn the_tuned_margin_meets_the_target_and_a_margin_within_the_tolerance_below_does_not() {
    let study = Study::load(&scenario(
        "margin.toml",
        "payload_mass_kg = { normal = [1.8, 0.15], within = [1.3, 2.3] }\n",
    ))
    .unwrap();
    let (n, seed, target) = (20, 3, 0.3);
    let r = taut::robust::margin::tune(&study, n, seed, target, &|| {}).unwrap();
    // an independent evaluation at the margin and just below it (beyond the bisection tolerance)
    let upper = |m: f64| {
        let plan = Nominal::of(&study.nominal(Some(m)).unwrap()).unwrap();
        let k = study
            .run(&plan, seed, 0..n, Some(m), None, &|| {})
            .iter()
            .filter(|(r, _)| r.error.is_some() || r.slack[0] || r.slack[1])
            .count();
        (stats::wilson_interval(k, n, stats::Z95)[1], plan.tf_s())
    };
    let (at, tf) = upper(r.tension_min_n);
    assert!(at <= target, "{r:?}");
    assert_eq!(tf, r.tf_s);
    assert!(
        r.tension_min_n > r.nominal_tension_min_n,
        "the nominal plan should not meet the target: {r:?}"
    );
    // the bracket: a failing margin within the tolerance below, failing again when re-evaluated
    // (common random numbers make the evaluation reproducible). Only the bracket is guaranteed:
    // the control-rate ripple of the tension makes slack not monotone in the margin at the 0.01 N
    // scale.
    let lo = r
        .steps
        .iter()
        .filter(|s| {
            s.tension_min_n < r.tension_min_n && s.slack_probability_ci95_hi.is_some_and(|h| h > target)
        })
        .map(|s| s.tension_min_n)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(r.tension_min_n - lo <= taut::robust::margin::TOLERANCE_N, "{r:?}");
    assert!(upper(lo).0 > target);
    // a margin costs time: the plan is slower
    assert!(r.tf_s > r.nominal_tf_s && (r.extra_time_s - (r.tf_s - r.nominal_tf_s)).abs() < 1e-15);
}
