//! The 3-D wrench zonotope of a redundant rigid-body robot, one slab per pair of generators:
//! its facet test against an LP feasibility test (clarabel: do tensions within the bounds give the
//! wrench?) at random poses and wrenches; its rows along a path against the required wrench of the
//! motion; and the same facet code in two dimensions against the point payload's slabs.

mod common_body;

use clarabel::solver::SolverStatus;
use common_body::{clarabel_qp, load, Rng};
use nalgebra::{Vector2, Vector3};
use taut_robot::body::zonotope_facets;
use taut_robot::Robot;

#[test]
fn facet_test_agrees_with_an_lp_feasibility_test() {
    let mut rng = Rng(41);
    for name in ["kntu_planar_4cable_vertical", "kntu_planar_4cable_horizontal"] {
        let r = load(name);
        let b = r.body().unwrap();
        let (lo, hi) = (r.params.limits.min_n(), r.params.limits.max_n());
        let (mut inside, mut outside, mut boundary) = (0, 0, 0);
        for _ in 0..600 {
            let q = Vector3::new(
                rng.uniform(-0.7, 0.7),
                rng.uniform(-0.7, 0.7),
                rng.uniform(-0.6, 0.6),
            );
            let w = Vector3::new(
                rng.uniform(-80.0, 80.0),
                rng.uniform(-80.0, 80.0),
                rng.uniform(-8.0, 8.0),
            );
            let rows = b
                .wrench_rows(
                    q,
                    &taut_robot::body::BodyPathWrench {
                        a: Vector3::zeros(),
                        b: Vector3::zeros(),
                        c: w,
                    },
                )
                .unwrap();
            // a 4-cable zonotope in 3-D has at most C(4, 2) = 6 facet pairs
            assert!(rows.len() <= 6 && rows.len() >= 3, "{} rows", rows.len());
            let excess = rows
                .iter()
                .map(|row| row.excess(row.c))
                .fold(f64::NEG_INFINITY, f64::max);
            if excess.abs() < 1e-6 {
                boundary += 1;
                continue; // on the boundary: either verdict is right
            }
            let (status, _) = clarabel_qp(&b.structure_matrix(q), w.as_slice(), lo, hi, 0.0);
            match status {
                SolverStatus::Solved => {
                    inside += 1;
                    assert!(
                        excess < 0.0,
                        "{name} q {q:?} w {w:?}: LP feasible, facet excess {excess}"
                    );
                    assert!(b.wrench_feasible(q, w, 0.0).unwrap().is_ok());
                }
                SolverStatus::PrimalInfeasible => {
                    outside += 1;
                    assert!(
                        excess > 0.0,
                        "{name} q {q:?} w {w:?}: LP infeasible, facet excess {excess}"
                    );
                    assert!(b.wrench_feasible(q, w, 0.0).unwrap().is_err());
                }
                s => panic!("clarabel {s:?}"),
            }
        }
        eprintln!(
            "{name}: of 600 (pose, wrench), {inside} inside and {outside} outside by both tests, {boundary} within 1e-6 N of a facet"
        );
        assert!(
            inside > 50 && outside > 50,
            "{name}: {inside} inside, {outside} outside"
        );
    }
}

#[test]
fn path_rows_are_the_required_wrench_projected_on_the_facets() {
    // along q(s) the motion is qd = q' sd, qdd = q' sdd + q'' sd^2: the rows' a sdd + b sd^2 + c
    // must equal nu . (M qdd + h(q, qd) - g) for any (sdd, sd^2)
    let r = load("kntu_planar_4cable_vertical");
    let b = r.body().unwrap();
    let mut rng = Rng(43);
    for _ in 0..50 {
        let q = Vector3::new(
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
        );
        let dq = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-2.0, 2.0),
        );
        let ddq = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-2.0, 2.0),
        );
        let rows = b.wrench_rows(q, &b.path_wrench(q, dq, ddq)).unwrap();
        let (sd, sdd) = (rng.uniform(0.0, 2.0), rng.uniform(-3.0, 3.0));
        let w = b.required_wrench(q, dq * sd, dq * sdd + ddq * sd * sd);
        for row in &rows {
            let want = row.normal.dot(&w);
            assert!((row.value(sdd, sd * sd) - want).abs() < 1e-9 * want.abs().max(1.0));
        }
    }
}

#[test]
fn the_facet_code_in_two_dimensions_gives_the_point_payloads_slabs() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots");
    for name in [
        "point_mass_3cable",
        "point_mass_4cable",
        "point_mass_4cable_horizontal",
    ] {
        let r = Robot::load(&root.join(format!("{name}.toml"))).unwrap();
        let (lo, hi) = (r.params.limits.min_n(), r.params.limits.max_n());
        for x in [
            Vector2::new(0.0, 0.0),
            Vector2::new(0.2, -0.1),
            Vector2::new(-0.3, 0.2),
        ] {
            let facets = zonotope_facets(&r.structure_matrix(x), lo, hi);
            let zero = taut_robot::PathWrench {
                a: Vector2::zeros(),
                b: Vector2::zeros(),
                c: Vector2::zeros(),
            };
            let slabs = r.wrench_rows(x, &zero);
            // every distinct slab of the point code is a facet of the general code (normals up to sign)
            for s in &slabs {
                let f = facets
                    .iter()
                    .find(|f| (f.normal[0] * s.normal.x + f.normal[1] * s.normal.y).abs() > 1.0 - 1e-12)
                    .unwrap_or_else(|| panic!("{name} {x:?}: no facet along {:?}", s.normal));
                let sign = f.normal[0] * s.normal.x + f.normal[1] * s.normal.y;
                let (flo, fhi) = if sign > 0.0 { (f.lo, f.hi) } else { (-f.hi, -f.lo) };
                assert!(
                    (flo - s.lo).abs() < 1e-9 * hi && (fhi - s.hi).abs() < 1e-9 * hi,
                    "{name}: [{flo}, {fhi}] vs [{}, {}]",
                    s.lo,
                    s.hi
                );
            }
            assert!(facets.len() <= slabs.len());
        }
    }
}
