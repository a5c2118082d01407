//! The only things the controller sees: incremental link encoders on `phi1` and `phi2r` and motor
//! encoders on the pulleys.
//!
//! Each encoder is zeroed at the start pose (homing), so it reads
//! `q_home + res round((q - q_home) / res + n)`, `res = 2 pi / counts_per_rev`, `n ~ N(0, sigma^2)`
//! in counts (drawn only when `sigma > 0`). Rounding to the nearest count keeps the error of a
//! noise-free reading within +-1/2 count and exactly zero at the start pose. With
//! `quantise = false` the rounding is skipped (ideal encoders, for numerical studies).

use crate::config::SensorConfig;
use crate::rng::Rng;
use crate::world::TrueState;
use std::f64::consts::TAU;
use taut_robot::Robot;

/// One reading of all four encoders.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// `phi1`, rad.
    pub phi1_rad: f64,
    /// `phi2r = phi2 - phi1`, rad.
    pub phi2r_rad: f64,
    /// `beta_i`, rad.
    pub pulley_angle_rad: [f64; 2],
}

/// The encoder set with its noise source.
#[derive(Debug, Clone)]
pub struct Sensors {
    link_res_rad: f64,
    motor_res_rad: [f64; 2],
    home: Measurement,
    link_noise: f64,
    motor_noise: f64,
    quantise: bool,
    rng: Rng,
}

impl Sensors {
    /// Encoders of `robot`, homed at `home` (the true start pose).
    pub fn new(robot: &Robot, cfg: &SensorConfig, home: Measurement) -> Self {
        let p = &robot.params;
        Sensors {
            link_res_rad: TAU / p.arm.link_encoder_counts_per_rev as f64,
            motor_res_rad: [0, 1].map(|i| TAU / p.cables[i].motor_encoder_counts_per_rev as f64),
            home,
            link_noise: cfg.link_noise_counts,
            motor_noise: cfg.motor_noise_counts,
            quantise: cfg.quantise,
            rng: Rng::new(cfg.seed),
        }
    }

    /// Radians per count of the link encoders.
    pub fn link_resolution_rad(&self) -> f64 {
        self.link_res_rad
    }

    fn quantise(&mut self, q: f64, home: f64, res: f64, sigma: f64) -> f64 {
        let noise = if sigma > 0.0 {
            sigma * self.rng.normal()
        } else {
            0.0
        };
        let counts = (q - home) / res + noise;
        home + res * if self.quantise { counts.round() } else { counts }
    }

    /// Read all encoders.
    pub fn read(&mut self, s: &TrueState) -> Measurement {
        let (lr, ln, mn) = (self.link_res_rad, self.link_noise, self.motor_noise);
        let h = self.home;
        Measurement {
            phi1_rad: self.quantise(s.arm.phi1_rad, h.phi1_rad, lr, ln),
            phi2r_rad: self.quantise(s.arm.phi2r_rad, h.phi2r_rad, lr, ln),
            pulley_angle_rad: [
                self.quantise(
                    s.pulley_angle_rad[0],
                    h.pulley_angle_rad[0],
                    self.motor_res_rad[0],
                    mn,
                ),
                self.quantise(
                    s.pulley_angle_rad[1],
                    h.pulley_angle_rad[1],
                    self.motor_res_rad[1],
                    mn,
                ),
            ],
        }
    }
}
