//! The one error type of the crate. It carries strings, not Rerun's error types, so that no Rerun
//! type crosses the crate's boundary.

use crate::{RERUN_VERSION, VIEWER_INSTALL};

/// What can go wrong while recording or reading a recording.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TelemetryError {
    /// The `.rrd` file (or its temporary file) could not be created, written or renamed.
    #[error("recording file {path}: {reason}")]
    File { path: String, reason: String },

    /// `Sink::Spawn`: no `rerun` executable on `PATH`.
    #[error(
        "the Rerun Viewer (`rerun`) is not on PATH. Install the viewer matching taut's Rerun SDK \
         {RERUN_VERSION} with `{VIEWER_INSTALL}` (the viewer must have the same minor version), \
         or record to a file and open it later. PATH={search_path:?}"
    )]
    ViewerNotFound { search_path: String },

    /// `Sink::Spawn`: the `rerun` on `PATH` is another minor version than the SDK.
    #[error(
        "the Rerun Viewer at {path} is version {found}, but taut records with the Rerun SDK \
         {RERUN_VERSION}; Rerun only reads its own minor version. Install the matching viewer \
         with `{VIEWER_INSTALL}`"
    )]
    ViewerVersion { path: String, found: String },

    /// `Sink::Spawn`: the viewer process could not be started or did not open its port.
    #[error("could not start the Rerun Viewer {path}: {reason}")]
    Spawn { path: String, reason: String },

    /// `Sink::Connect`: the address is not `host:port` or a `rerun+http://host:port/proxy` URL.
    #[error(
        "bad viewer address {address:?}: {reason} (expected host:port, e.g. 127.0.0.1:9876, or a \
         URL like rerun+http://127.0.0.1:9876/proxy)"
    )]
    Address { address: String, reason: String },

    /// `Sink::Connect` / `Sink::Spawn`: nothing accepted the data.
    #[error(
        "no Rerun Viewer is listening at {url}: {reason}. Start one with `rerun` (install it with \
         `{VIEWER_INSTALL}`), or record to a file"
    )]
    NotListening { url: String, reason: String },

    /// A recorder option is out of range.
    #[error("telemetry option {key} = {value}: {reason}")]
    Option {
        key: &'static str,
        value: String,
        reason: &'static str,
    },

    /// Rerun refused to build, serialise or send data (a bug rather than a user error).
    #[error("Rerun logging failed at {entity}: {reason}")]
    Log { entity: String, reason: String },

    /// An `.rrd` file could not be read back.
    #[error("cannot read recording {path}: {reason}")]
    Decode { path: String, reason: String },
}

impl TelemetryError {
    pub(crate) fn log(entity: &str, reason: impl std::fmt::Display) -> Self {
        TelemetryError::Log {
            entity: entity.to_string(),
            reason: reason.to_string(),
        }
    }
}
