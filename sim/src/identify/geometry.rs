//! The cable geometry identification assumes: the model robot file's exits with its guide
//! pulleys (`guide_pulley_radius_m`, `guide_arrival_deg`: a design dimension, from the machine's
//! drawing). With a guide the cable leaves at the tangent point `T`, not at the guide's centre
//! `A_i`: the pull on the payload is along `T - P` and the length the drive pays out is
//! `L = rho theta + |P - T|` ([`crate::guide`]). Without guides this is the point exit, and the
//! pull directions are the model's own ([`taut_robot::DynamicTerms`]' cable units).

use crate::cable::Cable;
use nalgebra::{Matrix2, Vector2};
use taut_robot::Robot;

/// The model's cables as geometry (no stiffness, damping or rest length is used).
#[derive(Debug, Clone)]
pub struct CableGeometry {
    cables: Vec<Cable>,
    guided: bool,
}

impl CableGeometry {
    /// The cables of `robot` with its guide pulleys.
    pub fn new(robot: &Robot) -> Self {
        let cables: Vec<Cable> = robot
            .params
            .cables
            .iter()
            .map(|c| Cable::from_params(c, 1.0, 1.0, 0.0).with_guide(c))
            .collect();
        let guided = cables.iter().any(|c| c.guide.is_some());
        CableGeometry { cables, guided }
    }

    /// Does any cable wrap a guide pulley?
    pub fn guided(&self) -> bool {
        self.guided
    }

    /// The unit pull of cable `i` on the payload at `x` (from `P` towards the tangent point), or
    /// `point_exit` (the model's unit towards `A_i`) when the cable has no guide.
    pub fn pull_unit(&self, i: usize, x: Vector2<f64>, point_exit: Vector2<f64>) -> Vector2<f64> {
        match self.cables[i].guide {
            Some(_) => self.cables[i].geometry(x).1,
            None => point_exit,
        }
    }

    /// The geometric length of cable `i` at `x` (`|A_i - P|`, or `rho theta + |P - T|`), m.
    pub fn length_m(&self, i: usize, x: Vector2<f64>) -> f64 {
        self.cables[i].geometry(x).0
    }

    /// The point whose geometric lengths best match `lengths` in least squares, by Gauss-Newton
    /// from `guess`: residual `r_i = L_i(x) - l_i`, Jacobian row `-e_i^T` (`dL/dP = -e`, the
    /// pull unit, [`crate::guide`]), until `|dx| < 1e-13 m` (at most 20 iterations; the last
    /// iterate if `J^T J` becomes singular).
    pub fn locate(&self, lengths: &[f64], guess: Vector2<f64>) -> Vector2<f64> {
        let mut x = guess;
        for _ in 0..20 {
            let mut jtj = Matrix2::zeros();
            let mut jtr = Vector2::zeros();
            for (c, &l) in self.cables.iter().zip(lengths) {
                let (len, e, _) = c.geometry(x);
                jtj += e * e.transpose();
                jtr -= e * (len - l);
            }
            let Some(inv) = jtj.try_inverse() else {
                return x;
            };
            let dx = -(inv * jtr);
            x += dx;
            if dx.norm() < 1e-13 {
                break;
            }
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guided_lengths_locate_the_point_they_came_from() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let robot = Robot::load(&root.join("assets/robots/padova_2cable_guided.toml")).unwrap();
        let g = CableGeometry::new(&robot);
        assert!(g.guided());
        for p in [[0.0, -0.554], [0.3, 0.046], [-0.2, -0.3]].map(Vector2::from) {
            let l: Vec<f64> = (0..2).map(|i| g.length_m(i, p)).collect();
            let x = g.locate(&l, p + Vector2::new(0.01, -0.02));
            assert!((x - p).norm() < 1e-12, "{x:?} vs {p:?}");
            // the guided pull differs from the point exit's by about rho / |A - P|
            let a = Vector2::from(robot.params.cables[0].exit_point_m);
            let point = (a - p).normalize();
            let angle = g.pull_unit(0, p, point).angle(&point);
            assert!(angle > 0.2 * 0.015 / (a - p).norm() && angle < 2.0 * 0.015 / (a - p).norm());
        }
    }
}
