//! One request planned with all three timings (and the quintic with each of its rules), for
//! `taut compare`-style tables.

use crate::error::PlanError;
use crate::pipeline::plan;
use crate::plan::Plan;
use crate::quintic_rule::QuinticRule;
use crate::settings::{PlanRequest, TimingMethod};
use taut_robot::Robot;

/// The three plans of one request (each may have failed on its own).
#[derive(Debug, Clone)]
pub struct Comparison {
    pub quintic: Result<Plan, PlanError>,
    pub time_optimal: Result<Plan, PlanError>,
    pub smooth: Result<Plan, PlanError>,
    /// The rate-limited plan, made only when the request sets `tension_rate_max_n_per_s` (not in
    /// [`Comparison::iter`], which keeps the three classic timings).
    pub rate_limited: Option<Result<Plan, PlanError>>,
    /// The quintic with the other two `planner.quintic_rule`s than the request's (in the order
    /// of [`QuinticRule::ALL`]; not in [`Comparison::iter`]).
    pub other_quintic_rules: Vec<(QuinticRule, Result<Plan, PlanError>)>,
}

/// [`Comparison::get`]'s answer for a rate-limited plan that was not made.
static NOT_PLANNED: Result<Plan, PlanError> = Err(PlanError::Infeasible {
    reason: String::new(),
});

impl Comparison {
    /// `(timing, result)` in the order quintic, time-optimal, smooth.
    pub fn iter(&self) -> impl Iterator<Item = (TimingMethod, &Result<Plan, PlanError>)> {
        [
            (TimingMethod::Quintic, &self.quintic),
            (TimingMethod::TimeOptimal, &self.time_optimal),
            (TimingMethod::Smooth, &self.smooth),
        ]
        .into_iter()
    }

    /// `(rule, result)` of the quintic timing with every rule, in the order of
    /// [`QuinticRule::ALL`] (the request's rule is [`Comparison::quintic`]).
    pub fn quintic_rules(&self) -> impl Iterator<Item = (QuinticRule, &Result<Plan, PlanError>)> {
        QuinticRule::ALL.into_iter().map(move |rule| {
            let other = self.other_quintic_rules.iter().find(|(r, _)| *r == rule);
            (rule, other.map_or(&self.quintic, |(_, p)| p))
        })
    }

    /// The result of one timing.
    pub fn get(&self, timing: TimingMethod) -> &Result<Plan, PlanError> {
        match timing {
            TimingMethod::Quintic => &self.quintic,
            TimingMethod::TimeOptimal => &self.time_optimal,
            TimingMethod::Smooth => &self.smooth,
            TimingMethod::RateLimited => self.rate_limited.as_ref().unwrap_or(&NOT_PLANNED),
        }
    }
}

/// Plan `req` once per timing method (its `settings.timing` is ignored; everything else is kept;
/// `settings.quintic_rule` is the quintic's, and the quintic is planned with the other two rules
/// too).
pub fn plan_all(robot: &Robot, req: &PlanRequest) -> Comparison {
    let with_rule = |timing: TimingMethod, rule: QuinticRule| {
        let mut r = req.clone();
        r.settings.timing = timing;
        r.settings.quintic_rule = rule;
        // the rate bound belongs to the rate-limited timing: the classic rows are planned without it
        if timing != TimingMethod::RateLimited {
            r.settings.tension_rate_max_n_per_s = None;
        }
        plan(robot, &r)
    };
    let own = req.settings.quintic_rule;
    let with = |timing: TimingMethod| match timing {
        TimingMethod::Quintic => with_rule(timing, own),
        _ => with_rule(timing, QuinticRule::Eq10),
    };
    Comparison {
        quintic: with(TimingMethod::Quintic),
        time_optimal: with(TimingMethod::TimeOptimal),
        smooth: with(TimingMethod::Smooth),
        rate_limited: req
            .settings
            .tension_rate_max_n_per_s
            .map(|_| with(TimingMethod::RateLimited)),
        other_quintic_rules: QuinticRule::ALL
            .into_iter()
            .filter(|r| *r != own)
            .map(|r| (r, with_rule(TimingMethod::Quintic, r)))
            .collect(),
    }
}
