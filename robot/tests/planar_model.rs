//! The model of the point-mass robots, each fact by a route independent of the code under
//! test: the exact tension distribution against Cramer's rule (m = 2), against a dense search of
//! the null space of W (m = 3, 4), against the KKT conditions of its QP and against the zonotope
//! facet test; the wrench rows against the distribution and, for m = 2, against the tension rows
//! `t_min <= T_i(sdd, sd^2) <= t_max`; the static workspace against hand-derived tensions.

use nalgebra::{DMatrix, DVector, Vector2};
use std::path::Path;
use taut_robot::sew::SewClass;
use taut_robot::Robot;

/// The robot file with tension bounds [0, 200] N (the sampled wrenches below were chosen for
/// those; the library's 3- and 4-cable files use [5, 100] N).
fn load(name: &str) -> Robot {
    let r = Robot::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml")))
        .unwrap();
    let mut p = r.params.clone();
    p.limits = taut_robot::TensionBounds::new(0.0, 200.0).unwrap();
    Robot::new(p)
}

/// A small deterministic generator (xorshift64*), uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// The four robot files' robots plus robots with `m` exits at random places (3, 4, 5 cables).
fn robots() -> Vec<Robot> {
    let mut out: Vec<Robot> = ["point_mass_2cable", "point_mass_3cable", "point_mass_4cable"]
        .iter()
        .map(|n| load(n))
        .collect();
    let mut rng = Rng(7);
    let base = load("point_mass_4cable");
    for m in [3usize, 4, 5] {
        let mut r = base.clone();
        r.params.cables.truncate(1);
        while r.params.cables.len() < m {
            let mut c = base.params.cables[0].clone();
            c.exit_point_m = [rng.range(-0.6, 0.6), rng.range(-0.6, 0.6)];
            r.params.cables.push(c);
        }
        r.params.cables[0].exit_point_m = [rng.range(-0.6, 0.6), 0.6];
        r.params.limits = taut_robot::TensionBounds::new(5.0, 150.0).unwrap();
        r.params.name = format!("random_{m}cable");
        out.push(r);
    }
    out
}

fn random_point(rng: &mut Rng) -> Vector2<f64> {
    Vector2::new(rng.range(-0.45, 0.45), rng.range(-0.5, 0.5))
}

fn check_solution(r: &Robot, x: Vector2<f64>, w: Vector2<f64>, t: &DVector<f64>) {
    let wm = r.structure_matrix(x);
    let res = &wm * t - DVector::from_column_slice(w.as_slice());
    assert!(
        res.norm() < 1e-9 * r.params.limits.max_n(),
        "W T - w = {res} at {x:?}"
    );
    let b = r.params.limits;
    assert!(
        t.iter().all(|&v| v >= b.min_n() && v <= b.max_n()),
        "{t} outside [{}, {}]",
        b.min_n(),
        b.max_n()
    );
}

/// The zonotope facet test written out here: `-h(-n) <= n . w <= h(n)` for `n = perp(u_j)`;
/// returns the signed margin (negative outside).
fn zonotope_margin(wm: &DMatrix<f64>, lo: f64, hi: f64, w: Vector2<f64>) -> f64 {
    let (mid, r) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let m = wm.ncols();
    let mut margin = f64::INFINITY;
    for j in 0..m {
        let n = Vector2::new(-wm[(1, j)], wm[(0, j)]);
        let (mut c, mut spread) = (0.0, 0.0);
        for i in 0..m {
            let d = n.x * wm[(0, i)] + n.y * wm[(1, i)];
            c += d * mid;
            spread += r * d.abs();
        }
        let v = n.dot(&w);
        margin = margin.min(spread - (v - c).abs());
    }
    margin
}

#[test]
fn two_cables_exact_and_closed_form_are_cramers_rule() {
    let r = load("point_mass_2cable");
    let b = r.params.limits;
    let mut rng = Rng(1);
    let (mut inside, mut outside) = (0, 0);
    for _ in 0..2000 {
        let x = random_point(&mut rng);
        let w = Vector2::new(rng.range(-80.0, 80.0), rng.range(-20.0, 200.0));
        let wm = r.structure_matrix(x);
        let (a, bb, c, d) = (wm[(0, 0)], wm[(0, 1)], wm[(1, 0)], wm[(1, 1)]);
        let det = a * d - bb * c;
        let t1 = (w.x * d - bb * w.y) / det;
        let t2 = (a * w.y - c * w.x) / det;
        let within = |t: f64| t >= b.min_n() + 1e-6 && t <= b.max_n() - 1e-6;
        let outside_by = |t: f64| t < b.min_n() - 1e-6 || t > b.max_n() + 1e-6;
        if within(t1) && within(t2) {
            inside += 1;
            for t in [r.distribute_exact(x, w).unwrap(), r.distribute(x, w).unwrap()] {
                assert!((t[0] - t1).abs() < 1e-9 * b.max_n() && (t[1] - t2).abs() < 1e-9 * b.max_n());
            }
        } else if outside_by(t1) || outside_by(t2) {
            outside += 1;
            assert!(
                r.distribute_exact(x, w).is_err(),
                "{x:?} {w:?}: Cramer gives {t1}, {t2}"
            );
        }
    }
    assert!(inside > 300 && outside > 300, "{inside} {outside}");
}

#[test]
fn exact_distribution_finds_tensions_exactly_where_the_zonotope_holds_the_wrench() {
    let mut rng = Rng(2);
    for r in robots() {
        let b = r.params.limits;
        let (mut yes, mut no) = (0, 0);
        for _ in 0..3000 {
            let x = random_point(&mut rng);
            if r.is_degenerate(x) {
                continue;
            }
            let w = Vector2::new(rng.range(-250.0, 250.0), rng.range(-250.0, 350.0));
            let margin = zonotope_margin(&r.structure_matrix(x), b.min_n(), b.max_n(), w);
            match r.distribute_exact(x, w) {
                Ok(t) => {
                    assert!(
                        margin > -1e-6,
                        "{}: tensions found outside the zonotope ({margin})",
                        r.params.name
                    );
                    check_solution(&r, x, w, &t);
                    yes += 1;
                }
                Err(_) => {
                    assert!(
                        margin < 1e-6,
                        "{}: zonotope holds {w:?} at {x:?} ({margin}) but no tensions",
                        r.params.name
                    );
                    no += 1;
                }
            }
        }
        assert!(
            yes > 200 && no > 200,
            "{}: {yes} feasible, {no} not",
            r.params.name
        );
    }
}

/// An orthonormal basis of the null space of W (m - 2 columns), by SVD.
fn null_basis(wm: &DMatrix<f64>) -> DMatrix<f64> {
    let m = wm.ncols();
    // complete W^T's column space: project the unit vectors out of it (Gram-Schmidt)
    let mut basis: Vec<DVector<f64>> = (0..2).map(|r| wm.row(r).transpose()).collect();
    // orthonormalise the two rows first
    let q0 = basis[0].normalize();
    let q1 = (&basis[1] - &q0 * q0.dot(&basis[1])).normalize();
    basis = vec![q0, q1];
    let mut null = Vec::new();
    for k in 0..m {
        let mut e = DVector::zeros(m);
        e[k] = 1.0;
        for q in basis.iter().chain(null.iter()) {
            e -= q * q.dot(&e);
        }
        if e.norm() > 1e-6 {
            null.push(e.normalize());
        }
    }
    DMatrix::from_columns(&null[..m - 2])
}

#[test]
fn exact_distribution_is_the_optimum_of_a_dense_search_of_the_null_space() {
    // T = T_p + N z, T_p the least-norm solution about T_mid; |T - T_mid|^2 = |T_p - T_mid|^2 + |z|^2.
    // Dense search over z (1-D for m = 3, 2-D for m = 4): the exact method must find tensions iff the
    // search does (away from the boundary) and its cost must not exceed the search's best.
    let mut rng = Rng(3);
    for r in robots()
        .into_iter()
        .filter(|r| r.cable_count() == 3 || r.cable_count() == 4)
    {
        let m = r.cable_count();
        let b = r.params.limits;
        let (lo, hi) = (b.min_n(), b.max_n());
        let mid = 0.5 * (lo + hi);
        let mut compared = 0;
        for _ in 0..60 {
            let x = random_point(&mut rng);
            if r.is_degenerate(x) {
                continue;
            }
            let w = Vector2::new(rng.range(-150.0, 150.0), rng.range(-50.0, 250.0));
            let wm = r.structure_matrix(x);
            let pinv = wm.transpose() * (&wm * wm.transpose()).try_inverse().unwrap();
            let tmid = DVector::from_element(m, mid);
            let tp = &tmid + &pinv * (DVector::from_column_slice(w.as_slice()) - &wm * &tmid);
            let nb = null_basis(&wm);
            let zmax = (m as f64).sqrt() * (hi - lo);
            let steps: usize = if m == 3 { 40_001 } else { 601 };
            let h = 2.0 * zmax / (steps - 1) as f64;
            let mut best = f64::INFINITY;
            let mut strictly_inside = false;
            let mut visit = |z: &DVector<f64>| {
                let t = &tp + &nb * z;
                let slack = t
                    .iter()
                    .map(|&v| (v - lo).min(hi - v))
                    .fold(f64::INFINITY, f64::min);
                if slack >= 0.0 {
                    best = best.min((&t - &tmid).norm_squared());
                }
                if slack > 1e-3 * hi {
                    strictly_inside = true;
                }
            };
            if m == 3 {
                for i in 0..steps {
                    visit(&DVector::from_element(1, -zmax + h * i as f64));
                }
            } else {
                for i in 0..steps {
                    for j in 0..steps {
                        visit(&DVector::from_vec(vec![
                            -zmax + h * i as f64,
                            -zmax + h * j as f64,
                        ]));
                    }
                }
            }
            match r.distribute_exact(x, w) {
                Ok(t) => {
                    let cost = (&t - &tmid).norm_squared();
                    assert!(
                        cost <= best + 1e-6 * hi * hi,
                        "{}: exact {cost} > search {best}",
                        r.params.name
                    );
                    // and the search comes close to it (grid spacing h in z)
                    if best.is_finite() {
                        assert!(
                            best - cost < 2.0 * h * (cost.sqrt() + h) + 1e-9,
                            "{}: {best} vs {cost}",
                            r.params.name
                        );
                    }
                    compared += 1;
                }
                Err(_) => assert!(
                    !strictly_inside,
                    "{}: search finds tensions at {x:?} for {w:?}",
                    r.params.name
                ),
            }
        }
        assert!(compared > 10, "{}: {compared}", r.params.name);
    }
}

#[test]
fn exact_distribution_satisfies_the_kkt_conditions_of_its_qp() {
    // T - T_mid = W^T nu + mu, mu_i = 0 for free cables, >= 0 at t_min ... written as
    // g_i = (T - T_mid - W^T nu)_i: 0 if free, >= 0 at t_min, <= 0 at t_max. nu from the free cables
    // by least squares (checked where they have rank 2).
    let mut rng = Rng(4);
    let mut checked = 0;
    for r in robots().into_iter().filter(|r| r.cable_count() > 2) {
        let b = r.params.limits;
        let (lo, hi) = (b.min_n(), b.max_n());
        let mid = 0.5 * (lo + hi);
        for _ in 0..3000 {
            let x = random_point(&mut rng);
            let w = Vector2::new(rng.range(-200.0, 200.0), rng.range(-100.0, 300.0));
            let Ok(t) = r.distribute_exact(x, w) else { continue };
            let wm = r.structure_matrix(x);
            let tol = 1e-7 * hi;
            let free: Vec<usize> = (0..t.len())
                .filter(|&i| t[i] > lo + tol && t[i] < hi - tol)
                .collect();
            let wf = DMatrix::from_fn(2, free.len(), |rr, k| wm[(rr, free[k])]);
            let gram = &wf * wf.transpose();
            if free.len() < 2 || gram.determinant() < 1e-6 {
                continue;
            }
            let gf = DVector::from_iterator(free.len(), free.iter().map(|&i| t[i] - mid));
            let nu = gram.try_inverse().unwrap() * (&wf * gf);
            for i in 0..t.len() {
                let gi = t[i] - mid - (wm[(0, i)] * nu[0] + wm[(1, i)] * nu[1]);
                if free.contains(&i) {
                    assert!(gi.abs() < 1e-6 * hi, "free cable {i}: {gi}");
                } else if t[i] <= lo + tol {
                    assert!(
                        gi >= -1e-6 * hi,
                        "{} cable {i} at t_min with multiplier {gi} (T = {t})",
                        r.params.name
                    );
                } else {
                    assert!(
                        gi <= 1e-6 * hi,
                        "{} cable {i} at t_max with multiplier {gi} (T = {t})",
                        r.params.name
                    );
                }
            }
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked}");
}

#[test]
fn closed_form_agrees_with_exact_where_the_closed_form_succeeds() {
    let mut rng = Rng(5);
    let (mut agree, mut cf_failed_exact_found) = (0, 0);
    for r in robots() {
        let hi = r.params.limits.max_n();
        for _ in 0..3000 {
            let x = random_point(&mut rng);
            let w = Vector2::new(rng.range(-200.0, 200.0), rng.range(-100.0, 300.0));
            match (r.distribute(x, w), r.distribute_exact(x, w)) {
                (Ok(c), Ok(e)) => {
                    check_solution(&r, x, w, &c);
                    assert!(
                        (&c - &e).amax() < 1e-7 * hi,
                        "{}: closed form {c} vs exact {e}",
                        r.params.name
                    );
                    agree += 1;
                }
                (Ok(c), Err(_)) => panic!("{}: closed form found {c} where exact says none", r.params.name),
                (Err(_), Ok(_)) => cf_failed_exact_found += 1,
                (Err(_), Err(_)) => {}
            }
        }
    }
    assert!(agree > 3000, "{agree}");
    eprintln!("closed form failed where exact found tensions: {cf_failed_exact_found}");
}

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

#[test]
fn two_cable_static_workspace_is_below_and_between_the_exits_up_to_the_overload_boundary() {
    // exits moved inside the base so that some points are above or outside them: at rest,
    // T = W^-1 (0, m g) by Cramer; feasible iff both in [t_min, t_max], overload iff both > 0 and
    // some > t_max, slack otherwise; and "both > 0" is "below the exits' line and strictly between
    // their verticals" (the payload hangs in the V of the cables).
    let mut r = load("point_mass_2cable");
    r.params.cables[0].exit_point_m = [-0.3, 0.2];
    r.params.cables[1].exit_point_m = [0.35, 0.3];
    r.params.limits = taut_robot::TensionBounds::new(0.0, 60.0).unwrap();
    let mg = r.params.payload.mass_kg * r.params.gravity_mps2.magnitude();
    let map = r.static_workspace(41, 45);
    let (a1, a2) = (Vector2::new(-0.3, 0.2), Vector2::new(0.35, 0.3));
    let mut counts = [0usize; 3];
    for p in &map.points {
        let x = Vector2::new(p.x_m, p.y_m);
        let (u1, u2) = ((a1 - x).normalize(), (a2 - x).normalize());
        let det = u1.x * u2.y - u1.y * u2.x;
        let (t1, t2) = ((0.0 * u2.y - u2.x * mg) / det, (u1.x * mg - u1.y * 0.0) / det);
        let below_between = x.x > a1.x && x.x < a2.x && (a2 - a1).perp(&(x - a1)) < 0.0;
        assert_eq!(t1 > 0.0 && t2 > 0.0, below_between, "{x:?}: {t1} {t2}");
        let expected = if t1 <= 0.0 || t2 <= 0.0 {
            SewClass::Slack
        } else if t1 > 60.0 || t2 > 60.0 {
            SewClass::Overload
        } else {
            SewClass::Feasible
        };
        if (t1.abs() > 1e-6 && t2.abs() > 1e-6) && ((t1 - 60.0).abs() > 1e-6 && (t2 - 60.0).abs() > 1e-6) {
            assert_eq!(p.class, expected, "{x:?}: {t1} {t2}");
        }
        if p.class == SewClass::Feasible {
            assert!((p.tension_n[0] - t1).abs() < 1e-9 * 60.0 && (p.tension_n[1] - t2).abs() < 1e-9 * 60.0);
        }
        counts[match p.class {
            SewClass::Feasible => 0,
            SewClass::Overload => 1,
            _ => 2,
        }] += 1;
    }
    assert!(counts.iter().all(|&c| c > 20), "{counts:?}");
    assert!((map.fraction_within_limits() - counts[0] as f64 / map.points.len() as f64).abs() < 1e-15);
    assert!((map.fraction() - (counts[0] + counts[1]) as f64 / map.points.len() as f64).abs() < 1e-15);
}

#[test]
fn static_workspace_points_by_hand() {
    // symmetric exits (-0.5, 0.554), (0.5, 0.554), m = 2 kg, limits [0, 200] N: on the axis the
    // cables share the weight, T = m g / (2 sin theta), sin theta = dy / sqrt(0.25 + dy^2); the
    // overload boundary on the axis is where sin theta = m g / 400, dy = 0.5 s / sqrt(1 - s^2).
    let r = load("point_mass_2cable");
    let mg = 2.0 * 9.81;
    for y in [-0.5, 0.0, 0.4, 0.5] {
        let dy: f64 = 0.554 - y;
        let t = mg / (2.0 * dy / (0.25 + dy * dy).sqrt());
        let (class, tn) = r.classify_static_point(Vector2::new(0.0, y));
        assert_eq!(class, SewClass::Feasible);
        assert!(
            (tn[0] - t).abs() < 1e-9 && (tn[1] - t).abs() < 1e-9,
            "{tn:?} vs {t}"
        );
    }
    let s: f64 = mg / 400.0;
    let dy_star = 0.5 * s / (1.0 - s * s).sqrt();
    assert_eq!(
        r.classify_static_point(Vector2::new(0.0, 0.554 - 1.01 * dy_star))
            .0,
        SewClass::Feasible
    );
    assert_eq!(
        r.classify_static_point(Vector2::new(0.0, 0.554 - 0.99 * dy_star))
            .0,
        SewClass::Overload
    );
    // a point right of both exits hangs from nothing: slack
    let mut wide = r.clone();
    wide.params.cables[1].exit_point_m = [0.2, 0.554];
    assert_eq!(
        wide.classify_static_point(Vector2::new(0.4, 0.0)).0,
        SewClass::Slack
    );
    // four cables from the corners: feasible at the centre with all four in bounds
    let r4 = load("point_mass_4cable");
    let (c, t4) = r4.classify_static_point(Vector2::zeros());
    assert_eq!(c, SewClass::Feasible);
    assert_eq!(t4.len(), 4);
    assert!(r4.static_workspace(20, 20).fraction() > 0.9);
}

#[test]
fn static_workspace_classes_agree_with_the_distribution_with_and_without_the_upper_bound() {
    // second formulation of the overload / slack split: the exact distribution with t_max raised
    // to 1e7 N (instead of the cone test the map uses)
    for r in robots() {
        let map = r.static_workspace(25, 25);
        let b = r.params.limits;
        let w = r.payload_wrench(Vector2::zeros());
        let mut seen = std::collections::BTreeSet::new();
        for p in &map.points {
            let x = Vector2::new(p.x_m, p.y_m);
            let within = r.distribute_exact(x, w).is_ok();
            let above = r.distribute_exact_within(x, w, b.min_n(), 1e7).is_ok();
            let expected = match (within, above) {
                (true, _) => SewClass::Feasible,
                (false, true) => SewClass::Overload,
                (false, false) => SewClass::Slack,
            };
            if p.class != SewClass::Singular {
                assert_eq!(p.class, expected, "{} at {x:?}", r.params.name);
            }
            seen.insert(format!("{:?}", p.class));
        }
        eprintln!(
            "{}: fraction {:.3}, classes {seen:?}",
            r.params.name,
            map.fraction()
        );
    }
}

/// The wrench rows of a free point payload along a path with `x'`, `x''`: the required wrench
/// `w = M (x' sdd + x'' sd^2 - g)` written out here, not taken from the model's dynamics.
fn rows_of(r: &Robot, x: Vector2<f64>, dx: Vector2<f64>, ddx: Vector2<f64>) -> Vec<taut_robot::WrenchRow> {
    let m = r.params.payload.mass_kg;
    let pw = taut_robot::PathWrench {
        a: m * dx,
        b: m * ddx,
        c: -m * r.gravity(),
    };
    r.wrench_rows(x, &pw)
}

trait ClassifyPoint {
    fn classify_static_point(&self, x: Vector2<f64>) -> (SewClass, Vec<f64>);
}

impl ClassifyPoint for Robot {
    fn classify_static_point(&self, x: Vector2<f64>) -> (SewClass, Vec<f64>) {
        taut_robot::sew::classify(self, x)
    }
}
