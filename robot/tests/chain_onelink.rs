//! The library's one-link chain (`assets/robots/boom_1link_pivot_2cable.toml`: a luffing boom
//! with a platform pivoting at its tip, two cables) against hand derivations, with every number
//! read from the file's text (`toml`), not from the model's parameters:
//!
//! * the static tensions from two moment balances, the platform's about its pivot and the whole
//!   machine's about the boom's foot (`sum_i T_i r_i x u_i + sum_b r_b x m_b g = 0`), solved by
//!   Cramer's rule, against the model's `W(q)^-1 g(q)` over the useful region the file states;
//! * the mass matrix of the compound double pendulum in closed form;
//! * the two small-oscillation periods of the machine hanging free (no cable pulling), from
//!   `det(K - w^2 M) = 0` with the closed-form `K = diag((m1 c1 + M l) g, M g c)`, against the
//!   model's `M` and the finite differences of its gravity terms;
//! * the file's claims: tensions within the bounds over the region, positive both, and the
//!   cables losing the boom's moment where the file says (the determinant of the balances
//!   changes sign between 60 and 75 deg at phi = 0).

use nalgebra::{DMatrix, DVector, Vector2};
use std::path::Path;
use taut_robot::Robot;

const FILE: &str = "../assets/robots/boom_1link_pivot_2cable.toml";

/// The file's numbers, read from its text.
struct Boom {
    g: f64,
    foot: Vector2<f64>,
    length: f64,
    link_mass: f64,
    link_com: f64,
    link_inertia: f64,
    mass: f64,
    inertia: f64,
    com: Vector2<f64>,
    attachments: Vec<Vector2<f64>>,
    exits: Vec<Vector2<f64>>,
    bounds: (f64, f64),
}

fn pair(v: &toml::Value) -> Vector2<f64> {
    let a = v.as_array().unwrap();
    Vector2::new(a[0].as_float().unwrap(), a[1].as_float().unwrap())
}

fn boom() -> Boom {
    let t: toml::Value = toml::from_str(&std::fs::read_to_string(FILE).unwrap()).unwrap();
    let f = |v: &toml::Value| v.as_float().unwrap();
    let link = &t["chain"]["links"][0];
    let cables = t["cables"].as_array().unwrap();
    assert_eq!(t["chain"]["links"].as_array().unwrap().len(), 1);
    assert_eq!(t["chain"]["payload_joint"].as_str(), Some("pivot"));
    assert_eq!(pair(&link["com_m"]).y, 0.0);
    Boom {
        g: f(&t["gravity_mps2"]),
        foot: pair(&t["chain"]["base_joint_m"]),
        length: f(&link["length_m"]),
        link_mass: f(&link["mass_kg"]),
        link_com: pair(&link["com_m"]).x,
        link_inertia: f(&link["inertia_kgm2"]),
        mass: f(&t["payload"]["mass_kg"]),
        inertia: f(&t["payload"]["inertia_kgm2"]),
        com: pair(&t["payload"]["com_body_m"]),
        attachments: cables.iter().map(|c| pair(&c["attachment_body_m"])).collect(),
        exits: cables.iter().map(|c| pair(&c["exit_point_m"])).collect(),
        bounds: (f(&t["limits"]["tension_min_n"]), f(&t["limits"]["tension_max_n"])),
    }
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

fn rot(a: f64, v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(a.cos() * v.x - a.sin() * v.y, a.sin() * v.x + a.cos() * v.y)
}

impl Boom {
    /// The static tensions at `(q1, phi)` from the two moment balances, and their determinant.
    fn tensions(&self, q1: f64, phi: f64) -> ([f64; 2], f64) {
        let tip = self.foot + self.length * Vector2::new(q1.cos(), q1.sin());
        let down = |m: f64| Vector2::new(0.0, -m * self.g);
        // a[0][i]: cable i's moment per newton about the pivot, a[1][i]: about the foot
        let mut a = [[0.0; 2]; 2];
        for (i, (b, e)) in self.attachments.iter().zip(&self.exits).enumerate() {
            let rb = rot(phi, *b);
            let u = (e - (tip + rb)).normalize();
            a[0][i] = cross(rb, u);
            a[1][i] = cross(tip + rb - self.foot, u);
        }
        let rc = rot(phi, self.com);
        let link_com = self.link_com * Vector2::new(q1.cos(), q1.sin());
        // what the cables must supply: minus gravity's moments
        let r0 = -cross(rc, down(self.mass));
        let r1 = -cross(link_com, down(self.link_mass)) - cross(tip + rc - self.foot, down(self.mass));
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        (
            [
                (r0 * a[1][1] - a[0][1] * r1) / det,
                (a[0][0] * r1 - a[1][0] * r0) / det,
            ],
            det,
        )
    }

    /// The mass matrix of the compound double pendulum at `(q1, phi)`.
    fn mass_matrix(&self, q1: f64, phi: f64) -> DMatrix<f64> {
        let (l, m) = (self.length, self.mass);
        let u = Vector2::new(q1.cos(), q1.sin());
        let m11 = self.link_inertia + self.link_mass * self.link_com.powi(2) + m * l * l;
        let m12 = m * l * u.dot(&rot(phi, self.com));
        let m22 = self.inertia + m * self.com.norm_squared();
        DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22])
    }
}

fn model() -> taut_robot::chain::Chain {
    Robot::load(Path::new(FILE)).unwrap().chain().unwrap().unwrap()
}

#[test]
fn the_static_tensions_are_the_two_moment_balances() {
    let (b, chain) = (boom(), model());
    let (lo, hi) = b.bounds;
    let (mut worst, mut t_min, mut t_max) = (0.0f64, f64::INFINITY, 0.0f64);
    let mut n = 0;
    // the useful region the file states: q1 in -20 .. 55 deg, |phi| <= 0.3 rad
    for i in 0..=30 {
        let q1 = (-20.0 + 75.0 * i as f64 / 30.0).to_radians();
        for j in 0..=12 {
            let phi = -0.3 + 0.6 * j as f64 / 12.0;
            let (hand, _) = b.tensions(q1, phi);
            let q = DVector::from_column_slice(&[q1, phi]);
            let t = chain.tensions_for(&q, &chain.gravity_terms(&q), lo, hi).unwrap();
            for (model, hand) in t.iter().zip(hand) {
                worst = worst.max((model - hand).abs() / hand.abs());
                t_min = t_min.min(hand);
                t_max = t_max.max(hand);
            }
            n += 1;
        }
    }
    println!("{n} configurations: tensions {t_min:.2} .. {t_max:.2} N, model against the balances within {worst:.2e} relative");
    assert!(worst < 1e-10, "{worst}");
    assert!(t_min > lo && t_max < hi, "{t_min} .. {t_max} N");
    // level, the file's 9.4 .. 12.8 N over the region
    for d in [-20.0f64, 0.0, 20.0, 36.87, 55.0] {
        let (t, _) = b.tensions(d.to_radians(), 0.0);
        assert!(t.iter().all(|v| (9.4..12.8).contains(v)), "{d} deg: {t:?}");
    }
    // the cables lose the boom's moment between 60 and 75 deg (level): the balances' determinant
    // changes sign there, and the model's structure matrix loses its rank with it
    let sign = |d: f64| b.tensions(d.to_radians(), 0.0).1.signum();
    assert_ne!(sign(60.0), sign(75.0));
    let (mut a, mut z) = (60.0f64, 75.0f64);
    for _ in 0..60 {
        let m = 0.5 * (a + z);
        if sign(m) == sign(a) {
            a = m;
        } else {
            z = m;
        }
    }
    let q = DVector::from_column_slice(&[a.to_radians(), 0.0]);
    let s = chain.structure_matrix(&q).svd(false, false).singular_values;
    println!(
        "level: the cables' resultant passes the foot at q1 = {a:.4} deg; W's singular values there {:?}",
        s.as_slice()
    );
    assert!(s.min() < 1e-9 * s.max(), "{s:?}");
}

#[test]
fn the_mass_matrix_and_the_free_periods_are_the_compound_double_pendulums() {
    let (b, chain) = (boom(), model());
    let mut worst = 0.0f64;
    for (q1, phi) in [(0.3, -0.2), (-1.0, 0.5), (2.0, 1.5), (0.6435, 0.0)] {
        let q = DVector::from_column_slice(&[q1, phi]);
        let d = chain.mass_matrix(&q) - b.mass_matrix(q1, phi);
        worst = worst.max(d.abs().max() / b.mass_matrix(q1, phi).abs().max());
    }
    assert!(worst < 1e-12, "M off by {worst}");
    // hanging free: the boom straight down, the platform's centre of mass below its pivot
    let phi0 = -b.com.y.atan2(b.com.x) - std::f64::consts::FRAC_PI_2;
    let q0 = DVector::from_column_slice(&[-std::f64::consts::FRAC_PI_2, phi0]);
    let g0 = chain.gravity_terms(&q0);
    assert!(g0.norm() < 1e-12, "not an equilibrium: {g0}");
    let h = 1e-5;
    let mut k = DMatrix::zeros(2, 2);
    for j in 0..2 {
        let (mut qp, mut qm) = (q0.clone(), q0.clone());
        qp[j] += h;
        qm[j] -= h;
        k.set_column(
            j,
            &((chain.gravity_terms(&qp) - chain.gravity_terms(&qm)) / (2.0 * h)),
        );
    }
    let k = 0.5 * (&k + k.transpose());
    let periods = |m: &DMatrix<f64>, k: &DMatrix<f64>| {
        // det(K - w^2 M) = 0: a quadratic in w^2
        let a = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
        let bq =
            -(k[(0, 0)] * m[(1, 1)] + k[(1, 1)] * m[(0, 0)] - k[(0, 1)] * m[(1, 0)] - k[(1, 0)] * m[(0, 1)]);
        let c = k[(0, 0)] * k[(1, 1)] - k[(0, 1)] * k[(1, 0)];
        let r = (bq * bq - 4.0 * a * c).sqrt();
        let w2 = [(-bq - r) / (2.0 * a), (-bq + r) / (2.0 * a)];
        w2.map(|v| 2.0 * std::f64::consts::PI / v.sqrt())
    };
    let m_hand = b.mass_matrix(q0[0], q0[1]);
    let k_hand = DMatrix::from_row_slice(
        2,
        2,
        &[
            (b.link_mass * b.link_com + b.mass * b.length) * b.g,
            0.0,
            0.0,
            b.mass * b.g * b.com.norm(),
        ],
    );
    let (hand, model) = (periods(&m_hand, &k_hand), periods(&chain.mass_matrix(&q0), &k));
    println!("free periods: by hand {hand:?} s, the model {model:?} s");
    for (h, m) in hand.iter().zip(&model) {
        assert!((h - m).abs() < 1e-6 * h, "{hand:?} against {model:?}");
    }
}

/// The static workspace of one link: the ring of cells its circle crosses, each classed at the
/// circle's point nearest its centre (within the cell), the tensions there the moment balances';
/// the useful region's points all feasible, every cell off the circle unreachable.
#[test]
fn the_one_link_map_is_the_ring_of_cells_its_circle_crosses() {
    use taut_robot::chain::chain_sew_map;
    use taut_robot::sew::SewClass;
    let (b, robot) = (boom(), Robot::load(Path::new(FILE)).unwrap());
    let (nx, ny) = (70, 70);
    let map = chain_sew_map(&robot, Some(0.0), nx, ny).unwrap().unwrap();
    let (hx, hy) = (0.7 / nx as f64, 0.7 / ny as f64);
    let (mut reached, mut feasible, mut worst) = (0, 0, 0.0f64);
    for (p, q) in map.map.points.iter().zip(&map.q_rad) {
        if p.class == SewClass::Unreachable {
            // the circle does not pass through this cell's nearest point
            let d = Vector2::new(p.x_m, p.y_m) - b.foot;
            let near = b.foot + d * (b.length / d.norm());
            assert!(
                (near.x - p.x_m).abs() > hx || (near.y - p.y_m).abs() > hy,
                "{p:?}"
            );
            continue;
        }
        reached += 1;
        let tip = b.foot + b.length * Vector2::new(q[0].cos(), q[0].sin());
        assert!(
            (tip.x - p.x_m).abs() <= hx + 1e-12 && (tip.y - p.y_m).abs() <= hy + 1e-12,
            "{p:?}"
        );
        assert_eq!(q[1], 0.0);
        if p.class == SewClass::Feasible {
            feasible += 1;
            let (t, _) = b.tensions(q[0], 0.0);
            for (map, hand) in p.tension_n.iter().zip(t) {
                worst = worst.max((map - hand).abs() / hand);
            }
        }
    }
    // the useful region: the cell holding each point of the arc -20 .. 55 deg is feasible
    for i in 0..=75 {
        let a = (-20.0 + i as f64).to_radians();
        let tip = b.foot + b.length * Vector2::new(a.cos(), a.sin());
        let (ix, iy) = (
            ((tip.x + 0.7) / (2.0 * hx)) as usize,
            ((tip.y + 0.7) / (2.0 * hy)) as usize,
        );
        let p = &map.map.points[iy * nx + ix];
        assert_eq!(p.class, SewClass::Feasible, "{i} deg: {p:?}");
    }
    println!("{reached} of {} cells on the circle, {feasible} feasible; tensions within {worst:.1e} of the balances", nx * ny);
    assert!(worst < 1e-10, "{worst}");
    // half the circle lies in the base polygon (below y = -0.7 m the arc of 106 deg, left of
    // x = -0.7 m the arc of 74 deg are outside): pi l of it, and a nearly straight piece in a cell
    // is at most its diagonal long, so it crosses at least pi l / (2 sqrt(2) h) cells; at least
    // half of them hold the point nearest their centre
    let crossed = std::f64::consts::PI * b.length / (2.0 * std::f64::consts::SQRT_2 * hx);
    assert!(
        reached as f64 >= 0.5 * crossed,
        "{reached} cells reached, {crossed:.0} crossed at least"
    );
}
