//! The only things the controller sees: a motor encoder on every drive pulley and, where the
//! robot has an arm, incremental link encoders on `phi1` and `phi2r`.
//!
//! Each encoder is zeroed at the start pose (homing), so it reads
//! `q_home + res round((q - q_home) / res + n)`, `res = 2 pi / counts_per_rev`, `n ~ N(0, sigma^2)`
//! in counts (drawn only when `sigma > 0`: `link_noise_counts` for the link encoders,
//! `motor_noise_counts` for the motor encoders). Rounding to the nearest count keeps the error of
//! a noise-free reading within +-1/2 count and exactly zero at the start pose. With
//! `quantise = false` the rounding is skipped (ideal encoders, for numerical studies). With
//! `quantise = "edges"` each encoder counts the lines it crosses ([`crate::encoder::EdgeEncoder`],
//! its line phase drawn from the seed by [`crate::encoder::encoder_phases`]): the reading is
//! `edge.read(q + res n)`, off by up to one count and biased by the phase.
//!
//! A passive chain's joint encoders (on the links whose `encoder_counts_per_rev` is set) are
//! absolute, as the model reads them ([`taut_robot::Chain::encoder_counts`]): the count
//! `floor(a / res + n)` of the joint's angle `a` (the first link's from +X, every other link's
//! relative to the link before), `n ~ N(0, sigma^2)` with `sigma = link_noise_counts`.
//!
//! Order of the noise draws and of the line phases: `phi1`, `phi2r` (with an arm), then the motor
//! encoders in cable order, then a chain's joint encoders from the base.

use crate::config::{Quantise, SensorConfig};
use crate::encoder::{encoder_phases, EdgeEncoder};
use crate::rng::Rng;
use crate::world::TrueState;

use std::f64::consts::TAU;
use taut_robot::Robot;

/// The link encoders' reading (robots with an arm).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkReading {
    /// `phi1`, rad.
    pub phi1_rad: f64,
    /// `phi2r = phi2 - phi1`, rad.
    pub phi2r_rad: f64,
}

/// One reading of every encoder.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Measurement {
    /// The link encoders (`None`: the robot has no arm).
    pub link: Option<LinkReading>,
    /// `beta_i`, rad, one per cable.
    pub pulley_angle_rad: Vec<f64>,
    /// A chain's joint encoder counts, one per link (`None`: that joint has no encoder; empty
    /// without a chain).
    pub joint_counts: Vec<Option<i64>>,
}

impl Measurement {
    /// What the encoders read at the true state `s` (the homing pose of [`Sensors::new`]).
    pub fn of(s: &TrueState) -> Measurement {
        Measurement {
            link: s.arm.map(|a| LinkReading {
                phi1_rad: a.phi1_rad,
                phi2r_rad: a.phi2r_rad,
            }),
            pulley_angle_rad: s.pulley_angle_rad.clone(),
            joint_counts: Vec::new(),
        }
    }
}

/// One encoder: resolution, homing angle, its edge model.
#[derive(Debug, Clone, Copy)]
struct Encoder {
    res_rad: f64,
    home_rad: f64,
    edge: EdgeEncoder,
}

impl Encoder {
    fn new(counts_per_rev: u32, home_rad: f64, phase: f64) -> Self {
        Encoder {
            res_rad: TAU / counts_per_rev as f64,
            home_rad,
            edge: EdgeEncoder::new(counts_per_rev, home_rad, phase),
        }
    }
}

/// The encoder set with its noise source.
#[derive(Debug, Clone)]
pub struct Sensors {
    /// `phi1`, `phi2r`.
    link: Option<[Encoder; 2]>,
    motors: Vec<Encoder>,
    /// A chain's joint encoders' resolutions, rad (`None`: no encoder on that joint).
    joints: Vec<Option<f64>>,
    link_noise: f64,
    motor_noise: f64,
    quantise: Quantise,
    rng: Rng,
}

impl Sensors {
    /// Encoders of `robot`, homed at `home` (the true start pose; its link reading must be
    /// present exactly when the robot has an arm).
    pub fn new(robot: &Robot, cfg: &SensorConfig, home: &Measurement) -> Self {
        let p = &robot.params;
        let m = p.cables.len();
        let link_counts = p.arm.as_ref().map(|a| a.link_encoder_counts_per_rev);
        let n = m + if link_counts.is_some() { 2 } else { 0 };
        let phase = encoder_phases(cfg.seed, n);
        let link = link_counts.zip(home.link).map(|(lc, h)| {
            [
                Encoder::new(lc, h.phi1_rad, phase[0]),
                Encoder::new(lc, h.phi2r_rad, phase[1]),
            ]
        });
        let first_motor = n - m;
        let motors = (0..m)
            .map(|i| {
                Encoder::new(
                    p.cables[i].motor_encoder_counts_per_rev,
                    home.pulley_angle_rad[i],
                    phase[first_motor + i],
                )
            })
            .collect();
        let joints = p.chain.as_ref().map_or(Vec::new(), |c| {
            c.links
                .iter()
                .map(|l| l.encoder_counts_per_rev.map(|n| TAU / n as f64))
                .collect()
        });
        Sensors {
            link,
            motors,
            joints,
            link_noise: cfg.link_noise_counts,
            motor_noise: cfg.motor_noise_counts,
            quantise: cfg.quantise,
            rng: Rng::new(cfg.seed),
        }
    }

    /// Radians per count of the link encoders (`None` without an arm).
    pub fn link_resolution_rad(&self) -> Option<f64> {
        self.link.map(|l| l[0].res_rad)
    }

    fn quantise(rng: &mut Rng, quantise: Quantise, e: &Encoder, q: f64, sigma: f64) -> f64 {
        let noise = if sigma > 0.0 { sigma * rng.normal() } else { 0.0 };
        let (home, res) = (e.home_rad, e.res_rad);
        if quantise == Quantise::Edges {
            return e.edge.read(q + res * noise);
        }
        let counts = (q - home) / res + noise;
        home + res
            * if quantise == Quantise::Round {
                counts.round()
            } else {
                counts
            }
    }

    /// Read every encoder into `out` (which keeps its storage: no allocation once sized).
    pub fn read_into(&mut self, s: &TrueState, out: &mut Measurement) {
        let (q, ln, mn) = (self.quantise, self.link_noise, self.motor_noise);
        out.link = match (&self.link, s.arm) {
            (Some(l), Some(a)) => Some(LinkReading {
                phi1_rad: Self::quantise(&mut self.rng, q, &l[0], a.phi1_rad, ln),
                phi2r_rad: Self::quantise(&mut self.rng, q, &l[1], a.phi2r_rad, ln),
            }),
            _ => None,
        };
        out.pulley_angle_rad.resize(self.motors.len(), 0.0);
        for (i, e) in self.motors.iter().enumerate() {
            out.pulley_angle_rad[i] = Self::quantise(&mut self.rng, q, e, s.pulley_angle_rad[i], mn);
        }
        out.joint_counts.clear();
        if let Some(c) = &s.chain {
            for (k, res) in self.joints.iter().enumerate() {
                out.joint_counts.push(res.map(|res| {
                    let a = if k == 0 {
                        c.q_rad[0]
                    } else {
                        c.q_rad[k] - c.q_rad[k - 1]
                    };
                    let noise = if ln > 0.0 { ln * self.rng.normal() } else { 0.0 };
                    (a / res + noise).floor() as i64
                }));
            }
        }
    }

    /// What each encoder's counter holds for the reading `meas` of [`Sensors::read_into`]: the
    /// counts since homing, `(q_hat - q_home) / res` (a whole number of counts when the encoders
    /// quantise; the fractional count with `quantise = false`). Motor encoders in cable order into
    /// `motor`; the link encoders (`phi1`, `phi2r`) where the robot has an arm.
    pub fn counts_into(&self, meas: &Measurement, motor: &mut Vec<f64>, link: &mut Option<[f64; 2]>) {
        let count = |e: &Encoder, q: f64| {
            let c = (q - e.home_rad) / e.res_rad;
            // `+ 0.0` turns a negative zero into zero
            (if self.quantise == Quantise::Off {
                c
            } else {
                c.round()
            }) + 0.0
        };
        motor.resize(self.motors.len(), 0.0);
        for ((c, e), &q) in motor.iter_mut().zip(&self.motors).zip(&meas.pulley_angle_rad) {
            *c = count(e, q);
        }
        *link = match (&self.link, meas.link) {
            (Some(l), Some(r)) => Some([count(&l[0], r.phi1_rad), count(&l[1], r.phi2r_rad)]),
            _ => None,
        };
    }

    /// Counts per revolution of the motor encoders, in cable order.
    pub fn motor_counts_per_rev(&self) -> Vec<f64> {
        self.motors.iter().map(|e| TAU / e.res_rad).collect()
    }

    /// Read every encoder.
    pub fn read(&mut self, s: &TrueState) -> Measurement {
        let mut m = Measurement::default();
        self.read_into(s, &mut m);
        m
    }
}
