//! Robots whose payload rides on a passive `[chain]`: which commands take them.

use taut_robot::field::FieldError;
use taut_robot::Robot;

/// Why a command refuses a robot on a passive chain (the chain's model is in `taut-robot`; the
/// planner's and the simulator's chain are not wired into the commands yet).
pub const CHAIN_NOT_YET: &str = "its payload rides on a passive [chain]: the chain's model reads and checks \
    it, but the commands do not plan, simulate or map a chain yet; use [arm] for the paper's two-link arm, or a \
    robot without a chain";

/// Refuse a robot on a passive chain, on `key` with `value` (the scenario's `robot` key, a flag).
pub fn refuse_chain(robot: &Robot, key: &str, value: &str) -> Result<(), FieldError> {
    match &robot.params.chain {
        None => Ok(()),
        Some(c) => Err(FieldError::new(
            key,
            value,
            format!(
                "{} ({} links, {}): {CHAIN_NOT_YET}",
                robot.params.name,
                c.link_count(),
                taut_robot::params::joint_word(c)
            ),
        )),
    }
}
