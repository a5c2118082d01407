//! The point-mass robot files load, and the tension distribution balances the static wrench,
//! checked by virtual work (finite differences of the cable lengths, not the unit vectors the
//! distribution uses).

use nalgebra::Vector2;
use std::path::Path;
use taut_robot::Robot;

fn load(name: &str) -> Robot {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml"));
    let r = Robot::load(&p).unwrap();
    assert!(r.arm().is_none());
    r
}

#[test]
fn static_tensions_satisfy_virtual_work_for_two_three_and_four_cables() {
    for (name, m) in [
        ("point_mass_2cable", 2),
        ("point_mass_3cable", 3),
        ("point_mass_4cable", 4),
    ] {
        let r = load(name);
        assert_eq!(r.cable_count(), m);
        for x in [
            Vector2::new(0.0, 0.0),
            Vector2::new(0.2, -0.1),
            Vector2::new(-0.3, 0.25),
        ] {
            let w = r.payload_wrench(Vector2::zeros());
            let t = r.distribute(x, w).unwrap();
            // sum_i T_i dl_i/dx = m g (vector), dl_i/dx by central differences of |A_i - x|
            let h = 1e-6;
            for axis in [Vector2::x(), Vector2::y()] {
                let (lp, lm) = (r.lengths(x + h * axis), r.lengths(x - h * axis));
                let work: f64 = (0..m).map(|i| t[i] * (lp[i] - lm[i]) / (2.0 * h)).sum();
                let expected = r.params.payload.mass_kg * r.gravity().dot(&axis);
                assert!(
                    (work - expected).abs() < 1e-6 * 200.0,
                    "{name} at {x:?}: {work} vs {expected}"
                );
            }
            let b = r.params.limits;
            assert!(
                t.iter().all(|&v| v >= b.min_n() - 1e-9 && v <= b.max_n() + 1e-9),
                "{name}: {t}"
            );
        }
    }
}
