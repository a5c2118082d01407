//! The static workspace of a payload on a passive chain (`robot/src/chain/workspace.rs`), each
//! fact by an independent route: the paper's arm written as a chain (`ChainParams::from_arm`) maps
//! as the `[arm]` robot's own map does on the same grid, with its two cables and with a third (a
//! second formulation: the arm's Cartesian `W(x) T = w_0` with the arm's weight felt at the tip,
//! against the chain's joint-space `W(q) T = g(q)`); at feasible points of the library hybrid and
//! of every determinate chain the static tensions balance gravity by virtual work (finite
//! differences of the potential energy and of the cable lengths of the tests' own geometry,
//! `dV/dq + (dl/dq)^T T = 0`, apart from the structure matrix); the orientation a map takes.

mod common_chain;

use common_chain::{every_chain, geometry, lengths, Lcg};
use nalgebra::{DVector, Vector2};
use taut_robot::chain::{chain_orientation_map, chain_sew_map, Chain, ChainParams, RestOrientation};
use taut_robot::sew::{sew_map, SewClass};
use taut_robot::Robot;

fn load(name: &str) -> Robot {
    Robot::load(std::path::Path::new(&format!("../assets/robots/{name}.toml"))).unwrap()
}

/// The Padova robot and the same machine on a two-link chain; with a third cable from the bottom
/// middle of the base polygon if `third`.
fn padova_pair(third: bool) -> (Robot, Robot) {
    let mut p = load("padova_2cable").params;
    if third {
        let mut c = p.cables[0].clone();
        c.name = "bottom".into();
        c.exit_point_m = [0.05, -p.base.height_m / 2.0];
        p.cables.push(c);
        p.limits = taut_robot::bounds::TensionBounds::new(2.0, 120.0).unwrap();
    }
    let arm = Robot::new(p.clone());
    p.chain = Some(ChainParams::from_arm(p.arm.as_ref().unwrap(), p.payload.mass_kg));
    p.arm = None;
    (arm, Robot::new(p))
}

#[test]
fn the_papers_arm_as_a_chain_maps_as_the_arm() {
    for third in [false, true] {
        let (arm, chain) = padova_pair(third);
        let (nx, ny) = (72, 112);
        let a = sew_map(&arm, nx, ny);
        let c = chain_sew_map(&chain, None, nx, ny).unwrap().unwrap();
        assert_eq!(c.map.points.len(), a.points.len());
        let (mut same, mut worst) = (0, 0.0f64);
        let mut differ = Vec::new();
        for (p, q) in a.points.iter().zip(&c.map.points) {
            assert_eq!((p.x_m, p.y_m), (q.x_m, q.y_m));
            if p.class != q.class {
                differ.push((p.x_m, p.y_m, p.class, q.class));
                continue;
            }
            same += 1;
            // the unique tensions everywhere they are defined; with a third cable the
            // distribution's where feasible (the arm reports its minimum-norm tensions elsewhere)
            if third && p.class != SewClass::Feasible {
                continue;
            }
            for (ta, tc) in p.tension_n.iter().zip(&q.tension_n) {
                assert_eq!(
                    ta.is_finite(),
                    tc.is_finite(),
                    "({}, {}): {ta} {tc}",
                    p.x_m,
                    p.y_m
                );
                if ta.is_finite() {
                    worst = worst.max((ta - tc).abs() / ta.abs().max(1.0));
                }
            }
        }
        let count = |m: &taut_robot::sew::SewMap, k| m.count(k);
        eprintln!(
            "third cable {third}: {same} of {} points of the same class, worst tension difference {worst:.2e} \
             (relative); feasible {} / {}, unreachable {}",
            a.points.len(),
            count(&a, SewClass::Feasible),
            count(&c.map, SewClass::Feasible),
            count(&c.map, SewClass::Unreachable)
        );
        assert!(
            differ.is_empty(),
            "{} points differ: {:?}",
            differ.len(),
            &differ[..differ.len().min(8)]
        );
        assert!(worst < 1e-7, "tensions differ by {worst:.2e}");
        assert!(count(&a, SewClass::Feasible) > a.points.len() / 10);
        // every reachable point's coordinates put the chain's end there
        let ch = chain.chain().unwrap().unwrap();
        for (p, q) in c.map.points.iter().zip(&c.q_rad) {
            if p.class != SewClass::Unreachable {
                let end = ch.fk(&DVector::from_column_slice(q)).end;
                assert!((end - Vector2::new(p.x_m, p.y_m)).norm() < 1e-12);
            }
        }
    }
}

/// `dV/dq_j + sum_i T_i dl_i/dq_j` by central differences of the tests' geometry, and its scale
/// (the sum of the magnitudes of its terms).
fn virtual_work(c: &Chain, q: &DVector<f64>, t: &[f64]) -> Vec<(f64, f64)> {
    let h = 1e-6;
    let potential = |q: &DVector<f64>| -> f64 {
        geometry(c, q)
            .masses
            .iter()
            .map(|&(m, _, x, _)| -m * c.gravity.dot(&x))
            .sum()
    };
    (0..q.len())
        .map(|j| {
            let (mut a, mut b) = (q.clone(), q.clone());
            a[j] += h;
            b[j] -= h;
            let dv = (potential(&a) - potential(&b)) / (2.0 * h);
            let (la, lb) = (lengths(c, &a), lengths(c, &b));
            let terms: Vec<f64> = (0..t.len()).map(|i| t[i] * (la[i] - lb[i]) / (2.0 * h)).collect();
            let scale = dv.abs() + terms.iter().map(|v| v.abs()).sum::<f64>();
            (dv + terms.iter().sum::<f64>(), scale)
        })
        .collect()
}

fn assert_balanced(what: &str, c: &Chain, q: &DVector<f64>, t: &[f64], lo: f64, hi: f64) -> f64 {
    for &v in t {
        assert!(
            v >= lo - 1e-9 && v <= hi + 1e-9,
            "{what}: tension {v} outside [{lo}, {hi}]"
        );
    }
    let mut worst = 0.0f64;
    for (r, scale) in virtual_work(c, q, t) {
        assert!(scale > 0.0, "{what}: no virtual work at all");
        worst = worst.max(r.abs() / scale);
    }
    assert!(
        worst < 1e-7,
        "{what}: virtual work off by {worst:.2e} of its terms at q = {q:?}"
    );
    worst
}

#[test]
fn the_hybrids_static_tensions_balance_gravity_by_virtual_work() {
    let robot = load("hybrid_3link_welded_3cable");
    let chain = robot.chain().unwrap().unwrap();
    assert_eq!(chain.rest_orientation(), RestOrientation::Given);
    let b = robot.params.limits;
    let mut rng = Lcg(11);
    for phi in [0.0, 0.3, -0.4] {
        let map = chain_sew_map(&robot, Some(phi), 41, 41).unwrap().unwrap();
        let feasible: Vec<usize> = (0..map.map.points.len())
            .filter(|&k| map.map.points[k].class == SewClass::Feasible)
            .collect();
        assert!(
            feasible.len() > 50,
            "phi {phi}: {} feasible points",
            feasible.len()
        );
        let mut worst = 0.0f64;
        for _ in 0..40 {
            let k = feasible[(rng.next() * feasible.len() as f64) as usize];
            let q = DVector::from_column_slice(&map.q_rad[k]);
            assert!((chain.payload_phi(&q).unwrap() - phi).abs() < 1e-12);
            let t = &map.map.points[k].tension_n;
            worst = worst.max(assert_balanced("hybrid", &chain, &q, t, b.min_n(), b.max_n()));
        }
        eprintln!(
            "hybrid at {phi} rad: {} feasible of 1681, virtual work within {worst:.2e}",
            feasible.len()
        );
        // a slack point's unique tensions balance gravity too, one of them at or below the floor
        if let Some(k) = (0..map.map.points.len()).find(|&k| map.map.points[k].class == SewClass::Slack) {
            let q = DVector::from_column_slice(&map.q_rad[k]);
            let t = &map.map.points[k].tension_n;
            assert!(t.iter().any(|&v| v <= b.min_n()));
            for (r, scale) in virtual_work(&chain, &q, t) {
                assert!(r.abs() <= 1e-7 * scale);
            }
        }
    }
}

#[test]
fn every_chains_feasible_rest_balances_gravity_by_virtual_work() {
    let (lo, hi) = (1.0, 400.0);
    let mut rng = Lcg(5);
    for (name, c) in every_chain() {
        let (mut found, mut classes) = (0, std::collections::BTreeMap::new());
        for _ in 0..3000 {
            if found >= 20 {
                break;
            }
            let q0 = rng.vector(c.freedom(), -3.1, 3.1);
            let pose = c.fk(&q0);
            let phi = match c.rest_orientation() {
                RestOrientation::Given => pose.phi,
                _ => None,
            };
            let rest = c.classify_at_rest(pose.end, phi, lo, hi);
            *classes.entry(format!("{:?}", rest.class)).or_insert(0) += 1;
            if rest.class != SewClass::Feasible {
                continue;
            }
            let q = DVector::from_column_slice(&rest.q_rad);
            assert!((c.fk(&q).end - pose.end).norm() < 1e-9, "{name}");
            assert_balanced(name, &c, &q, &rest.tension_n, lo, hi);
            found += 1;
        }
        assert!(found > 0, "{name}: no feasible rest found: {classes:?}");
    }
}

#[test]
fn a_map_takes_an_orientation_exactly_where_the_pose_has_one() {
    let (_, padova) = padova_pair(false);
    let e = chain_sew_map(&padova, Some(0.0), 4, 4)
        .unwrap()
        .unwrap_err()
        .to_string();
    assert!(e.contains("free and carries no moment"), "{e}");
    assert!(chain_orientation_map(&padova, &[0.0, 0.1], 4, 4)
        .unwrap()
        .is_err());
    assert!(chain_sew_map(&padova, None, 4, 4).unwrap().is_ok());
    let hybrid = load("hybrid_3link_welded_3cable");
    assert!(chain_sew_map(&hybrid, None, 4, 4).unwrap().is_err());
    // the total-orientation map's counts against the maps at each orientation
    let phis = [-0.2, 0.0, 0.2];
    let total = chain_orientation_map(&hybrid, &phis, 21, 21).unwrap().unwrap();
    let maps: Vec<_> = phis
        .iter()
        .map(|&p| chain_sew_map(&hybrid, Some(p), 21, 21).unwrap().unwrap())
        .collect();
    for (k, p) in total.points.iter().enumerate() {
        let feasible = maps
            .iter()
            .filter(|m| m.map.points[k].class == SewClass::Feasible)
            .count();
        assert_eq!(p.feasible, feasible);
    }
    assert!(chain_sew_map(&load("padova_2cable"), None, 4, 4).is_none());
}
