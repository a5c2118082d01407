//! The `[arm]` table: the passive two-link arm that carries the payload (the paper's machine).

use super::{finite_point, BaseParams};
use crate::chain::params::{ChainParams, ChainPayload, LinkParams};
use crate::elbow::ElbowBranch;
use crate::field::FieldError;
use serde::Serialize;

/// The passive two-link arm.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmParams {
    /// Base joint O, m.
    pub base_joint_m: [f64; 2],
    pub elbow_branch: ElbowBranch,
    /// `z1`, m.
    pub link1_length_m: f64,
    /// `z2`, m.
    pub link2_length_m: f64,
    /// `zG1`, distance of link 1's centre of gravity from O, m.
    pub link1_cog_m: f64,
    /// `zG2`, distance of link 2's centre of gravity from the elbow E, m.
    pub link2_cog_m: f64,
    /// `m1`, kg.
    pub link1_mass_kg: f64,
    /// `m2`, kg.
    pub link2_mass_kg: f64,
    /// `m_enc2`, point mass at the elbow, kg.
    pub elbow_encoder_mass_kg: f64,
    /// `I1_O`, link 1 about O, kg m^2.
    pub link1_inertia_o_kgm2: f64,
    /// `I2_G2`, link 2 about its centre of gravity, kg m^2.
    pub link2_inertia_g_kgm2: f64,
    /// Counts per revolution of the link encoders (on `phi1` and on `phi2r`).
    pub link_encoder_counts_per_rev: u32,
}

fn bad(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> FieldError {
    FieldError::new(key, value, reason)
}

impl ArmParams {
    /// Every value of the arm that breaks a physical constraint, into `out`; the rules between
    /// keys are checked when their keys are valid (`base_ok`: the base polygon is).
    pub(crate) fn problems(&self, base: &BaseParams, base_ok: bool, out: &mut Vec<FieldError>) {
        let a = self;
        let before = out.len();
        out.extend(finite_point("arm.base_joint_m", a.base_joint_m).err());
        for (key, v) in [
            ("arm.link1_length_m", a.link1_length_m),
            ("arm.link2_length_m", a.link2_length_m),
            ("arm.link1_mass_kg", a.link1_mass_kg),
            ("arm.link2_mass_kg", a.link2_mass_kg),
            ("arm.link1_inertia_o_kgm2", a.link1_inertia_o_kgm2),
            ("arm.link2_inertia_g_kgm2", a.link2_inertia_g_kgm2),
        ] {
            out.extend(FieldError::positive(key, v).err());
        }
        for (key, v) in [
            ("arm.link1_cog_m", a.link1_cog_m),
            ("arm.link2_cog_m", a.link2_cog_m),
            ("arm.elbow_encoder_mass_kg", a.elbow_encoder_mass_kg),
        ] {
            out.extend(FieldError::non_negative(key, v).err());
        }
        if a.link_encoder_counts_per_rev == 0 {
            out.push(bad("arm.link_encoder_counts_per_rev", 0, "must be >= 1"));
        }
        if out.len() > before {
            return;
        }
        for (n, cog, length) in [
            (1, a.link1_cog_m, a.link1_length_m),
            (2, a.link2_cog_m, a.link2_length_m),
        ] {
            if cog > length {
                out.push(bad(
                    &format!("arm.link{n}_cog_m"),
                    cog,
                    format!("must lie on link {n}: 0 <= link{n}_cog_m <= link{n}_length_m = {length}"),
                ));
            }
        }
        // Parallel-axis theorem: the inertia about O is at least m1 zG1^2.
        let i1_min = a.link1_mass_kg * a.link1_cog_m * a.link1_cog_m;
        if a.link1_inertia_o_kgm2 < i1_min {
            out.push(bad(
                "arm.link1_inertia_o_kgm2",
                a.link1_inertia_o_kgm2,
                format!(
                    "the inertia about O cannot be below m1 zG1^2 = {i1_min:.5} kg m^2 (parallel-axis theorem)"
                ),
            ));
        }
        if !base_ok {
            return;
        }
        let (hw, hh) = (base.width_m / 2.0, base.height_m / 2.0);
        let inside = |p: [f64; 2]| p[0].abs() <= hw * (1.0 + 1e-9) && p[1].abs() <= hh * (1.0 + 1e-9);
        if !inside(a.base_joint_m) {
            out.push(bad(
                "arm.base_joint_m",
                format!("[{}, {}]", a.base_joint_m[0], a.base_joint_m[1]),
                format!("the base joint must lie on or inside the base polygon |x| <= {hw}, |y| <= {hh}"),
            ));
            return;
        }
        // The arm must reach the polygon's centre region: at least the centroid.
        let reach = a.link1_length_m + a.link2_length_m;
        let dist = (a.base_joint_m[0].powi(2) + a.base_joint_m[1].powi(2)).sqrt();
        if dist >= reach {
            out.push(bad(
                "arm.base_joint_m",
                format!("[{}, {}]", a.base_joint_m[0], a.base_joint_m[1]),
                format!(
                    "the arm (reach {reach} m) cannot reach the base polygon's centroid, {dist:.4} m away"
                ),
            ));
        }
    }
}

impl ChainParams {
    /// The paper's `[arm]` with its point payload of `payload_mass_kg` as a two-link chain: link 1
    /// carries the elbow encoder's mass at its distal end (lumped into its mass, centre of mass
    /// and inertia), the inertia about O becomes one about the centre of mass.
    pub fn from_arm(arm: &ArmParams, payload_mass_kg: f64) -> ChainParams {
        let (m1, me, z1, zg1) = (
            arm.link1_mass_kg,
            arm.elbow_encoder_mass_kg,
            arm.link1_length_m,
            arm.link1_cog_m,
        );
        let mass1 = m1 + me;
        let com1 = (m1 * zg1 + me * z1) / mass1;
        let inertia_o = arm.link1_inertia_o_kgm2 + me * z1 * z1;
        let counts = Some(arm.link_encoder_counts_per_rev);
        ChainParams {
            base_joint_m: arm.base_joint_m,
            links: vec![
                LinkParams {
                    length_m: z1,
                    mass_kg: mass1,
                    com_m: [com1, 0.0],
                    inertia_kgm2: inertia_o - mass1 * com1 * com1,
                    encoder_counts_per_rev: counts,
                },
                LinkParams {
                    length_m: arm.link2_length_m,
                    mass_kg: arm.link2_mass_kg,
                    com_m: [arm.link2_cog_m, 0.0],
                    inertia_kgm2: arm.link2_inertia_g_kgm2,
                    encoder_counts_per_rev: counts,
                },
            ],
            elbow_branch: arm.elbow_branch,
            payload: ChainPayload::PivotPoint {
                mass_kg: payload_mass_kg,
            },
        }
    }
}
