//! The family of planar cable robots beyond the Padova machine (issue 14): a payload in the
//! vertical plane on `m >= 2` cables with exits anywhere, each cable its own drive. A robot file
//! says which with `kind` ([`params::PlanarKind`]); without `kind` it is the Padova machine
//! ([`crate::Robot`]), whose model and results are unchanged.

pub mod distribution;
pub mod model;
pub mod params;
pub mod workspace;
pub mod wrench;

pub use model::{DistributionError, PlanarRobot};
pub use params::{kind_of, PlanarKind, PlanarParams};
pub use workspace::{PlanarWorkspace, PlanarWorkspacePoint};
pub use wrench::WrenchRow;
