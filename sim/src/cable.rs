//! Elastic, unilateral, massless cables (docs/model.md sections 2.3 and 10.2).
//!
//! Per cable `i`: `l_free = l0 - r beta` (the pulley angle `beta` winds cable in),
//! `e = l + l_route - l_free` with `l = |A - P|`, `k = E A / l_free`, and
//! `tau = max(0, k e + c ed)` while `e > 0`, else `0`. The force on the payload is `tau e_hat`
//! (`e_hat` the unit vector from P towards A), the reaction torque on the pulley is `-r tau`.
//!
//! With a guide pulley of radius `rho > 0` ([`Cable::with_guide`], world only) `l` is the cable
//! from the fixed arrival point `T_in` on the guide to P, `l = rho theta + |P - T|` (the wrapped
//! arc plus the straight part from the tangent point T, [`crate::guide`]), and `e_hat` points
//! from P towards T; `dl/dP = -e_hat`, so the force is still `tau e_hat`. The route length then
//! runs from the drive to `T_in`. `rho = 0` keeps the point exit above, bit for bit.

use crate::guide::GuidePulley;
use nalgebra::Vector2;
use taut_robot::params::CableParams;

/// One cable with its drive pulley, as the physics sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cable {
    /// Exit point `A`, m.
    pub exit_m: Vector2<f64>,
    /// `l_route`, fixed run from the drive pulley to `A`, m.
    pub route_m: f64,
    /// Axial rigidity `E A` (already multiplied by the stiffness scale), N.
    pub axial_rigidity_n: f64,
    /// Damping `c`, N s/m.
    pub damping_ns_per_m: f64,
    /// Drive pulley radius `r`, m.
    pub radius_m: f64,
    /// `l0`: the unstretched length paid out at `beta = 0`, m.
    pub rest_length_m: f64,
    /// The guide pulley the cable wraps (`None`: point exit at `A`).
    pub guide: Option<GuidePulley>,
}

/// The state of one cable at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CableReading {
    /// `l = |A - P|`, m.
    pub length_m: f64,
    /// `l_free = l0 - r beta`, m.
    pub free_length_m: f64,
    /// `e = l + l_route - l_free`, m.
    pub stretch_m: f64,
    /// `ed = ld + r betad`, m/s.
    pub stretch_rate_mps: f64,
    /// `tau`, N.
    pub tension_n: f64,
    /// Unit vector from P towards A.
    pub unit: Vector2<f64>,
    /// No force transmitted (`tau = 0`: `e <= 0`, or the damping term cancels the spring).
    pub slack: bool,
    /// Wrap angle `theta` on the guide pulley, rad (0 for a point exit).
    pub wrap_angle_rad: f64,
}

impl Cable {
    /// From the robot file's cable (`stiffness_scale` multiplies `E A`, `damping_scale` multiplies `c`),
    /// with rest length `l0`.
    pub fn from_params(
        c: &CableParams,
        stiffness_scale: f64,
        damping_scale: f64,
        rest_length_m: f64,
    ) -> Self {
        Cable {
            exit_m: Vector2::from(c.exit_point_m),
            route_m: c.route_length_m,
            axial_rigidity_n: c.axial_rigidity_n() * stiffness_scale,
            damping_ns_per_m: c.damping_ns_per_m * damping_scale,
            radius_m: c.pulley_radius_m,
            rest_length_m,
            guide: None,
        }
    }

    /// The same cable wrapping the guide pulley of `c` (`guide_pulley_radius_m`, centred at
    /// `exit_point_m`, the cable arriving along `guide_arrival_deg`); unchanged for a zero radius.
    /// The cable turns around the guide towards the base centroid (the origin): counter-clockwise
    /// when `d x (O - C) > 0` for the arrival direction `d` and the centre `C`.
    pub fn with_guide(mut self, c: &CableParams) -> Self {
        if c.guide_pulley_radius_m > 0.0 {
            let a = c.guide_arrival_deg.to_radians();
            let d = Vector2::new(a.cos(), a.sin());
            let to_centroid = -self.exit_m;
            let ccw = d.x * to_centroid.y - d.y * to_centroid.x > 0.0;
            self.guide = GuidePulley::new(self.exit_m, c.guide_pulley_radius_m, d, ccw).ok();
        }
        self
    }

    /// The geometric length `l` and unit pull `e_hat` at payload position `p`, with the wrap angle.
    #[inline]
    pub fn geometry(&self, p: Vector2<f64>) -> (f64, Vector2<f64>, f64) {
        if let Some(g) = self.guide.as_ref().and_then(|g| g.geometry(p).ok()) {
            return (g.free_length_m, g.pull_unit, g.wrap_angle_rad);
        }
        // point exit (also the fallback if P ever entered the guide pulley)
        let v = self.exit_m - p;
        let length_m = v.norm();
        (length_m, v / length_m, 0.0)
    }

    /// The free length that carries tension `tau >= 0` statically over the geometric length `l`:
    /// `tau = E A (l + l_route - l_free) / l_free`  =>  `l_free = (l + l_route) / (1 + tau / (E A))`.
    #[inline]
    pub fn free_length_for(&self, length_m: f64, tension_n: f64) -> f64 {
        (length_m + self.route_m) / (1.0 + tension_n.max(0.0) / self.axial_rigidity_n)
    }

    /// Tension and geometry for payload position `p`, velocity `pd`, pulley angle `beta` and rate `betad`.
    #[inline]
    pub fn evaluate(&self, p: Vector2<f64>, pd: Vector2<f64>, beta: f64, betad: f64) -> CableReading {
        let (length_m, unit, wrap_angle_rad) = self.geometry(p);
        // ld = d|A - P|/dt = -unit . pd
        let ld = -unit.dot(&pd);
        let free_length_m = self.rest_length_m - self.radius_m * beta;
        let stretch_m = length_m + self.route_m - free_length_m;
        let stretch_rate_mps = ld + self.radius_m * betad;
        let tension_n = if stretch_m > 0.0 {
            let k = self.axial_rigidity_n / free_length_m;
            (k * stretch_m + self.damping_ns_per_m * stretch_rate_mps).max(0.0)
        } else {
            0.0
        };
        CableReading {
            length_m,
            free_length_m,
            stretch_m,
            stretch_rate_mps,
            tension_n,
            unit,
            slack: tension_n <= 0.0,
            wrap_angle_rad,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cable() -> Cable {
        Cable {
            exit_m: Vector2::new(0.0, 1.0),
            route_m: 0.5,
            axial_rigidity_n: 1e5,
            damping_ns_per_m: 100.0,
            radius_m: 0.04,
            rest_length_m: 1.4,
            guide: None,
        }
    }

    #[test]
    fn static_pre_stretch_gives_the_tension() {
        let mut c = cable();
        c.rest_length_m = c.free_length_for(1.0, 50.0);
        let r = c.evaluate(Vector2::zeros(), Vector2::zeros(), 0.0, 0.0);
        assert!((r.tension_n - 50.0).abs() < 1e-9, "{}", r.tension_n);
        assert!(!r.slack);
    }

    #[test]
    fn slack_when_too_long_and_winding_tightens() {
        let c = cable(); // l + route = 1.5 > 1.4: stretched by 0.1 m
        let taut = c.evaluate(Vector2::zeros(), Vector2::zeros(), 0.0, 0.0);
        assert!((taut.tension_n - 1e5 * 0.1 / 1.4).abs() < 1e-9);
        // paying out 0.2 m (beta < 0) makes it slack
        let slack = c.evaluate(Vector2::zeros(), Vector2::zeros(), -0.2 / 0.04, 0.0);
        assert!(slack.slack && slack.tension_n == 0.0);
        // the payload moving towards A fast enough cancels the spring: slack too
        let fast = c.evaluate(Vector2::zeros(), Vector2::new(0.0, 100.0), 0.0, 0.0);
        assert!(fast.slack);
    }
}
