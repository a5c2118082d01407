//! The wrench zonotope's rows along a path: they hold exactly where the exact distribution finds
//! tensions, and for two cables they are the tension rows `t_min <= T_i(sdd, sd^2) <= t_max` scaled.

#![allow(unused_imports)]
mod common_point_mass;
use common_point_mass::*;
use nalgebra::{DMatrix, DVector, Vector2};
use taut_robot::sew::SewClass;
use taut_robot::Robot;

#[test]
fn wrench_rows_hold_exactly_where_tensions_exist_along_a_path() {
    // random points, tangents, curvatures and (sdd, sd^2): all rows within bounds <=> the exact
    // distribution finds tensions for w = m (x' sdd + x'' sd^2 - g)
    let mut rng = Rng(6);
    for r in robots() {
        let mass = r.params.payload.mass_kg;
        let (mut yes, mut no) = (0, 0);
        for _ in 0..3000 {
            let x = random_point(&mut rng);
            if r.is_degenerate(x) {
                continue;
            }
            let dx = Vector2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let ddx = Vector2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
            let (sdd, sd2) = (rng.range(-60.0, 60.0), rng.range(0.0, 30.0));
            let rows = rows_of(&r, x, dx, ddx);
            let worst = rows
                .iter()
                .map(|row| row.excess(row.value(sdd, sd2)))
                .fold(f64::NEG_INFINITY, f64::max);
            let w = mass * (dx * sdd + ddx * sd2 - r.gravity());
            if worst.abs() < 1e-6 {
                continue;
            }
            match r.distribute_exact(x, w) {
                Ok(t) => {
                    assert!(
                        worst < 0.0,
                        "{}: rows violated by {worst} N but tensions {t}",
                        r.params.name
                    );
                    yes += 1;
                }
                Err(_) => {
                    assert!(worst > 0.0, "{}: rows hold but no tensions", r.params.name);
                    no += 1;
                }
            }
            assert_eq!(r.wrench_feasible(x, w, 0.0).is_ok(), worst < 0.0);
        }
        assert!(yes > 100 && no > 100, "{}: {yes} {no}", r.params.name);
    }
}

#[test]
fn two_cable_wrench_rows_are_the_tension_rows() {
    // m = 2: T = W^-1 w is linear in (sdd, sd^2); the row of facet perp(u_2) is (perp(u_2) . u_1)
    // times cable 1's tension row, and its bounds are the same multiple of [t_min, t_max]
    let r = load("point_mass_2cable");
    let b = r.params.limits;
    let mass = r.params.payload.mass_kg;
    let mut rng = Rng(8);
    for _ in 0..500 {
        let x = random_point(&mut rng);
        let dx = Vector2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let ddx = Vector2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
        let inv = {
            let wm = r.structure_matrix(x);
            nalgebra::Matrix2::new(wm[(0, 0)], wm[(0, 1)], wm[(1, 0)], wm[(1, 1)])
                .try_inverse()
                .unwrap()
        };
        // tension rows T_i = A_i sdd + B_i sd^2 + C_i
        let ta = inv * (mass * dx);
        let tb = inv * (mass * ddx);
        let tc = inv * (-mass * r.gravity());
        let rows = rows_of(&r, x, dx, ddx);
        assert_eq!(rows.len(), 2);
        for row in &rows {
            let i = 1 - row.cable; // the facet along u_j bounds the other cable's tension
            let u_i = r.unit_vectors(x)[i];
            let k = row.normal.dot(&u_i);
            let scale = 1e-9 * (1.0 + ta[i].abs() + tb[i].abs() + tc[i].abs()) * mass;
            assert!(
                (row.a - k * ta[i]).abs() < scale
                    && (row.b - k * tb[i]).abs() < scale
                    && (row.c - k * tc[i]).abs() < 1e-9 * b.max_n()
            );
            let (blo, bhi) = if k > 0.0 {
                (k * b.min_n(), k * b.max_n())
            } else {
                (k * b.max_n(), k * b.min_n())
            };
            assert!((row.lo - blo).abs() < 1e-9 * b.max_n() && (row.hi - bhi).abs() < 1e-9 * b.max_n());
        }
        // and the feasible sets agree on random (sdd, sd^2)
        for _ in 0..20 {
            let (sdd, sd2) = (rng.range(-60.0, 60.0), rng.range(0.0, 30.0));
            let t = ta * sdd + tb * sd2 + tc;
            let direct = (0..2)
                .map(|i| (b.min_n() - t[i]).max(t[i] - b.max_n()))
                .fold(f64::NEG_INFINITY, f64::max);
            let via_rows = rows
                .iter()
                .map(|row| row.excess(row.value(sdd, sd2)))
                .fold(f64::NEG_INFINITY, f64::max);
            if direct.abs() > 1e-6 {
                assert_eq!(direct < 0.0, via_rows < 0.0);
            }
        }
    }
}
