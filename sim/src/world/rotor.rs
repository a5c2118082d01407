//! The drive pulleys as the world holds them: a 1-dof [`Rotor`] integrated in taut (the Locked
//! layout), or a rapier body on a multibody revolute joint (Separate and Shared layouts).

use super::Dof;
use rapier2d_f64::prelude::{MassProperties, RigidBodyHandle, Rotation, Vector};
use std::f64::consts::{PI, TAU};

/// A drive pulley on a fixed axis (Locked layout), integrated in taut exactly as rapier
/// integrates a free body whose translations are locked (rapier 0.36 staged solver, one
/// island body): per step `dw = (1/J) u h` with the substep `h = dt / n`; per substep
/// `w += dw`, then the linearised rotation `z <- normalize(z (1 + i w h))` of the unit complex
/// `z = (cos, sin)`. The angle is `atan2` of `z`, kept continuous across the +-pi wrap.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rotor {
    rotation: Rotation,
    rate_radps: f64,
    inv_inertia: f64,
    pub(crate) torque_nm: f64,
    /// The last wrapped angle of `rotation` and the continuous angle, rad.
    wrapped_rad: f64,
    angle_rad: f64,
}

impl Rotor {
    pub(crate) fn new(inertia_kgm2: f64) -> Self {
        Rotor {
            rotation: Rotation::IDENTITY,
            rate_radps: 0.0,
            // the same inverse as rapier's mass properties
            inv_inertia: MassProperties::new(Vector::ZERO, 1.0, inertia_kgm2).inv_principal_inertia,
            torque_nm: 0.0,
            wrapped_rad: 0.0,
            angle_rad: 0.0,
        }
    }

    /// One step of `J betadd = torque` in `substeps` substeps of `dt / substeps` (semi-implicit
    /// Euler), then the continuous angle updated by the wrapped change of the rotation (the
    /// rotation per step stays far below pi).
    #[inline]
    pub(crate) fn step(&mut self, dt: f64, substeps: usize) {
        let h = dt / substeps as f64;
        let incr = self.inv_inertia * self.torque_nm * h;
        for _ in 0..substeps {
            self.rate_radps += incr;
            let dang = self.rate_radps * h;
            let z = self.rotation;
            self.rotation = Rotation::from_cos_sin_unchecked(z.re - dang * z.im, z.im + dang * z.re);
            self.rotation.normalize_mut();
        }
        let raw = self.rotation.angle();
        let mut change = raw - self.wrapped_rad;
        if change > PI {
            change -= TAU;
        } else if change < -PI {
            change += TAU;
        }
        self.wrapped_rad = raw;
        self.angle_rad += change;
    }

    /// Continuous angle, rad, and rate, rad/s.
    #[inline]
    pub(crate) fn state(&self) -> (f64, f64) {
        (self.angle_rad, self.rate_radps)
    }

    pub(crate) fn set(&mut self, angle_rad: f64, rate_radps: f64) {
        self.rotation = Rotation::new(angle_rad);
        self.rate_radps = rate_radps;
        self.wrapped_rad = self.rotation.angle();
        self.angle_rad = angle_rad;
    }

    pub(crate) fn set_rate(&mut self, rate_radps: f64) {
        self.rate_radps = rate_radps;
    }
}

/// How one drive pulley lives in the world.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Pulley {
    /// Locked layout: integrated in taut.
    Rotor(Rotor),
    /// Separate or Shared layout: a rapier body on a multibody revolute joint.
    Body { body: RigidBodyHandle, dof: Dof },
}
