//! The world's mechanical energy and the bodies as rapier places them (for checks against
//! independent routes).

use super::rotor::Pulley;
use super::{BodyPayload, Carrier, World};
use crate::convert::to_na;
use ::nalgebra::Vector2;
use rapier2d_f64::prelude::{RigidBodyHandle, Vector};

impl World {
    /// Mechanical energy of the payload and the arm (links, encoder mass, payload disk; a rigid
    /// body's translation of its centre of mass and rotation about it), J,
    /// computed from rapier's body poses, masses and inertias and the (generalized) velocities,
    /// not from the robot crate: `sum 1/2 m |v_c|^2 + 1/2 I w^2 - m g . c`. With an arm
    /// `w1 = phi1d`, `w2 = w1 + phi2rd`, `w3 = w2 + spin`, `v_c` by rigid-body kinematics from O
    /// through E and P; with the payload folded into link 2, the free disk's spin energy
    /// `1/2 (M r^2 / 2) w_d^2` is added (`w_d` its constant absolute spin, set with the arm state).
    pub fn body_energy_j(&self) -> f64 {
        let b = &self.engine.bodies;
        let g = to_na(self.engine.gravity);
        let cross = |w: f64, r: Vector2<f64>| Vector2::new(-w * r.y, w * r.x);
        let mut energy = 0.0;
        let mut parts: Vec<(RigidBodyHandle, f64, Vector2<f64>, Vector2<f64>)> = Vec::with_capacity(3);
        match &self.carrier {
            Carrier::Free(h) | Carrier::Body(BodyPayload { handle: h, .. }) => {
                let rb = &b[*h];
                let c = to_na(rb.center_of_mass());
                parts.push((*h, rb.angvel(), c, to_na(rb.linvel())));
            }
            Carrier::Chain(_) => parts.extend(self.chain_energy_parts()),
            Carrier::Arm(arm) => {
                let w1 = self.coord(arm.dofs[0]).1;
                let w2 = w1 + self.coord(arm.dofs[1]).1;
                let o = to_na(b[arm.link1].translation());
                let e = to_na(b[arm.link2].translation());
                let v_e = cross(w1, e - o);
                parts.push((arm.link1, w1, o, Vector2::zeros()));
                parts.push((arm.link2, w2, e, v_e));
                match arm.disk {
                    Some((disk, dof)) => {
                        let w3 = w2 + self.coord(dof).1;
                        let p = to_na(b[disk].translation());
                        parts.push((disk, w3, p, v_e + cross(w2, p - e)));
                    }
                    None => {
                        energy += 0.5 * arm.disk_inertia_kgm2 * arm.disk_spin_radps * arm.disk_spin_radps;
                    }
                }
            }
        }
        for (h, w, origin, v_origin) in parts {
            let rb = &b[h];
            let c = to_na(rb.center_of_mass());
            let v = v_origin + cross(w, c - origin);
            let mp = &rb.mass_properties().local_mprops;
            energy += 0.5 * rb.mass() * v.norm_squared() + 0.5 * mp.principal_inertia() * w * w
                - rb.mass() * g.dot(&c);
        }
        energy
    }

    /// Mechanical energy of the whole machine, J: [`World::body_energy_j`], the drive pulleys'
    /// kinetic energy `sum 1/2 J_i betad_i^2`, and the cables' elastic energy
    /// `sum 1/2 k_i e_i^2` (`e_i > 0` only; `k_i = E A / l_free,i`), the potential of the spring
    /// part of `tau_i` (exact while `l_free,i` is constant, i.e. with the drives locked).
    pub fn energy_j(&self) -> f64 {
        let s = &self.state;
        let mut e = self.body_energy_j();
        for (i, d) in self.drives.iter().enumerate() {
            e += 0.5 * d.inertia_kgm2 * s.pulley_rate_radps[i] * s.pulley_rate_radps[i];
        }
        if let Some(cables) = &self.cables {
            for (c, r) in cables.iter().zip(&s.cables) {
                if r.stretch_m > 0.0 {
                    e += 0.5 * c.axial_rigidity_n / r.free_length_m * r.stretch_m * r.stretch_m;
                }
            }
        }
        e
    }

    /// The payload as rapier places it (the disk or free body, a rigid body's origin, or the point `(z2, 0)` of the
    /// link-2 body when the payload is folded), m (for cross-checks of [`World::state`]).
    pub fn disk_position_m(&self) -> Vector2<f64> {
        let b = &self.engine.bodies;
        match &self.carrier {
            Carrier::Free(h) | Carrier::Body(BodyPayload { handle: h, .. }) => to_na(b[*h].translation()),
            Carrier::Chain(_) => self.state.x_m,
            Carrier::Arm(arm) => match arm.disk {
                Some((disk, _)) => to_na(b[disk].translation()),
                None => to_na(*b[arm.link2].position() * Vector::new(arm.z2, 0.0)),
            },
        }
    }

    /// The link-1 and link-2 body angles as rapier poses them (absolute, wrapped), rad (`None`
    /// without an arm).
    pub fn link_body_angles_rad(&self) -> Option<[f64; 2]> {
        let b = &self.engine.bodies;
        match &self.carrier {
            Carrier::Free(_) | Carrier::Body(_) | Carrier::Chain(_) => None,
            Carrier::Arm(arm) => Some([b[arm.link1].rotation().angle(), b[arm.link2].rotation().angle()]),
        }
    }

    /// The pulley bodies' angles as rapier poses them (wrapped), rad, and the rotors' (`None`
    /// for a rotor of the Locked layout, which has no body).
    pub fn pulley_body_angles_rad(&self) -> Vec<Option<f64>> {
        self.pulleys
            .iter()
            .map(|p| match p {
                Pulley::Body { body, .. } => Some(self.engine.bodies[*body].rotation().angle()),
                Pulley::Rotor(_) => None,
            })
            .collect()
    }
}
