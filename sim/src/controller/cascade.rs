//! The task-space loop of the cascaded structure (`controller.structure = "cascaded"`).
//!
//! The drives hold the pulley angles of the plan: the planned tensions are fed forward and each
//! drive's collocated pulley-angle loop pulls its motor towards the free length that realises the
//! planned tension over the cable length of a target point `x_t`. The payload estimate enters only
//! through that target: `x_t = x_d + dx + k_p e`, `e = x_d - x^`, with `dx` the integrated error,
//! `dx += T w_i e`, each component clamped to `+-cascade_correction_limit_m` (anti-windup). A
//! constant force the model lacks (a heavier payload, friction, a guide pulley the model does not
//! know) leaves a pulley-angle error `r dT / K_pb` in the soft drive loop, which the integral
//! removes within a few `1 / w_i`.
//!
//! Why this holds where computed torque does not: the TCP estimate is fed by the motor encoders,
//! so at the drive-cable modes (80-100 Hz on the paper's machine) it moves with the pulleys. A
//! computed-torque loop multiplies that motion by `M K_P` and `M K_D` and sends it back into the
//! motor torques; at a cable damping ratio below a few percent the loop gain there exceeds one
//! and the mode grows. Here the estimate reaches the motors only through the target offset
//! (`k_p = 0.5` and the integral, `w_i / w` = 0.004 at the modes for the default 2 /s) times
//! the soft drive stiffness `K_pb` (2 N m/rad against the cable's ~220 N m/rad at the pulley), so
//! what acts at the modes is the collocated drive loop. The integral rate is bounded by the drive
//! loop: with `K_pb` the payload sits on a soft spring (a mode of ~20-30 rad/s, lightly damped by
//! `K_db`), and an integrator much faster than a tenth of it destabilises that mode (measured:
//! 10 /s rings on T2 at the nominal damping, docs/results.md).

use nalgebra::Vector2;

/// The integrated payload error and its gains.
#[derive(Debug, Clone)]
pub(crate) struct TaskCorrection {
    dx: Vector2<f64>,
    rate_per_s: f64,
    gain: f64,
    limit_m: f64,
}

impl TaskCorrection {
    pub(crate) fn new(rate_per_s: f64, gain: f64, limit_m: f64) -> Self {
        TaskCorrection {
            dx: Vector2::zeros(),
            rate_per_s,
            gain,
            limit_m,
        }
    }

    /// One tick of `period_s` with the payload error `error_m = x_d - x^`: the integral advanced
    /// and clamped; returns the target offset `dx + k_p e`, m.
    pub(crate) fn update(&mut self, error_m: Vector2<f64>, period_s: f64) -> Vector2<f64> {
        let lim = self.limit_m;
        self.dx += period_s * self.rate_per_s * error_m;
        self.dx = self.dx.map(|v| v.clamp(-lim, lim));
        self.dx + self.gain * error_m
    }
}
