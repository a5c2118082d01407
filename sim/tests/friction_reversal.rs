//! The stick-slip drive friction at a speed reversal (`taut_sim::friction`), against the
//! continuous law: a pulley decelerating under `F_c < |u| < F_s` stops and stays stuck, at the
//! closed-form time; the share of steps that pass through zero instead goes to 0 with the step.

use taut_sim::friction::{DriveFriction, FrictionState, FrictionStep};

const J: f64 = 6.8414e-4;
const DT: f64 = 1e-4;

/// `n` steps from speed `w0` in state `s0` under `u(k)`: (angle, speed, state, log).
fn run(
    fr: &DriveFriction,
    u: impl Fn(usize) -> f64,
    w0: f64,
    s0: FrictionState,
    n: usize,
) -> (f64, f64, FrictionState, Vec<FrictionStep>) {
    let (mut th, mut w, mut s) = (0.0, w0, s0);
    let mut log = Vec::with_capacity(n);
    for k in 0..n {
        let st = fr.step(J, DT, u(k), w, s);
        th += DT * st.speed_radps;
        (w, s) = (st.speed_radps, st.state);
        log.push(st);
    }
    (th, w, s, log)
}

/// A pulley slipping at `w0 > 0` under a reversing torque `u = -a`, `F_c < a < F_s`, with the
/// speed chosen so that the reversal falls at a random point within a step; returns whether
/// it passed through zero (ended with `w < 0`) instead of sticking.
fn passes_through(fr: &DriveFriction, dt: f64, a: f64, w0: f64) -> bool {
    let (mut w, mut s) = (w0, FrictionState::Slip);
    for _ in 0..100_000 {
        let st = fr.step(J, dt, -a, w, s);
        (w, s) = (st.speed_radps, st.state);
        if w <= 0.0 {
            break;
        }
    }
    w < 0.0
}

#[test]
fn a_reversal_below_breakaway_sticks_for_every_step() {
    // the continuous law: a pulley decelerating under F_c < |u| < F_s stops and stays stuck.
    // The share of passing-through cases over reversal phases must vanish as dt shrinks;
    // with the reversal test inside the step it is zero at every dt.
    let fr = DriveFriction::new(0.03, 0.05, 4e-5).unwrap();
    for dt in [4e-4, 1e-4, 2.5e-5] {
        let mut through = 0;
        let n = 400;
        for k in 0..n {
            for a in [0.035, 0.04, 0.045] {
                // after 7 steps the speed is phase (a + F_c) dt / J: the stop falls at the phase
                // k / n of a step (the step before the fix passed through zero for the phases
                // below (a - F_c) / (a + F_c): 13.9 % of these cases at every dt)
                let w0 = (a + 0.03) * dt * (7.0 + k as f64 / n as f64) / J;
                through += passes_through(&fr, dt, a, w0) as usize;
            }
        }
        assert_eq!(
            through,
            0,
            "dt {dt}: {through} of {} reversals passed through zero",
            3 * n
        );
    }
}

#[test]
fn a_reversal_stops_at_the_closed_form_time_and_stays() {
    // c = 0, w0 = 3 rad/s, u = -0.04 N m (F_c < 0.04 < F_s): deceleration (|u| + F_c) / J, so
    // the pulley stops at t = J w0 / (|u| + F_c) after theta = J w0^2 / (2 (|u| + F_c)), then
    // sticks for good
    let (fc, fs, u, w0) = (0.03, 0.05, -0.04, 3.0);
    let fr = DriveFriction::new(fc, fs, 0.0).unwrap();
    let (th, w, s, log) = run(&fr, |_| u, w0, FrictionState::Slip, 10_000);
    assert_eq!((w, s), (0.0, FrictionState::Stick));
    let t_stop = J * w0 / (u.abs() + fc);
    let first = log.iter().position(|st| st.speed_radps == 0.0).unwrap();
    assert!(((first as f64 + 1.0) * DT - t_stop).abs() <= DT, "{first}");
    assert!(log[first..].iter().all(|st| st.speed_radps == 0.0));
    let theta = J * w0 * w0 / (2.0 * (u.abs() + fc));
    // the symplectic step's angle differs from the continuous one by at most w0 dt
    assert!((th - theta).abs() <= w0 * DT, "{th} vs {theta}");
    // above breakaway, the same reversal passes on through zero at F_c
    let (_, w, s, _) = run(&fr, |_| -0.06, w0, FrictionState::Slip, 10_000);
    assert!(w < 0.0 && s == FrictionState::Slip);
}
