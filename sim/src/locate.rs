//! The payload from its distances to the cable exits: the intersection of two circles
//! ([`trilaterate`]) or, with more cables, the least-squares point ([`multilaterate`]).

use nalgebra::{Matrix2, Vector2};

/// The intersection of the circles `|P - a1| = l1`, `|P - a2| = l2` nearest to `guess`:
/// `a = (l1^2 - l2^2 + d^2) / (2 d)`, `h = sqrt(l1^2 - a^2)`, `P = a1 + a u +- h perp(u)`, `u = (a2 - a1) / d`.
pub fn trilaterate(
    a1: Vector2<f64>,
    a2: Vector2<f64>,
    l1: f64,
    l2: f64,
    guess: Vector2<f64>,
) -> Vector2<f64> {
    let dv = a2 - a1;
    let d = dv.norm();
    let u = dv / d;
    let n = Vector2::new(-u.y, u.x);
    let a = (l1 * l1 - l2 * l2 + d * d) / (2.0 * d);
    let h = (l1 * l1 - a * a).max(0.0).sqrt();
    let base = a1 + a * u;
    let (p, m) = (base + h * n, base - h * n);
    if (p - guess).norm_squared() <= (m - guess).norm_squared() {
        p
    } else {
        m
    }
}

/// The point `x` whose distances to the exits best match `lengths` in least squares,
/// `min_x sum_i (|A_i - x| - l_i)^2`, by Gauss-Newton from `guess`: residual `r_i = |A_i - x| - l_i`,
/// Jacobian row `-u_i^T` (`u_i = (A_i - x) / |A_i - x|`), step `dx = (J^T J)^-1 (-J^T r)`, until
/// `|dx| < 1e-13 m` (at most 20 iterations). Returns the last iterate if `J^T J` becomes singular.
pub fn multilaterate(exits: &[Vector2<f64>], lengths: &[f64], guess: Vector2<f64>) -> Vector2<f64> {
    let mut x = guess;
    for _ in 0..20 {
        let mut jtj = Matrix2::zeros();
        let mut jtr = Vector2::zeros();
        for (a, &l) in exits.iter().zip(lengths) {
            let d = a - x;
            let n = d.norm();
            let u = d / n;
            let r = n - l;
            // J_i = -u^T
            jtj += u * u.transpose();
            jtr -= u * r;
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

/// The payload from the lengths to the exits: [`trilaterate`] for two cables, [`multilaterate`]
/// for more.
pub fn locate(exits: &[Vector2<f64>], lengths: &[f64], guess: Vector2<f64>) -> Vector2<f64> {
    if exits.len() == 2 {
        trilaterate(exits[0], exits[1], lengths[0], lengths[1], guess)
    } else {
        multilaterate(exits, lengths, guess)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn multilaterate_recovers_a_point_from_exact_lengths() {
        let exits = [
            Vector2::new(-0.5, 0.5),
            Vector2::new(0.5, 0.5),
            Vector2::new(0.5, -0.5),
            Vector2::new(-0.5, -0.5),
        ];
        let p = Vector2::new(0.123, -0.234);
        let l: Vec<f64> = exits.iter().map(|a| (a - p).norm()).collect();
        let x = multilaterate(&exits, &l, Vector2::new(0.1, -0.2));
        assert!((x - p).norm() < 1e-12, "{x:?}");
        // three of them, from farther away
        let x = multilaterate(&exits[..3], &l[..3], Vector2::zeros());
        assert!((x - p).norm() < 1e-12, "{x:?}");
    }

    #[test]
    fn trilaterate_picks_the_intersection_near_the_guess() {
        let (a1, a2) = (Vector2::new(-0.356, 0.554), Vector2::new(0.356, 0.554));
        for p in [Vector2::new(0.1, -0.3), Vector2::new(-0.2, 0.1)] {
            let (l1, l2) = ((a1 - p).norm(), (a2 - p).norm());
            let x = trilaterate(a1, a2, l1, l2, p + Vector2::new(0.01, -0.02));
            assert!((x - p).norm() < 1e-12, "{x:?}");
            // the mirror image about the line of the exits, from a guess above it
            let mirror = Vector2::new(p.x, 2.0 * 0.554 - p.y);
            let x = trilaterate(a1, a2, l1, l2, mirror);
            assert!((x - mirror).norm() < 1e-12, "{x:?}");
        }
    }
}
