//! The family of planar cable robots beyond the Padova machine (issue 14): a payload in the
//! vertical plane on `m >= 2` cables with exits anywhere, each cable its own drive. A robot file
//! says which with `kind` ([`params::PlanarKind`]); without `kind` it is the Padova machine
//! ([`crate::Robot`]), whose model and results are unchanged.
//!
//! * [`model`]: geometry, structure matrix, required wrench, the improved closed-form tension
//!   distribution ([`PlanarRobot::distribute`]);
//! * [`distribution`]: the exact distribution, the QP `min |T - T_mid|^2` solved by its active
//!   sets ([`PlanarRobot::distribute_exact`], what the controller should use: complete, ~0.5 us
//!   for 4 cables);
//! * [`wrench`]: the wrench zonotope's facets, their rows linear in `(sdd, sd^2)` along a path
//!   ([`PlanarRobot::wrench_rows`]) and the facet test;
//! * [`workspace`]: the wrench-feasible static workspace map ([`PlanarRobot::static_workspace`]).

pub mod distribution;
pub mod model;
pub mod params;
pub mod workspace;
pub mod wrench;

pub use model::{DistributionError, PlanarRobot};
pub use params::{kind_of, PlanarKind, PlanarParams};
pub use workspace::{PlanarWorkspace, PlanarWorkspacePoint};
pub use wrench::WrenchRow;
