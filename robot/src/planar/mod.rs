//! Earlier names of the point-mass robots' model, kept while the other crates move to the one
//! model ([`crate::Robot`] covers every robot).

pub use crate::distribution::DistributionError;
pub use crate::model::Robot as PlanarRobot;
pub use crate::params::RobotParams as PlanarParams;
pub use crate::sew::{SewMap as PlanarWorkspace, SewPoint as PlanarWorkspacePoint};
pub use crate::wrench::WrenchRow;
