//! The workspace maps of a rigid body against a second route: at random grid points and
//! orientations, clarabel's feasibility LP (`W T = -g`, `T` in the bounds, or `T >= t_min`
//! alone) decides the class; the map's classes must agree wherever the LP is not within a
//! micro-newton of the boundary. And the symmetric KNTU vertical platform at `phi = 0` has a
//! map symmetric in x, its mirror at `-phi`.

mod common_body;

use clarabel::solver::SolverStatus;
use common_body::{clarabel_qp, load, Rng, BODY_ROBOTS};
use nalgebra::Vector3;
use taut_robot::body::{body_sew_map, orientation_map, orientations};
use taut_robot::sew::SewClass;
use taut_robot::Robot;

fn solved(s: SolverStatus) -> bool {
    matches!(s, SolverStatus::Solved | SolverStatus::AlmostSolved)
}

/// The class by the LP, or `None` within `delta` of a boundary.
fn lp_class(r: &Robot, q: Vector3<f64>) -> Option<SewClass> {
    let body = r.body().unwrap();
    let wm = body.structure_matrix(q);
    let w = -body.gravity_wrench(q.z);
    let b = r.params.limits;
    let (lo, hi) = (b.min_n(), b.max_n());
    let delta = 1e-6 * (hi - lo);
    let feasible = |lo: f64, hi: f64| solved(clarabel_qp(&wm, w.as_slice(), lo, hi, 0.0).0);
    if feasible(lo + delta, hi - delta) {
        return Some(SewClass::Feasible);
    }
    if feasible(lo - delta, hi + delta) {
        return None;
    }
    // no upper bound: a bound far above any tension of the grid
    let big = 1e6 * hi;
    if feasible(lo + delta, big) {
        Some(SewClass::Overload)
    } else if feasible(lo - delta, big) {
        None
    } else {
        Some(SewClass::Slack)
    }
}

#[test]
fn map_classes_agree_with_an_lp_at_random_grid_points() {
    let mut rng = Rng(20);
    let (nx, ny) = (40, 40);
    for name in BODY_ROBOTS {
        let r = load(name);
        let mut counts = [0usize; 3];
        let mut skipped = 0;
        for _ in 0..12 {
            let phi = rng.uniform(-0.6, 0.6);
            let map = body_sew_map(&r, phi, nx, ny).unwrap();
            for _ in 0..25 {
                let k = (rng.uniform(0.0, (nx * ny) as f64) as usize).min(nx * ny - 1);
                let p = &map.points[k];
                if p.class == SewClass::Singular {
                    skipped += 1;
                    continue;
                }
                let Some(want) = lp_class(&r, Vector3::new(p.x_m, p.y_m, phi)) else {
                    skipped += 1;
                    continue;
                };
                assert_eq!(
                    p.class, want,
                    "{name}: ({}, {}, {phi}): map {:?}, LP {want:?}",
                    p.x_m, p.y_m, p.class
                );
                counts[match want {
                    SewClass::Feasible => 0,
                    SewClass::Overload => 1,
                    _ => 2,
                }] += 1;
            }
        }
        println!(
            "{name}: 300 random grid points: feasible {}, overload {}, slack {} agree with the LP; {skipped} on a boundary or singular",
            counts[0], counts[1], counts[2]
        );
        assert!(
            counts[0] > 0 && counts[0] + counts[1] + counts[2] >= 250,
            "{name}: {counts:?}"
        );
    }
}

#[test]
fn the_symmetric_platform_has_a_map_symmetric_in_x() {
    let r = load("kntu_planar_4cable_vertical");
    let (nx, ny) = (60, 56);
    let map = body_sew_map(&r, 0.0, nx, ny).unwrap();
    let class = |m: &taut_robot::sew::SewMap, ix: usize, iy: usize| m.points[iy * nx + ix].class;
    let mut mismatched = 0;
    for iy in 0..ny {
        for ix in 0..nx {
            mismatched += usize::from(class(&map, ix, iy) != class(&map, nx - 1 - ix, iy));
        }
    }
    let left = (0..ny)
        .flat_map(|iy| (0..nx / 2).map(move |ix| (ix, iy)))
        .filter(|&(ix, iy)| class(&map, ix, iy) == SewClass::Feasible)
        .count();
    let right = (0..ny)
        .flat_map(|iy| (nx / 2..nx).map(move |ix| (ix, iy)))
        .filter(|&(ix, iy)| class(&map, ix, iy) == SewClass::Feasible)
        .count();
    println!(
        "KNTU vertical at phi = 0: fraction {:.4}, within the bounds {:.4}; feasible cells left {left}, right {right}; {mismatched} cells differ from their mirror",
        map.fraction(),
        map.fraction_within_limits()
    );
    assert_eq!(left, right);
    assert!(left > 0);
    assert_eq!(mismatched, 0);
    // the mirror of the map at phi is the map at -phi
    let (a, b) = (
        body_sew_map(&r, 0.3, nx, ny).unwrap(),
        body_sew_map(&r, -0.3, nx, ny).unwrap(),
    );
    let differ = (0..ny)
        .flat_map(|iy| (0..nx).map(move |ix| (ix, iy)))
        .filter(|&(ix, iy)| class(&a, ix, iy) != class(&b, nx - 1 - ix, iy))
        .count();
    assert_eq!(
        differ, 0,
        "the map at 0.3 rad is not the mirror of the map at -0.3 rad"
    );
}

#[test]
fn the_total_orientation_map_is_the_intersection_of_the_maps() {
    let r = load("kntu_planar_4cable_vertical");
    let (nx, ny) = (24, 24);
    let phis = orientations(-0.4, 0.4, 5);
    let tow = orientation_map(&r, &phis, nx, ny).unwrap();
    let maps: Vec<_> = phis
        .iter()
        .map(|&p| body_sew_map(&r, p, nx, ny).unwrap())
        .collect();
    for (k, p) in tow.points.iter().enumerate() {
        let feasible: Vec<bool> = maps
            .iter()
            .map(|m| m.points[k].class == SewClass::Feasible)
            .collect();
        assert_eq!(p.feasible, feasible.iter().filter(|&&f| f).count());
        if let Some([a, b]) = p.range_rad {
            let (ia, ib) = (
                phis.iter().position(|&x| x == a).unwrap(),
                phis.iter().position(|&x| x == b).unwrap(),
            );
            assert!(feasible[ia..=ib].iter().all(|&f| f));
        }
    }
    let all = tow.fraction_all();
    let smallest = maps
        .iter()
        .map(|m| m.fraction_within_limits())
        .fold(1.0, f64::min);
    println!(
        "KNTU vertical, 5 orientations in [-0.4, 0.4] rad: total-orientation fraction {all:.4}, some {:.4}, smallest single-orientation fraction {smallest:.4}",
        tow.fraction_some()
    );
    assert!(all <= smallest && all > 0.0);
}
