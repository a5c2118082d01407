//! Shared fixtures of the chain tests: chain robots built in code on robot files of
//! `assets/robots/` (their cables, drives and limits), a world of one at rest with its drives
//! locked, and the model's elastic generalised force.
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector, Vector2};
use std::path::Path;
use taut_robot::chain::{Chain, ChainBody, ChainParams, ChainPayload, LinkParams};
use taut_robot::params::ElbowBranch;
use taut_robot::Robot;
use taut_sim::prelude::*;

/// The robot `assets/robots/{name}.toml`.
pub fn load(name: &str) -> Robot {
    let path = format!("{}/../assets/robots/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Robot::load(Path::new(&path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// A uniform bar of `length_m` and `mass_kg` (centre of mass at its middle, `m l^2 / 12`),
/// with a joint encoder of `counts` per revolution if given.
pub fn bar(length_m: f64, mass_kg: f64, counts: Option<u32>) -> LinkParams {
    LinkParams {
        length_m,
        mass_kg,
        com_m: [0.5 * length_m, 0.0],
        inertia_kgm2: mass_kg * length_m * length_m / 12.0,
        encoder_counts_per_rev: counts,
    }
}

/// The body of `suspended_3cable_body.toml` (its mass, inertia, centre of mass, attachments).
fn suspended_body(robot: &Robot) -> ChainBody {
    let p = &robot.params;
    let b = p.payload.body.as_ref().unwrap();
    ChainBody {
        mass_kg: p.payload.mass_kg,
        inertia_kgm2: b.inertia_kgm2,
        com_m: b.com_body_m,
        attachments_m: p.cables.iter().map(|c| c.attachment_body_m.unwrap()).collect(),
    }
}

/// A chain robot and its start configuration.
pub struct ChainRobot {
    pub name: &'static str,
    pub robot: Robot,
    pub q0: DVector<f64>,
}

impl ChainRobot {
    pub fn chain(&self) -> Chain {
        self.robot.chain().unwrap().unwrap()
    }
}

fn with_chain(mut robot: Robot, chain: ChainParams) -> Robot {
    robot.params.chain = Some(chain);
    robot
}

/// Two links with a pivoting point on the three cables of `point_mass_3cable.toml` (redundant:
/// 2 degrees of freedom), joint encoders on both links.
pub fn two_link_point() -> ChainRobot {
    let base = load("point_mass_3cable");
    let mass = base.params.payload.mass_kg;
    let robot = with_chain(
        base,
        ChainParams {
            base_joint_m: [-0.45, -0.45],
            links: vec![bar(0.35, 0.3, Some(4096)), bar(0.35, 0.25, Some(4096))],
            elbow_branch: ElbowBranch::Positive,
            payload: ChainPayload::PivotPoint { mass_kg: mass },
        },
    );
    let q0 = robot
        .chain()
        .unwrap()
        .unwrap()
        .ik(Vector2::new(0.05, 0.0), None)
        .unwrap();
    ChainRobot {
        name: "two links, pivoting point, 3 cables",
        robot,
        q0,
    }
}

/// Three links with the platform of `suspended_3cable_body.toml` welded to the last (3 degrees
/// of freedom on 3 cables), joint encoders on every link.
pub fn three_link_welded() -> ChainRobot {
    let base = load("suspended_3cable_body");
    let body = suspended_body(&base);
    let robot = with_chain(
        base,
        ChainParams {
            base_joint_m: [-0.3, -0.55],
            links: vec![
                bar(0.25, 0.2, Some(8192)),
                bar(0.25, 0.15, Some(8192)),
                bar(0.1, 0.1, Some(8192)),
            ],
            elbow_branch: ElbowBranch::Positive,
            payload: ChainPayload::Welded { body, angle_rad: 0.0 },
        },
    );
    let q0 = robot
        .chain()
        .unwrap()
        .unwrap()
        .ik(Vector2::new(0.0, -0.2), Some(0.0))
        .unwrap();
    ChainRobot {
        name: "three links, welded platform, 3 cables",
        robot,
        q0,
    }
}

/// Two links with the platform of `suspended_3cable_body.toml` pivoting at the end (3 degrees
/// of freedom on 3 cables), no joint encoders.
pub fn two_link_pivot_body() -> ChainRobot {
    let base = load("suspended_3cable_body");
    let body = suspended_body(&base);
    let robot = with_chain(
        base,
        ChainParams {
            base_joint_m: [-0.3, -0.55],
            links: vec![bar(0.3, 0.2, None), bar(0.25, 0.15, None)],
            elbow_branch: ElbowBranch::Positive,
            payload: ChainPayload::PivotBody(body),
        },
    );
    let q0 = robot
        .chain()
        .unwrap()
        .unwrap()
        .ik(Vector2::new(0.0, -0.2), Some(0.0))
        .unwrap();
    ChainRobot {
        name: "two links, pivoting platform, 3 cables",
        robot,
        q0,
    }
}

/// The robot with the joint encoders taken off its links (located from the motor encoders).
pub fn without_joint_encoders(mut r: ChainRobot) -> ChainRobot {
    if let Some(c) = r.robot.params.chain.as_mut() {
        for l in &mut c.links {
            l.encoder_counts_per_rev = None;
        }
    }
    r
}

/// Every chain test robot.
pub fn robots() -> Vec<ChainRobot> {
    vec![two_link_point(), three_link_welded(), two_link_pivot_body()]
}

/// Physics settings with step `dt_s` (one control tick per step) and the cable damping scaled
/// by `damping`.
pub fn config(dt_s: f64, damping: f64) -> RunConfig {
    RunConfig::with_sim(SimConfig {
        dt_s,
        control_rate_hz: 1.0 / dt_s,
        cable_damping_scale: damping,
        ..SimConfig::default()
    })
    .unwrap()
}

/// A world of the robot at rest in static equilibrium at `q0`, drives locked.
pub fn locked_world(r: &ChainRobot, cfg: &RunConfig) -> World {
    let mut w = World::new(&r.robot, cfg, true).unwrap();
    w.start_chain_at_rest(r.q0.as_slice()).unwrap();
    w.set_drives_locked(true);
    w
}

/// The world's chain configuration.
pub fn q_of(w: &World) -> DVector<f64> {
    DVector::from_vec(w.state().chain.as_ref().unwrap().q_rad.clone())
}

/// The generalised force of the elastic cables and gravity, `W(q) T(q) - g(q)`, with each
/// cable's tension `T_i = T0_i + k_i (l_i(q) - l_i(q0))` from the static `t0` and stiffness `k`.
pub fn elastic_force(
    chain: &Chain,
    q0: &DVector<f64>,
    t0: &[f64],
    k: &[f64],
    q: &DVector<f64>,
) -> DVector<f64> {
    let (l0, l) = (chain.cable_lengths(q0), chain.cable_lengths(q));
    let t = DVector::from_iterator(t0.len(), (0..t0.len()).map(|i| t0[i] + k[i] * (l[i] - l0[i])));
    chain.structure_matrix(q) * t - chain.gravity_terms(q)
}

/// `K = -dQ/dq` of [`elastic_force`] at `q0` by central differences (step `h` rad), symmetrised.
pub fn stiffness(chain: &Chain, q0: &DVector<f64>, t0: &[f64], k: &[f64], h: f64) -> DMatrix<f64> {
    let f = q0.len();
    let mut kk = DMatrix::zeros(f, f);
    for j in 0..f {
        let mut qp = q0.clone();
        let mut qm = q0.clone();
        qp[j] += h;
        qm[j] -= h;
        let d = (elastic_force(chain, q0, t0, k, &qp) - elastic_force(chain, q0, t0, k, &qm)) / (2.0 * h);
        kk.column_mut(j).copy_from(&(-d));
    }
    0.5 * (&kk + kk.transpose())
}

/// The static tensions the world's cables carry now and their stiffnesses `E A / l_free`.
pub fn tensions_and_stiffness(w: &World) -> (Vec<f64>, Vec<f64>) {
    let cables = w.cables().unwrap();
    let s = w.state();
    let t = s.cables.iter().map(|c| c.tension_n).collect();
    let k = cables
        .iter()
        .zip(&s.cables)
        .map(|(c, r)| c.axial_rigidity_n / r.free_length_m)
        .collect();
    (t, k)
}
