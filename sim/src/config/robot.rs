//! Which run keys mean something for which robot: a key set to something other than its default
//! that has no meaning for the robot is an error that says why (never silently ignored).

use super::{ControllerConfig, PayloadJoint, RunConfig, SensorConfig};
use crate::error::SimError;
use taut_robot::Robot;

/// Check that every key of `cfg` means something for `robot`. A robot without an arm has no link
/// encoders and no link 2, so `sim.payload_joint = "folded"`, `controller.motor_encoder_fusion =
/// false` (link encoders only), another `controller.fusion_time_constant_s` and
/// `sensors.link_noise_counts > 0` are refused: its position comes from the motor encoders alone.
pub fn check_for_robot(cfg: &RunConfig, robot: &Robot) -> Result<(), SimError> {
    if robot.arm().is_some() {
        return Ok(());
    }
    let chain = robot.params.chain.is_some();
    let why = |what: &str| {
        let located = if chain {
            "the chain is located from its joint encoders where every coordinate has one, else from \
             the motor encoders, without fusing the two"
        } else {
            "the payload is located from the motor encoders alone"
        };
        format!(
            "robot {:?} has no [arm]{}: {what}; remove the key ({located})",
            robot.params.name,
            if chain {
                " (its payload is on a passive [chain])"
            } else {
                ""
            }
        )
    };
    let (c, s) = (cfg.controller(), cfg.sensors());
    if cfg.sim().payload_joint == PayloadJoint::Folded {
        return Err(SimError::config(
            "sim.payload_joint",
            "\"folded\"",
            why(if chain {
                "there is no link 2 of the arm to fold the payload into (the [chain] table's \
                 payload_joint says how the payload sits)"
            } else {
                "there is no link 2 to fold the payload into"
            }),
        ));
    }
    if !c.motor_encoder_fusion {
        return Err(SimError::config(
            "controller.motor_encoder_fusion",
            false,
            why(if chain {
                "the chain's controller does not fuse the motor encoders with the link encoders"
            } else {
                "there are no link encoders to use instead of the motor encoders"
            }),
        ));
    }
    let default_tau = ControllerConfig::default().fusion_time_constant_s;
    if c.fusion_time_constant_s != default_tau {
        return Err(SimError::config(
            "controller.fusion_time_constant_s",
            c.fusion_time_constant_s,
            why(if chain {
                "the chain's controller does not fuse the motor encoders with the link encoders"
            } else {
                "there are no link encoders to fuse the motor encoders with"
            }),
        ));
    }
    let joint_encoders = robot
        .params
        .chain
        .as_ref()
        .is_some_and(|c| c.links.iter().any(|l| l.encoder_counts_per_rev.is_some()));
    if s.link_noise_counts != SensorConfig::default().link_noise_counts && !joint_encoders {
        return Err(SimError::config(
            "sensors.link_noise_counts",
            s.link_noise_counts,
            why("there are no link encoders"),
        ));
    }
    Ok(())
}
