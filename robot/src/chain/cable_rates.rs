//! The cable lengths' rates along a motion of the chain: with `v_i = a_i - p_i(q)` from the
//! attachment to the exit, `l_i = |v_i|`, `u_i = v_i / l_i`, and the attachment's
//! `p_i' = J_pi q'`, `p_i'' = J_pi q'' + Jd_pi q'` ([`Chain`]'s point Jacobians),
//!
//! `v_i' = -p_i'`, `v_i'' = -p_i''`, `l_i' = u_i . v_i'`, `l_i'' = (|v_i'|^2 - (u_i . v_i')^2) / l_i + u_i . v_i''`,
//!
//! along any parameter: the path coordinate (`q'`, `q''` of the joint path) or time (`qd`, `qdd`).

use super::Chain;
use nalgebra::{DVector, Vector2};

impl Chain {
    /// `(l_i', l_i'')` of every cable along the motion `(q, dq, ddq)`, m per unit of the
    /// parameter and its square.
    pub fn cable_length_rates(
        &self,
        q: &DVector<f64>,
        dq: &DVector<f64>,
        ddq: &DVector<f64>,
    ) -> (Vec<f64>, Vec<f64>) {
        let m = self.cable_count();
        let (mut dl, mut ddl) = (Vec::with_capacity(m), Vec::with_capacity(m));
        for (e, a) in self.exits.iter().zip(&self.attachments) {
            let v = e - self.at(q, a);
            let l = v.norm();
            let u = v / l;
            let jp = self.anchor_jacobian(q, a);
            let pd = &jp * dq;
            let pdd = &jp * ddq;
            let dv = -Vector2::new(pd[0], pd[1]);
            let ddv = -(Vector2::new(pdd[0], pdd[1]) + self.anchor_jd_qd(q, dq, a));
            let ud = u.dot(&dv);
            dl.push(ud);
            ddl.push((dv.norm_squared() - ud * ud) / l + u.dot(&ddv));
        }
        (dl, ddl)
    }
}
