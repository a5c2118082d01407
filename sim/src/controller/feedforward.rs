//! The controller's model along the plan: the planned tensions, cable lengths and pulley angles
//! at one time, and the drives it believes in.

use crate::cable::Cable;
use crate::error::SimError;
use crate::tension::distribute;
use nalgebra::Vector2;
use taut_robot::{DynamicTerms, Reference, ReferenceSample, Robot};

/// A drive as the controller models it: the cable of its robot file (with the simulation's
/// stiffness and damping scales and the guide pulley of that file) and the pulley constants.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DriveModel {
    pub(crate) cable: Cable,
    pub(crate) inertia_kgm2: f64,
    pub(crate) damping_nms: f64,
}

impl DriveModel {
    /// The pulley angle that realises tension `tau` over geometric length `l`:
    /// `beta = (l0 - l_free(l, tau)) / r`.
    #[inline]
    pub(crate) fn beta_for(&self, length_m: f64, tension_n: f64) -> f64 {
        let c = &self.cable;
        (c.rest_length_m - c.free_length_for(length_m, tension_n)) / c.radius_m
    }

    /// The cable length to the payload at `x` in the controller's model: the point exit's
    /// `|A - x|` unless the model's robot file has a guide pulley, then `rho theta + |P - T|`
    /// ([`crate::guide`]).
    #[inline]
    pub(crate) fn length_m(&self, x: Vector2<f64>) -> f64 {
        if self.cable.guide.is_some() {
            self.cable.geometry(x).0
        } else {
            (self.cable.exit_m - x).norm()
        }
    }
}

/// One evaluation of a controller's model along the plan, as the setpoints read it: per cable the
/// planned tension (unfloored), the cable length at the planned pose and the pulley angle `beta_f`.
pub(crate) trait CablePlan {
    /// Planned tensions, N.
    fn tension_n(&self) -> &[f64];
    /// Cable lengths at the planned pose, m.
    fn length_m(&self) -> &[f64];
    /// Planned pulley angles, rad.
    fn beta_rad(&self) -> &[f64];
}

/// [`CablePlan`] for a feed-forward struct whose fields `tension_n`, `length_m` and `beta_rad`
/// hold its per-cable values (invoked beside the struct, where its fields are visible).
macro_rules! cable_plan {
    ($t:ty) => {
        impl $crate::controller::feedforward::CablePlan for $t {
            fn tension_n(&self) -> &[f64] {
                &self.tension_n
            }
            fn length_m(&self) -> &[f64] {
                &self.length_m
            }
            fn beta_rad(&self) -> &[f64] {
                &self.beta_rad
            }
        }
    };
}
pub(crate) use cable_plan;

/// The model along the plan at one time (one entry per cable).
#[derive(Debug, Clone, Default)]
pub(crate) struct Feedforward {
    pub(crate) time_s: f64,
    pub(crate) sample: ReferenceSample,
    /// The planned tensions `T_d`, N.
    pub(crate) tension_n: Vec<f64>,
    /// Cable lengths at the planned position, m.
    pub(crate) length_m: Vec<f64>,
    /// The planned pulley angles `beta_f`, rad.
    pub(crate) beta_rad: Vec<f64>,
}

cable_plan!(Feedforward);

/// The planned tensions of `model` for the motion `(x, xd, xdd)`, written to `out`: eq. 4
/// (`DynamicTerms::tensions`) when they are unique, the exact distribution of the required wrench
/// floored at `floor` when the robot is redundant ([`distribute`]). `terms` is scratch for the
/// model's dynamic terms (its storage reused: no allocation per call for unique tensions).
/// Returns whether the distribution had to fall back (no tensions within the bounds).
pub(crate) fn model_tensions(
    model: &Robot,
    x: Vector2<f64>,
    xd: Vector2<f64>,
    xdd: Vector2<f64>,
    floor: f64,
    terms: &mut DynamicTerms,
    out: &mut [f64],
) -> Result<bool, SimError> {
    if model.is_redundant() {
        // the required wrench: `M (xdd - g)` without an arm, the arm's terms with one
        let w = match model.arm() {
            None => model.payload_wrench(xdd),
            Some(_) => {
                model.dynamics_into(x, terms)?;
                terms.required_wrench(xd, xdd)
            }
        };
        Ok(distribute(model, x, w, floor, out))
    } else {
        // `DynamicTerms::tensions` row by row, `(B xdd)_i - (C r)_i + d_i` with `r = (J^-1 xd)^2`,
        // in the same order of operations (the same bits) without its temporary vectors
        model.dynamics_into(x, terms)?;
        let d = &*terms;
        let rates = d.j_inv * xd;
        let r = rates.component_mul(&rates);
        for (i, o) in out.iter_mut().enumerate() {
            let bx = d.b[(i, 0)] * xdd.x + d.b[(i, 1)] * xdd.y;
            let cr = d.c[(i, 0)] * r.x + d.c[(i, 1)] * r.y;
            *o = bx - cr + d.d[i];
        }
        Ok(false)
    }
}

impl Feedforward {
    /// The model along `reference` at `time_s`: the sample, its tensions (unfloored for unique
    /// robots; the distribution's, within the bounds, for redundant ones), lengths and pulley
    /// angles.
    pub(crate) fn compute(
        &mut self,
        model: &Robot,
        drives: &[DriveModel],
        reference: &dyn Reference,
        time_s: f64,
        terms: &mut DynamicTerms,
    ) -> Result<(), SimError> {
        let m = drives.len();
        self.time_s = time_s;
        self.sample = reference.reference_at(time_s);
        let s = self.sample;
        self.tension_n.resize(m, 0.0);
        self.length_m.resize(m, 0.0);
        self.beta_rad.resize(m, 0.0);
        model_tensions(
            model,
            s.x_m,
            s.xd_mps,
            s.xdd_mps2,
            0.0,
            terms,
            &mut self.tension_n,
        )?;
        for (i, d) in drives.iter().enumerate() {
            self.length_m[i] = d.length_m(s.x_m);
            self.beta_rad[i] = d.beta_for(self.length_m[i], self.tension_n[i]);
        }
        Ok(())
    }
}
