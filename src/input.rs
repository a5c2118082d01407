//! Reading the files a command is given: regular files only, and only up to a stated size, so a
//! path to a device (`/dev/zero`), a FIFO or a huge file is refused at once instead of read
//! forever, hung on, or printed back in an error message.

use std::io::Read;
use std::path::{Path, PathBuf};

/// Largest scenario or robot file read, bytes (such a file is a few kilobytes).
pub const MAX_TEXT_BYTES: u64 = 1 << 20;

/// What kind of thing is at a path that is not a regular file, for messages.
pub fn kind_name(t: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_dir() {
        "a folder"
    } else if t.is_fifo() {
        "a FIFO (named pipe)"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_symlink() {
        "a symbolic link"
    } else {
        "not a regular file"
    }
}

/// Why a file was not read (without the path: callers add the file and the key).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReadError(pub String);

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// `None` when `path` is a regular file of at most `max` bytes (or does not exist: the caller's
/// own message covers that), else why it may not be read. Never blocks (a FIFO is not opened).
pub fn refuse(path: &Path, max: u64) -> Option<ReadError> {
    let meta = std::fs::metadata(path).ok()?;
    check_meta(&meta, max).err()
}

fn check_meta(meta: &std::fs::Metadata, max: u64) -> Result<(), ReadError> {
    let t = meta.file_type();
    if t.is_dir() {
        return Err(ReadError("is a folder, not a file".into()));
    }
    if !t.is_file() {
        return Err(ReadError(format!(
            "is {}, not a regular file: taut reads only regular files",
            kind_name(t)
        )));
    }
    if meta.len() > max {
        return Err(ReadError(format!(
            "is {} bytes, more than the {max} bytes a file of this kind may have",
            meta.len()
        )));
    }
    Ok(())
}

/// The text of the regular file at `path`, at most `max` bytes, UTF-8. The file is opened
/// without blocking and checked through its handle, so it cannot be swapped for a FIFO between
/// the check and the read, and a file that grows while read is cut at `max + 1` bytes and refused.
pub fn read_text(path: &Path, max: u64) -> Result<String, ReadError> {
    use std::os::unix::fs::OpenOptionsExt;
    let f = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(|e| ReadError(e.to_string()))?;
    let meta = f.metadata().map_err(|e| ReadError(e.to_string()))?;
    check_meta(&meta, max)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    f.take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| ReadError(e.to_string()))?;
    if bytes.len() as u64 > max {
        return Err(ReadError(format!("grew beyond {max} bytes while it was read")));
    }
    String::from_utf8(bytes).map_err(|e| {
        ReadError(format!(
            "is not UTF-8 text (invalid byte at offset {}): not a TOML file",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// The robot files a scenario file names (`robot`, `plant_robot`), resolved relative to it, with
/// their keys; read loosely (an unreadable or malformed scenario names none: its loader reports it).
pub fn scenario_parts(path: &Path) -> Vec<(&'static str, PathBuf)> {
    let Ok(text) = read_text(path, MAX_TEXT_BYTES) else {
        return Vec::new();
    };
    let Ok(doc) = toml::from_str::<toml::Table>(&text) else {
        return Vec::new();
    };
    ["robot", "plant_robot"]
        .into_iter()
        .filter_map(|key| {
            let target = doc.get(key)?.as_str()?;
            Some((key, resolve(path, target)))
        })
        .collect()
}

/// Refuse, before anything reads them, a scenario file or a robot file it names that is not a
/// regular file of at most [`MAX_TEXT_BYTES`]: `path: why` or `` path: `robot` = ...: why ``.
/// Files that do not exist pass (the loaders say so with their own messages).
pub fn preflight_scenario(path: &Path) -> Result<(), String> {
    if let Some(e) = refuse(path, MAX_TEXT_BYTES) {
        return Err(format!("{}: {e}", path.display()));
    }
    for (key, robot) in scenario_parts(path) {
        if let Some(e) = refuse(&robot, MAX_TEXT_BYTES) {
            return Err(format!("{}: `{key}` = {}: {e}", path.display(), robot.display()));
        }
    }
    Ok(())
}

/// `target` as named in the file at `scenario`: an absolute path as it is, a relative one from
/// the file's folder.
pub(crate) fn resolve(scenario: &Path, target: &str) -> PathBuf {
    let t = Path::new(target);
    if t.is_absolute() {
        t.to_path_buf()
    } else {
        scenario.parent().unwrap_or(Path::new(".")).join(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_folders_and_large_files_are_refused_without_reading() {
        let e = read_text(Path::new("/dev/zero"), MAX_TEXT_BYTES).unwrap_err();
        assert!(e.0.contains("character device"), "{e}");
        let e = read_text(Path::new("/"), MAX_TEXT_BYTES).unwrap_err();
        assert!(e.0.contains("folder"), "{e}");
        let dir = std::env::temp_dir().join(format!("taut-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let big = dir.join("big.toml");
        std::fs::write(&big, vec![b'#'; 2000]).unwrap();
        let e = read_text(&big, 1000).unwrap_err();
        assert!(e.0.contains("2000 bytes"), "{e}");
        assert_eq!(read_text(&big, 2000).unwrap().len(), 2000);
        std::fs::write(&big, [b'a', 0xff, b'b']).unwrap();
        assert!(read_text(&big, 10).unwrap_err().0.contains("not UTF-8"));
        let fifo = dir.join("pipe.toml");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        assert!(read_text(&fifo, 10).unwrap_err().0.contains("FIFO"));
        assert!(refuse(&fifo, 10).unwrap().0.contains("FIFO"));
        assert!(refuse(&dir.join("absent.toml"), 10).is_none());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
