//! Where a recording goes: opening the Rerun stream for a [`Sink`], spawning the viewer, parsing
//! viewer addresses, and closing the stream.

use crate::{TelemetryError, RERUN_VERSION};
use re_sdk::{RecordingStream, RecordingStreamBuilder};
use std::ffi::OsStr;
use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Sink {
    /// An `.rrd` file. It is written to a temporary file next to it (`.NAME.PID.partial`) and
    /// renamed at [`crate::RerunRecorder::finish_recording`]; a recorder dropped without finishing
    /// removes the temporary file, so a failed run never leaves a half-written `.rrd`.
    File(PathBuf),
    /// A Rerun Viewer on this machine, port 9876: reuses one already listening there, else starts
    /// `rerun` from `PATH`. The viewer must be version 0.36 ([`crate::VIEWER_INSTALL`]; checked
    /// with `rerun --version`), and it runs in its own process group with its output in
    /// `$TMPDIR/taut-rerun-viewer-9876.log`, not on this process's stdout/stderr, so a piped
    /// `taut ... | tail` never waits for the viewer to exit (Rerun's own `spawn` lets it inherit
    /// them, hence this implementation). It outlives the run.
    Spawn,
    /// A running viewer (`rerun`, or `rerun --serve-grpc`): `host:port` (e.g. `127.0.0.1:9876`) or
    /// a full `rerun+http://host:port/proxy` URL.
    Connect(String),
}

/// The viewer's default gRPC port.
pub const VIEWER_PORT: u16 = 9876;

/// How long a finishing recorder waits for a viewer to take the data.
pub const FLUSH_TIMEOUT: Duration = Duration::from_secs(10);

/// How long `Sink::Connect` waits to find the viewer's port open when the recorder is created.
const PROBE_TIMEOUT: Duration = Duration::from_secs(2);

/// How long `Sink::Spawn` waits for a started viewer to open its port.
const BIND_TIMEOUT: Duration = Duration::from_secs(20);

/// The open stream and what to do when it ends.
pub(crate) enum Opened {
    File {
        stream: RecordingStream,
        tmp: PathBuf,
        target: PathBuf,
    },
    Grpc {
        stream: RecordingStream,
        url: String,
    },
}

impl Opened {
    pub(crate) fn stream(&self) -> &RecordingStream {
        match self {
            Opened::File { stream, .. } | Opened::Grpc { stream, .. } => stream,
        }
    }
}

fn builder(scenario_name: &str) -> RecordingStreamBuilder {
    RecordingStreamBuilder::new("taut")
        .recording_name(scenario_name)
        // explicit: a recording asked for on the command line is made whatever `RERUN=...` says
        .enabled(true)
}

/// `dir/.NAME.PID.partial` for `dir/NAME`.
pub(crate) fn temp_path(target: &Path) -> Result<PathBuf, TelemetryError> {
    let name = target.file_name().ok_or_else(|| TelemetryError::File {
        path: target.display().to_string(),
        reason: "the recording path must name a file, e.g. out/run.rrd".into(),
    })?;
    let mut tmp = std::ffi::OsString::from(".");
    tmp.push(name);
    tmp.push(format!(".{}.partial", std::process::id()));
    Ok(target.with_file_name(tmp))
}

/// Open the stream of `sink` (the blueprint is sent by the recorder, see [`crate::blueprint`]).
pub(crate) fn open(sink: &Sink, scenario_name: &str) -> Result<Opened, TelemetryError> {
    match sink {
        Sink::File(target) => {
            let tmp = temp_path(target)?;
            let stream = builder(scenario_name)
                .save(&tmp)
                .map_err(|e| TelemetryError::File {
                    path: target.display().to_string(),
                    reason: format!(
                        "cannot create the temporary file {} next to it: {e}",
                        tmp.display()
                    ),
                })?;
            Ok(Opened::File {
                stream,
                tmp,
                target: target.clone(),
            })
        }
        Sink::Spawn => {
            let url = spawn_viewer(VIEWER_PORT)?;
            connect(&url, scenario_name)
        }
        Sink::Connect(address) => {
            let url = connect_url(address)?;
            probe(&url)?;
            connect(&url, scenario_name)
        }
    }
}

fn connect(url: &str, scenario_name: &str) -> Result<Opened, TelemetryError> {
    let stream = builder(scenario_name)
        .connect_grpc_opts(url)
        .map_err(|e| TelemetryError::Address {
            address: url.to_string(),
            reason: e.to_string(),
        })?;
    Ok(Opened::Grpc {
        stream,
        url: url.to_string(),
    })
}

/// Flush and close the stream; for a file, rename the temporary file to the target.
pub(crate) fn close(opened: Opened) -> Result<(), TelemetryError> {
    match opened {
        Opened::File { stream, tmp, target } => {
            let flushed = stream.flush_blocking();
            // dropping the last handle joins the file writer, which writes the RRD footer
            drop(stream);
            if let Err(e) = flushed {
                let _ = std::fs::remove_file(&tmp);
                return Err(TelemetryError::File {
                    path: tmp.display().to_string(),
                    reason: e.to_string(),
                });
            }
            std::fs::rename(&tmp, &target).map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                TelemetryError::File {
                    path: target.display().to_string(),
                    reason: format!("cannot rename {} to it: {e}", tmp.display()),
                }
            })
        }
        Opened::Grpc { stream, url } => {
            let flushed = stream.flush_with_timeout(FLUSH_TIMEOUT);
            drop(stream);
            flushed.map_err(|e| TelemetryError::NotListening {
                url,
                reason: match e {
                    re_sdk::sink::SinkFlushError::Timeout => {
                        format!("the data was not taken within {} s", FLUSH_TIMEOUT.as_secs())
                    }
                    other => other.to_string(),
                },
            })
        }
    }
}

/// The gRPC URL for a `Sink::Connect` address: `host:port` or a bare port becomes
/// `rerun+http://host:port/proxy`; `http://`, `rerun+http://`, `rerun+https://` and `rerun://`
/// URLs are accepted with or without the `/proxy` path.
pub fn connect_url(address: &str) -> Result<String, TelemetryError> {
    let a = address.trim();
    let bad = |reason: &str| TelemetryError::Address {
        address: address.to_string(),
        reason: reason.to_string(),
    };
    if a.is_empty() {
        return Err(bad("it is empty"));
    }
    let (scheme, rest) = match a.split_once("://") {
        Some((s, r)) => {
            let scheme = match s.to_ascii_lowercase().as_str() {
                "rerun+http" | "http" => "rerun+http",
                "rerun+https" | "https" => "rerun+https",
                "rerun" => "rerun",
                _ => return Err(bad("the scheme must be rerun+http, rerun+https or rerun")),
            };
            (scheme, r)
        }
        None => ("rerun+http", a),
    };
    let (authority, path) = match rest.split_once('/') {
        Some((h, p)) => (h, p.trim_end_matches('/')),
        None => (rest, ""),
    };
    if !(path.is_empty() || path == "proxy") {
        return Err(bad("the only path a viewer serves is /proxy"));
    }
    let (host, port) = if authority.chars().all(|c| c.is_ascii_digit()) {
        ("127.0.0.1", authority)
    } else {
        authority
            .rsplit_once(':')
            .ok_or_else(|| bad("the port is missing"))?
    };
    if host.is_empty() {
        return Err(bad("the host is missing"));
    }
    match port.parse::<u16>() {
        Ok(p) if p > 0 => Ok(format!("{scheme}://{host}:{p}/proxy")),
        _ => Err(bad("the port must be a number in 1..=65535")),
    }
}

/// `host:port` of a URL made by [`connect_url`].
fn authority(url: &str) -> &str {
    let rest = url.split_once("://").map_or(url, |(_, r)| r);
    rest.split_once('/').map_or(rest, |(h, _)| h)
}

/// Fail early (before a long run) when nothing listens at the URL's address.
fn probe(url: &str) -> Result<(), TelemetryError> {
    let host_port = authority(url);
    let addrs: Vec<SocketAddr> = host_port
        .to_socket_addrs()
        .map_err(|e| TelemetryError::Address {
            address: url.to_string(),
            reason: format!("cannot resolve {host_port}: {e}"),
        })?
        .collect();
    if addrs
        .iter()
        .any(|a| TcpStream::connect_timeout(a, PROBE_TIMEOUT).is_ok())
    {
        Ok(())
    } else {
        Err(TelemetryError::NotListening {
            url: url.to_string(),
            reason: format!("nothing accepted a connection to {host_port}"),
        })
    }
}

/// The `rerun` executable on the search path `path_var` (normally the `PATH` variable).
/// The error says how to install the matching viewer.
pub fn locate_viewer(path_var: Option<&OsStr>) -> Result<PathBuf, TelemetryError> {
    let not_found = || TelemetryError::ViewerNotFound {
        search_path: path_var
            .map(|p| p.to_string_lossy().into_owned())
            .unwrap_or_default(),
    };
    let path_var = path_var.ok_or_else(not_found)?;
    for dir in std::env::split_paths(path_var) {
        if dir.as_os_str().is_empty() {
            continue;
        }
        let exe = dir.join(format!("rerun{}", std::env::consts::EXE_SUFFIX));
        if is_executable(&exe) {
            return Ok(exe);
        }
    }
    Err(not_found())
}

#[cfg(unix)]
fn is_executable(p: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(p).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

#[cfg(not(unix))]
fn is_executable(p: &Path) -> bool {
    p.is_file()
}

/// `(major, minor)` of a `rerun --version` line such as `rerun-cli 0.36.3 [rustc ...]`.
pub(crate) fn parse_viewer_version(output: &str) -> Option<(String, (u64, u64))> {
    let token = output
        .split_whitespace()
        .find(|t| t.starts_with(|c: char| c.is_ascii_digit()))?;
    let mut parts = token.split('.');
    let major = parts.next()?.parse().ok()?;
    let minor = parts.next()?.parse().ok()?;
    Some((token.to_string(), (major, minor)))
}

fn sdk_minor() -> (u64, u64) {
    parse_viewer_version(RERUN_VERSION).map_or((0, 0), |v| v.1)
}

/// Reuse a viewer listening on `port`, or start `rerun` from `PATH` with its output in a log file.
fn spawn_viewer(port: u16) -> Result<String, TelemetryError> {
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    let addr = SocketAddr::from(([127, 0, 0, 1], port));
    if TcpStream::connect_timeout(&addr, Duration::from_millis(300)).is_ok() {
        return Ok(url);
    }
    let exe = locate_viewer(std::env::var_os("PATH").as_deref())?;
    let exe_s = exe.display().to_string();
    let spawn_err = |reason: String| TelemetryError::Spawn {
        path: exe_s.clone(),
        reason,
    };
    // the version check: a viewer of another minor version cannot read this SDK's data
    let out = Command::new(&exe)
        .arg("--version")
        .stdin(Stdio::null())
        .stderr(Stdio::null())
        .output()
        .map_err(|e| spawn_err(e.to_string()))?;
    if let Some((found, minor)) = parse_viewer_version(&String::from_utf8_lossy(&out.stdout)) {
        if minor != sdk_minor() {
            return Err(TelemetryError::ViewerVersion { path: exe_s, found });
        }
    }
    let log_path = std::env::temp_dir().join(format!("taut-rerun-viewer-{port}.log"));
    let log = std::fs::File::create(&log_path)
        .map_err(|e| spawn_err(format!("cannot create its log {}: {e}", log_path.display())))?;
    let log2 = log.try_clone().map_err(|e| spawn_err(e.to_string()))?;
    let mut cmd = Command::new(&exe);
    cmd.arg(format!("--port={port}"))
        .arg("--memory-limit=75%")
        .arg("--server-memory-limit=1GiB")
        .arg("--expect-data-soon")
        // never inherit our stdout/stderr: a `taut ... | tail` would wait for the viewer to exit
        .stdin(Stdio::null())
        .stdout(log)
        .stderr(log2);
    #[cfg(unix)]
    {
        // its own process group: Ctrl-C on taut does not close the viewer
        use std::os::unix::process::CommandExt;
        cmd.process_group(0);
    }
    let mut child = cmd.spawn().map_err(|e| spawn_err(e.to_string()))?;
    let start = Instant::now();
    while start.elapsed() < BIND_TIMEOUT {
        if TcpStream::connect_timeout(&addr, Duration::from_millis(200)).is_ok() {
            return Ok(url);
        }
        // a launcher that forks the viewer exits with success; a failing viewer exits with an error
        if let Ok(Some(status)) = child.try_wait() {
            if !status.success() {
                return Err(spawn_err(format!(
                    "it exited with {status}; see {}",
                    log_path.display()
                )));
            }
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    Err(spawn_err(format!(
        "it did not open port {port} within {} s; see {}",
        BIND_TIMEOUT.as_secs(),
        log_path.display()
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn urls() {
        let ok = |a: &str, u: &str| assert_eq!(connect_url(a).unwrap(), u, "{a}");
        ok("127.0.0.1:9876", "rerun+http://127.0.0.1:9876/proxy");
        ok(" localhost:1234 ", "rerun+http://localhost:1234/proxy");
        ok("9876", "rerun+http://127.0.0.1:9876/proxy");
        ok(
            "rerun+http://10.0.0.2:9876/proxy",
            "rerun+http://10.0.0.2:9876/proxy",
        );
        ok("rerun+http://10.0.0.2:9876", "rerun+http://10.0.0.2:9876/proxy");
        ok("http://h:9/", "rerun+http://h:9/proxy");
        ok("rerun+https://h:443/proxy", "rerun+https://h:443/proxy");
        for bad in [
            "",
            "host",
            ":9876",
            "h:0",
            "h:99999",
            "h:x",
            "ftp://h:1/proxy",
            "rerun+http://h:1/other",
        ] {
            assert!(
                matches!(connect_url(bad), Err(TelemetryError::Address { .. })),
                "{bad}"
            );
        }
        assert_eq!(authority("rerun+http://h:9/proxy"), "h:9");
    }

    #[test]
    fn versions() {
        assert_eq!(
            parse_viewer_version("rerun-cli 0.36.3 [rustc 1.90.0] x86_64").map(|v| v.1),
            Some((0, 36))
        );
        assert_eq!(parse_viewer_version("garbage"), None);
        assert_eq!(sdk_minor(), (0, 36));
        // the constant follows the crate actually linked
        assert_eq!(re_sdk::build_info().version.to_string(), RERUN_VERSION);
    }

    #[test]
    fn temp_next_to_target() {
        let t = temp_path(Path::new("out/run.rrd")).unwrap();
        assert_eq!(t.parent(), Some(Path::new("out")));
        let name = t.file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            name.starts_with(".run.rrd.") && name.ends_with(".partial"),
            "{name}"
        );
        assert!(temp_path(Path::new("/")).is_err());
    }

    #[test]
    fn viewer_not_on_path() {
        let dir = std::env::temp_dir().join(format!("taut-telemetry-empty-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let e = locate_viewer(Some(dir.as_os_str())).unwrap_err();
        assert!(e.to_string().contains("pip install rerun-sdk==0.36.3"), "{e}");
        assert!(locate_viewer(None).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
