//! Ctrl-C (SIGINT) and SIGTERM, for every command. The signal handler only records the signal
//! and wakes a watcher thread (through a pipe: both are async-signal-safe); the watcher does the
//! rest outside the handler:
//!
//! - while a command can stop cleanly by itself ([`cooperate`]: `taut run`'s simulation loop,
//!   which reads [`requested`] at every control tick), the first signal only asks it to stop;
//!   the command then drops its outputs and reports the simulated time it reached;
//! - otherwise (any other command, or a second signal) the watcher removes every temporary file
//!   the command has made ([`track`]), prints one message and ends the process.
//!
//! Either way the exit code is 128 + the signal (130 for SIGINT, 143 for SIGTERM) and no output
//! file is left half-written. Outputs are renamed into place under the same lock the watcher
//! takes ([`lock`]), so a signal during the commit waits for it to finish.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicI32, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard, OnceLock};

static REQUESTED: AtomicBool = AtomicBool::new(false);
static SIGNAL: AtomicI32 = AtomicI32::new(0);
static PIPE_WRITE: AtomicI32 = AtomicI32::new(-1);
static COOPERATIVE: AtomicUsize = AtomicUsize::new(0);
static SEEN: AtomicUsize = AtomicUsize::new(0);
static COMMITTED: AtomicBool = AtomicBool::new(false);
static REPORTED: AtomicBool = AtomicBool::new(false);
static COMMAND: OnceLock<String> = OnceLock::new();
static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

extern "C" fn on_signal(signal: libc::c_int) {
    // async-signal-safe: atomics and write(2)
    SIGNAL.store(signal, Ordering::SeqCst);
    REQUESTED.store(true, Ordering::SeqCst);
    let fd = PIPE_WRITE.load(Ordering::SeqCst);
    if fd >= 0 {
        let b = [signal as u8];
        // SAFETY: a valid buffer of one byte; a full pipe only loses a wake-up already pending
        unsafe {
            libc::write(fd, b.as_ptr().cast(), 1);
        }
    }
}

/// Catch SIGINT and SIGTERM for the command named `command` (`"run"`, `"check"`, ...); once per
/// process (later calls do nothing).
pub fn install(command: &str) {
    if COMMAND.set(command.to_string()).is_err() {
        return;
    }
    let mut fds = [0 as libc::c_int; 2];
    // SAFETY: a valid array of two descriptors
    if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
        return;
    }
    let read_fd = fds[0];
    PIPE_WRITE.store(fds[1], Ordering::SeqCst);
    let spawned = std::thread::Builder::new()
        .name("taut-signals".into())
        .spawn(move || watch(read_fd));
    if spawned.is_err() {
        return;
    }
    for signal in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: the handler only touches atomics and calls write(2); the struct is zeroed and
        // then filled as sigaction(2) requires
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            action.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(signal, &action, std::ptr::null_mut());
        }
    }
}

fn watch(fd: libc::c_int) {
    loop {
        let mut b = [0u8; 1];
        // SAFETY: reading one byte into a valid buffer
        let n = unsafe { libc::read(fd, b.as_mut_ptr().cast(), 1) };
        if n < 0 && std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted {
            continue;
        }
        if n <= 0 {
            return;
        }
        let seen = SEEN.fetch_add(1, Ordering::SeqCst) + 1;
        if seen == 1 && COOPERATIVE.load(Ordering::SeqCst) > 0 {
            // the command stops at its next check of `requested` and reports it
            continue;
        }
        terminate();
    }
}

/// Remove the temporaries, say so, and end the process with 128 + the signal.
fn terminate() -> ! {
    let temps = TEMPS.lock().unwrap_or_else(|p| p.into_inner());
    if REPORTED.load(Ordering::SeqCst) {
        // the command has cleaned up and said so; it is about to exit
        std::process::exit(exit_code().into())
    }
    let mut removed = 0;
    for t in temps.iter() {
        if std::fs::remove_file(t).is_ok() {
            removed += 1;
        }
    }
    let what = if COMMITTED.load(Ordering::SeqCst) {
        "after its output files were written".to_string()
    } else if removed > 0 {
        format!("nothing written ({removed} temporary file(s) removed)")
    } else {
        "nothing written".to_string()
    };
    let _ = writeln!(
        std::io::stderr(),
        "taut {}: interrupted ({}); {what}",
        COMMAND.get().map(String::as_str).unwrap_or(""),
        signal_name()
    );
    let _ = std::io::stdout().flush();
    std::process::exit(exit_code().into())
}

/// The reader of stdout has gone (`taut ... | head`): remove the temporaries the command has made
/// ([`track`]; skipped if they are locked, as a signal's end would wait), print nothing and end
/// the process with 141, the shell's code for a process ended by SIGPIPE.
pub fn broken_pipe() -> ! {
    if let Ok(temps) = TEMPS.try_lock() {
        for t in temps.iter() {
            let _ = std::fs::remove_file(t);
        }
    }
    std::process::exit(128 + libc::SIGPIPE)
}

/// The command stopped by itself after a signal ([`cooperate`]) and has removed its outputs:
/// print `message` (once: a later signal ends the process silently) and return the exit code.
pub fn report(message: &str) -> std::process::ExitCode {
    let _temps = lock();
    let _ = writeln!(std::io::stderr(), "{message}");
    REPORTED.store(true, Ordering::SeqCst);
    std::process::ExitCode::from(exit_code())
}

/// Whether a signal arrived since [`install`].
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}

/// The signal's name for messages: `Ctrl-C` (SIGINT) or `SIGTERM`.
pub fn signal_name() -> &'static str {
    match SIGNAL.load(Ordering::SeqCst) {
        libc::SIGTERM => "SIGTERM",
        _ => "Ctrl-C",
    }
}

/// The exit code of an interrupted command: 128 + the signal (130 for SIGINT, 143 for SIGTERM).
pub fn exit_code() -> u8 {
    match SIGNAL.load(Ordering::SeqCst) {
        libc::SIGTERM => 143,
        _ => 130,
    }
}

/// While the returned guard lives, the first signal only sets [`requested`] (the command stops
/// by itself at its next check); a second one ends the process at once.
pub fn cooperate() -> Cooperation {
    COOPERATIVE.fetch_add(1, Ordering::SeqCst);
    Cooperation(())
}

/// See [`cooperate`].
pub struct Cooperation(());

impl Drop for Cooperation {
    fn drop(&mut self) {
        COOPERATIVE.fetch_sub(1, Ordering::SeqCst);
    }
}

/// A temporary file to remove if the process is ended by a signal.
pub fn track(path: &Path) {
    lock().push(path.to_path_buf());
}

/// No longer a temporary (renamed, or removed).
pub fn untrack(path: &Path) {
    lock().retain(|p| p != path);
}

/// The tracked temporaries, locked: the watcher cannot remove them (nor end the process) while
/// the guard lives.
pub fn lock() -> MutexGuard<'static, Vec<PathBuf>> {
    TEMPS.lock().unwrap_or_else(|p| p.into_inner())
}

/// The outputs are in place (a later signal says so instead of "nothing written").
pub fn set_committed() {
    COMMITTED.store(true, Ordering::SeqCst);
}
