//! The payload located from the encoders, before the observer: from the link encoders' direct
//! kinematics (with an arm, fused with the motor encoders), or from the motor encoders alone.

use super::feedforward::DriveModel;
use crate::locate::locate;
use nalgebra::Vector2;

/// The motor-encoder locator: the cable lengths the pulleys pay out, then the payload.
#[derive(Debug, Clone)]
pub(crate) struct MotorLocator {
    exits: Vec<Vector2<f64>>,
    lengths: Vec<f64>,
}

impl MotorLocator {
    pub(crate) fn new(drives: &[DriveModel]) -> Self {
        MotorLocator {
            exits: drives.iter().map(|d| d.cable.exit_m).collect(),
            lengths: vec![0.0; drives.len()],
        }
    }

    /// The payload from the motor encoders `pulley_angle_rad`, near `guess`: cable lengths
    /// `l_i = l0_i - r_i beta_i - l_route_i + e_i` with the stretch `e_i = T_i l_free_i / (E A)`
    /// of the tensions `stretch_tension_n` (the planned ones: the commanded ones would close an
    /// algebraic loop through the feedback), less the excess of a guide pulley's wrapped length
    /// over the point exit (evaluated at the guess: it varies slowly with the position); then
    /// [`locate`] (two circles, or least squares for more cables).
    pub(crate) fn locate(
        &mut self,
        drives: &[DriveModel],
        pulley_angle_rad: &[f64],
        stretch_tension_n: &[f64],
        guess: Vector2<f64>,
    ) -> Vector2<f64> {
        for (i, d) in drives.iter().enumerate() {
            let c = &d.cable;
            let free = c.rest_length_m - c.radius_m * pulley_angle_rad[i];
            let l = free - c.route_m + stretch_tension_n[i].max(0.0) * free / c.axial_rigidity_n;
            self.lengths[i] = if c.guide.is_some() {
                l - (c.geometry(guess).0 - (c.exit_m - guess).norm())
            } else {
                l
            };
        }
        locate(&self.exits, &self.lengths, guess)
    }
}
