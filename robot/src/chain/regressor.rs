//! The chain's generalised force split by the payload's parameters: `Q = M(q) qdd + h + g` is
//! linear in the payload's mass `m_p` and in its inertia about its centre of mass `I_p`,
//!
//! `Q = Q_rest + m_p y_m + I_p y_I`,  `y_m = J_c^T (a_c - g_vec)`,  `y_I = e_k qdd_k`,
//!
//! with `J_c` the Jacobian of the payload's centre of mass, `a_c = J_c qdd + Jd_c qd` its
//! acceleration, `k` the coordinate whose rate is the payload's angular velocity (the last link's
//! for a welded body, its own for a pivoted one; none for a point) and `Q_rest` the links' share
//! (every mass but the payload's, [`super::dynamics`]). The payload's centre of mass is taken from
//! the chain's data: the force is linear in `m_p` and `I_p` for a known centre, not in the centre.

use super::Chain;
use nalgebra::{DVector, Vector2};

/// The generalised force at one motion, split by the payload's parameters (each f long, N m).
#[derive(Debug, Clone, PartialEq)]
pub struct PayloadRegressor {
    /// The links' share: `Q` with a massless payload.
    pub rest: DVector<f64>,
    /// `dQ / dm_p`, N m per kg.
    pub mass: DVector<f64>,
    /// `dQ / dI_p`, N m per kg m^2 (`None`: a point payload has no inertia in the model).
    pub inertia: Option<DVector<f64>>,
}

impl Chain {
    /// `Q(q, qd, qdd)` split into the links' share and the payload's mass and inertia columns
    /// ([`PayloadRegressor`]; `rest + m_p mass + I_p inertia` is [`Chain::generalised_force`]).
    pub fn payload_regressor(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> PayloadRegressor {
        let f = self.freedom();
        // the payload is the last mass term ([`Chain::new`])
        let (links, payload) = self.masses.split_at(self.masses.len() - 1);
        let p = &payload[0];
        let g = self.gravity;
        let mut rest = DVector::zeros(f);
        for b in links {
            let j = self.anchor_jacobian(q, &b.com);
            let a = Vector2::from_column_slice((&j * qdd).as_slice()) + self.anchor_jd_qd(q, qd, &b.com);
            rest += b.mass_kg * j.tr_mul(&DVector::from_column_slice((a - g).as_slice()));
            if let Some(k) = b.angle {
                rest[k] += b.inertia_kgm2 * qdd[k];
            }
        }
        let j = self.anchor_jacobian(q, &p.com);
        let a = Vector2::from_column_slice((&j * qdd).as_slice()) + self.anchor_jd_qd(q, qd, &p.com);
        let mass = j.tr_mul(&DVector::from_column_slice((a - g).as_slice()));
        let inertia = p.angle.map(|k| {
            let mut y = DVector::zeros(f);
            y[k] = qdd[k];
            y
        });
        PayloadRegressor { rest, mass, inertia }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{ChainBody, ChainParams, ChainPayload, LinkParams};
    use super::*;
    use crate::elbow::ElbowBranch;

    fn link(l: f64, m: f64) -> LinkParams {
        LinkParams {
            length_m: l,
            mass_kg: m,
            com_m: [0.4 * l, 0.01],
            inertia_kgm2: m * l * l / 12.0,
            encoder_counts_per_rev: None,
        }
    }

    fn chain(payload: ChainPayload, links: usize) -> Chain {
        let params = ChainParams {
            base_joint_m: [0.0, -0.2],
            links: [link(0.35, 0.1), link(0.3, 0.08), link(0.15, 0.04)][..links].to_vec(),
            elbow_branch: ElbowBranch::Negative,
            payload,
        };
        let exits = vec![
            Vector2::new(-0.6, 0.6),
            Vector2::new(0.1, 0.6),
            Vector2::new(0.6, 0.6),
            Vector2::new(0.6, -0.6),
        ];
        Chain::new(params, Vector2::new(0.0, -9.81), exits).unwrap()
    }

    fn body(mass_kg: f64, inertia_kgm2: f64) -> ChainBody {
        ChainBody {
            mass_kg,
            inertia_kgm2,
            com_m: [0.03, -0.01],
            attachments_m: vec![[-0.1, 0.0], [0.075, 0.0], [0.1, 0.0], [0.0, 0.05]],
        }
    }

    /// The split against the model's own `M qdd + h + g` of chains built with other payloads:
    /// the columns are the force's exact derivatives (it is linear in `m_p` and `I_p`).
    #[test]
    fn the_split_rebuilds_the_force_of_any_payload_mass_and_inertia() {
        let (q, qd, qdd) = (
            DVector::from_column_slice(&[-1.1, -0.2, 0.4, 0.9]),
            DVector::from_column_slice(&[0.7, -1.3, 2.1, -0.6]),
            DVector::from_column_slice(&[-3.0, 5.0, 2.5, 4.0]),
        );
        let payloads = |m: f64, i: f64| {
            [
                (ChainPayload::PivotPoint { mass_kg: m }, 2),
                (ChainPayload::PivotBody(body(m, i)), 2),
                (
                    ChainPayload::Welded {
                        body: body(m, i),
                        angle_rad: 3.0,
                    },
                    3,
                ),
            ]
        };
        for ((p, n), (p2, _)) in payloads(0.5, 4e-3).into_iter().zip(payloads(0.8, 9e-3)) {
            let (c, c2) = (chain(p, n), chain(p2, n));
            let f = c.freedom();
            let (q, qd, qdd) = (
                q.rows(0, f).into_owned(),
                qd.rows(0, f).into_owned(),
                qdd.rows(0, f).into_owned(),
            );
            let r = c.payload_regressor(&q, &qd, &qdd);
            for (chain, m, i) in [(&c, 0.5, 4e-3), (&c2, 0.8, 9e-3)] {
                let mut rebuilt = &r.rest + m * &r.mass;
                if let Some(y) = &r.inertia {
                    rebuilt += i * y;
                }
                let want = chain.generalised_force(&q, &qd, &qdd);
                assert!(
                    (rebuilt - &want).amax() < 1e-12 * want.amax().max(1.0),
                    "{:?}",
                    chain.params.payload
                );
            }
            assert_eq!(
                r.inertia.is_none(),
                matches!(c.params.payload, ChainPayload::PivotPoint { .. })
            );
        }
    }
}
