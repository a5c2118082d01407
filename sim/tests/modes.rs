//! The drive-cable modes' damping ratio (`taut_sim::modes`), computed once, against a closed form:
//! with every other cable made soft, cable `i` and its pulley are a two-mass oscillator, the
//! pulley `m_p = J / r^2` against the payload's effective mass along the cable
//! `m_e = 1 / (e^T M_x^-1 e)`: `w^2 = k / mu`, `zeta = c_tot / (2 sqrt(k mu))` with the reduced
//! mass `mu = m_p m_e / (m_p + m_e)` (the pulley's viscous part, tiny, counted on the pulley).

mod common;

use taut_sim::modes::drive_cable_modes;
use taut_sim::prelude::*;

#[test]
fn one_stiff_cable_is_the_two_mass_oscillator() {
    for (name, robot) in common::robots() {
        let x = if robot.arm().is_some() {
            Vector2::new(0.1, -0.3)
        } else {
            Vector2::new(0.1, -0.1)
        };
        for i in 0..robot.cable_count() {
            let mut soft = robot.clone();
            for (j, c) in soft.params.cables.iter_mut().enumerate() {
                if j != i {
                    c.youngs_modulus_pa *= 1e-9;
                    c.damping_ns_per_m *= 1e-9;
                }
            }
            let modes = drive_cable_modes(&soft, x, 1.0).unwrap();
            let fast = modes.last().unwrap();
            let c = &robot.params.cables[i];
            let to_exit = Vector2::from(c.exit_point_m) - x;
            let e = to_exit / to_exit.norm();
            let inertia = robot.dynamics(x).unwrap().inertia;
            let m_e = 1.0 / (e.transpose() * inertia.try_inverse().unwrap() * e)[(0, 0)];
            let m_p = c.pulley_inertia_kgm2 / c.pulley_radius_m.powi(2);
            let mu = m_p * m_e / (m_p + m_e);
            let k = c.axial_rigidity_n() / (to_exit.norm() + c.route_length_m);
            let f = (k / mu).sqrt() / std::f64::consts::TAU;
            // the pulley's viscous cv / r^2 acts on the pulley alone: to first order it adds
            // (cv / r^2) (mu / m_p)^2 to the cable's c in the relative coordinate
            let c_tot =
                c.damping_ns_per_m + c.pulley_damping_nms / c.pulley_radius_m.powi(2) * (mu / m_p).powi(2);
            let zeta = c_tot / (2.0 * (k * mu).sqrt());
            println!(
                "{name} cable {i}: {:.2} Hz (closed form {f:.2}), zeta {:.4} ({zeta:.4})",
                fast.frequency_hz, fast.damping_ratio
            );
            assert!((fast.frequency_hz - f).abs() < 1e-3 * f, "{name} cable {i}");
            assert!(
                (fast.damping_ratio - zeta).abs() < 2e-3 * zeta + 1e-6,
                "{name} cable {i}"
            );
        }
    }
}

#[test]
fn the_paper_machine_s_damping_ratio_as_stated() {
    // docs/model.md section 10.2 states the range over the paper's workspace points of T1 and T2:
    // 77-106 Hz; 150 N s/m gives 29-37 % of critical damping, 10 N s/m (the realistic file)
    // 2.0-2.5 %
    let robot = common::robot();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    let (mut flo, mut fhi) = (f64::INFINITY, 0.0f64);
    for x in paper_points() {
        for mode in drive_cable_modes(&robot, x, 1.0).unwrap() {
            lo = lo.min(mode.damping_ratio);
            hi = hi.max(mode.damping_ratio);
            flo = flo.min(mode.frequency_hz);
            fhi = fhi.max(mode.frequency_hz);
        }
    }
    println!("padova_2cable: zeta {lo:.4}-{hi:.4}, {flo:.1}-{fhi:.1} Hz");
    let realistic = common::load("padova_2cable_realistic");
    let (mut rlo, mut rhi) = (f64::INFINITY, 0.0f64);
    for x in paper_points() {
        for mode in drive_cable_modes(&realistic, x, 1.0).unwrap() {
            rlo = rlo.min(mode.damping_ratio);
            rhi = rhi.max(mode.damping_ratio);
        }
    }
    println!("padova_2cable_realistic: zeta {rlo:.4}-{rhi:.4}");
    assert!(lo >= 0.285 && hi <= 0.375, "{lo} {hi}");
    assert!(flo >= 76.5 && fhi <= 106.5, "{flo} {fhi}");
    assert!(rlo >= 0.0195 && rhi <= 0.025, "{rlo} {rhi}");
}

/// Where the paper's T1 and T2 go (30 samples each).
fn paper_points() -> Vec<Vector2<f64>> {
    let robot = common::robot();
    [common::t1(&robot), common::t2(&robot)]
        .iter()
        .flat_map(|p| {
            (0..=30)
                .map(|k| p.sample(p.tf_s * k as f64 / 30.0).x)
                .collect::<Vec<_>>()
        })
        .collect()
}
