//! The output files of a command, as one transaction. Every path is checked before the work
//! starts ([`Outputs::file`], [`Outputs::dir`]): it must not be a file the command reads (compared
//! by device and inode, so through symbolic and hard links), its folder must exist, and an
//! existing target must be a regular file (a symbolic link is written through, to its target;
//! devices, FIFOs and folders are refused). Each file gets a temporary beside its target at once,
//! so an unwritable folder is found up front; content goes into the temporaries as the command
//! runs, and [`Outputs::commit`] renames them all only when everything succeeded. Dropped without
//! a commit (an error, exit 2) or ended by a signal ([`crate::interrupt`]), it removes them: no
//! output is created, replaced or half-written.

use crate::interrupt;
use anyhow::{anyhow, bail, Result};
use std::io::Write;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

/// A file the command reads, by its device and inode.
#[derive(Debug, Clone)]
struct Input {
    /// What it is, with its path: "the scenario file s.toml".
    what: String,
    id: (u64, u64),
}

#[derive(Debug)]
struct Staged {
    flag: String,
    shown: PathBuf,
    /// The file that is replaced: the path with its symbolic links followed.
    target: PathBuf,
    tmp: PathBuf,
    /// Temporaries that a writer (the Rerun recorder) makes beside `tmp`.
    extra: Vec<PathBuf>,
    /// Not to be written after all ([`Outputs::discard`]).
    discarded: bool,
}

#[derive(Debug)]
struct StagedDir {
    flag: String,
    shown: PathBuf,
    target: PathBuf,
    figures: Vec<(String, Vec<u8>)>,
}

/// An output file of an [`Outputs`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileId(usize);

/// An output folder of an [`Outputs`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DirId(usize);

/// The output files and folders of one command; see the [module](self) doc.
#[derive(Debug, Default)]
pub struct Outputs {
    inputs: Vec<Input>,
    files: Vec<Staged>,
    dirs: Vec<StagedDir>,
}

/// Most symbolic links followed from an output path.
const MAX_LINKS: usize = 40;

/// `path` with its symbolic links followed (to a target that need not exist yet).
fn follow_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let t = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if t.is_relative() => dir.join(t),
                    _ => t,
                };
            }
            Ok(_) => return Ok(p),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links"
    )))
}

/// The folder a file path is in (`.` for a bare name).
fn folder(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A comparable spelling of `path`: its folder canonical, its name as is.
fn identity(path: &Path) -> PathBuf {
    let name = path.file_name().map(PathBuf::from).unwrap_or_default();
    std::fs::canonicalize(folder(path))
        .map(|d| d.join(&name))
        .unwrap_or_else(|_| path.to_path_buf())
}

static SEQ: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// A new temporary's path beside `target`.
fn temp_beside(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let seq = SEQ.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    folder(target).join(format!(".{name}.taut-{}-{seq}.tmp", std::process::id()))
}

impl Outputs {
    /// No inputs, no outputs.
    pub fn new() -> Self {
        Self::default()
    }

    /// A file the command reads, described by `what` ("the scenario file s.toml"): no output
    /// may be it. A path that does not exist is ignored (its reader reports it).
    pub fn input(&mut self, what: String, path: &Path) {
        if let Ok(m) = std::fs::metadata(path) {
            self.inputs.push(Input {
                what,
                id: (m.dev(), m.ino()),
            });
        }
    }

    /// A scenario file and the robot files it names (`robot`, `plant_robot`).
    pub fn scenario(&mut self, path: &Path) {
        self.input(format!("the scenario file {}", path.display()), path);
        for (key, robot) in crate::input::scenario_parts(path) {
            let what = format!(
                "the robot file {} (`{key}` of {})",
                robot.display(),
                path.display()
            );
            self.input(what, &robot);
        }
    }

    fn reads(&self, m: &std::fs::Metadata) -> Option<&Input> {
        self.inputs.iter().find(|i| i.id == (m.dev(), m.ino()))
    }

    fn refuse_input(&self, flag: &str, shown: &Path, target: &Path, m: &std::fs::Metadata) -> Result<()> {
        if let Some(i) = self.reads(m) {
            let via = if target != shown {
                format!(" (it leads to {})", target.display())
            } else {
                String::new()
            };
            bail!(
                "{flag} {}{via}: is {} that this command reads; write the output elsewhere",
                shown.display(),
                i.what
            );
        }
        Ok(())
    }

    fn taken(&self, flag: &str, shown: &Path, id: &Path) -> Result<()> {
        let other = self
            .files
            .iter()
            .map(|f| (&f.flag, &f.shown, identity(&f.target)))
            .chain(self.dirs.iter().map(|d| (&d.flag, &d.shown, identity(&d.target))))
            .find(|(_, _, o)| o == id);
        if let Some((f, s, _)) = other {
            bail!(
                "{flag} {} and {f} {}: the same path for two outputs",
                shown.display(),
                s.display()
            );
        }
        Ok(())
    }

    /// An output file given with `flag`: checked, and its temporary created.
    pub fn file(&mut self, flag: &str, path: &Path) -> Result<FileId> {
        let bad = |why: String| anyhow!("{flag} {}: {why}", path.display());
        if path.file_name().is_none() {
            return Err(bad("must name a file, e.g. out/run.csv".into()));
        }
        let target = follow_links(path).map_err(|e| bad(e.to_string()))?;
        let mut mode = None;
        if let Ok(m) = std::fs::symlink_metadata(&target) {
            if !m.file_type().is_file() {
                return Err(bad(format!(
                    "is {}: an output is written to a temporary file beside it and renamed over it, so it \
                     must be a regular file or a new path",
                    crate::input::kind_name(m.file_type())
                )));
            }
            self.refuse_input(flag, path, &target, &m)?;
            mode = Some(m.permissions());
        }
        let dir = folder(&target);
        match std::fs::metadata(&dir) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => return Err(bad(format!("{} is not a folder", dir.display()))),
            Err(_) => return Err(bad(format!("the folder {} does not exist", dir.display()))),
        }
        self.taken(flag, path, &identity(&target))?;
        let tmp = temp_beside(&target);
        interrupt::track(&tmp);
        let created = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp);
        if let Err(e) = created {
            interrupt::untrack(&tmp);
            return Err(bad(format!("cannot create a file in {}: {e}", dir.display())));
        }
        if let Some(p) = mode {
            let _ = std::fs::set_permissions(&tmp, p);
        }
        self.files.push(Staged {
            flag: flag.to_string(),
            shown: path.to_path_buf(),
            target,
            tmp,
            extra: Vec::new(),
            discarded: false,
        });
        Ok(FileId(self.files.len() - 1))
    }

    /// An output folder given with `flag` (figures): an existing folder, or a path whose nearest
    /// existing ancestor is a folder (it is created at [`Outputs::commit`]).
    pub fn dir(&mut self, flag: &str, path: &Path) -> Result<DirId> {
        let bad = |why: String| anyhow!("{flag} {}: {why}", path.display());
        let target = follow_links(path).map_err(|e| bad(e.to_string()))?;
        let mut probe = target.clone();
        loop {
            match std::fs::metadata(&probe) {
                Ok(m) if m.is_dir() => break,
                Ok(m) => {
                    return Err(bad(format!(
                        "{} is {}, not a folder",
                        probe.display(),
                        crate::input::kind_name(m.file_type())
                    )))
                }
                Err(_) => match probe.parent() {
                    Some(p) if !p.as_os_str().is_empty() => probe = p.to_path_buf(),
                    _ => break,
                },
            }
        }
        self.taken(flag, path, &identity(&target))?;
        self.dirs.push(StagedDir {
            flag: flag.to_string(),
            shown: path.to_path_buf(),
            target,
            figures: Vec::new(),
        });
        Ok(DirId(self.dirs.len() - 1))
    }

    /// The temporary of an output file (for a writer that opens it itself).
    pub fn tmp(&self, id: FileId) -> &Path {
        &self.files[id.0].tmp
    }

    /// A temporary that a writer of `id` makes beside it (removed with it).
    pub fn also_remove(&mut self, id: FileId, path: PathBuf) {
        interrupt::track(&path);
        self.files[id.0].extra.push(path);
    }

    /// The shown path of an output file, for messages.
    pub fn shown(&self, id: FileId) -> &Path {
        &self.files[id.0].shown
    }

    /// Do not write `id` after all: its temporary is removed now and the commit leaves its target
    /// as it was.
    pub fn discard(&mut self, id: FileId) {
        let f = &mut self.files[id.0];
        for p in std::iter::once(&f.tmp).chain(&f.extra) {
            let _ = std::fs::remove_file(p);
            interrupt::untrack(p);
        }
        f.discarded = true;
    }

    /// Replace the content of `id`'s temporary with `bytes`.
    pub fn write(&mut self, id: FileId, bytes: &[u8]) -> Result<()> {
        let f = &self.files[id.0];
        let r = std::fs::File::create(&f.tmp).and_then(|mut w| w.write_all(bytes).and_then(|_| w.sync_all()));
        r.map_err(|e| anyhow!("{} {}: cannot write: {e}", f.flag, f.shown.display()))
    }

    /// `id`'s temporary opened for writing (emptied), for a writer that streams into it.
    pub fn open(&self, id: FileId) -> Result<std::fs::File> {
        let f = &self.files[id.0];
        std::fs::File::create(&f.tmp)
            .map_err(|e| anyhow!("{} {}: cannot write: {e}", f.flag, f.shown.display()))
    }

    /// Figures `(file name, SVG)` to write into the folder `id` at the commit.
    pub fn figures(&mut self, id: DirId, figures: Vec<(String, String)>) {
        self.dirs[id.0]
            .figures
            .extend(figures.into_iter().map(|(n, s)| (n, s.into_bytes())));
    }

    /// Write the folders' figures to temporaries, then rename every temporary over its target;
    /// nothing is renamed unless every temporary was written. Returns the files written.
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        let mut temps = interrupt::lock();
        let mut renames: Vec<(PathBuf, PathBuf)> = self
            .files
            .iter()
            .filter(|f| !f.discarded)
            .map(|f| (f.tmp.clone(), f.target.clone()))
            .collect();
        let own = renames.len();
        let mut created: Vec<PathBuf> = Vec::new();
        let staged = self.stage_figures(&mut temps, &mut renames, &mut created);
        if let Err(e) = staged {
            for (tmp, _) in &renames[own..] {
                let _ = std::fs::remove_file(tmp);
                temps.retain(|t| t != tmp);
            }
            for d in created.iter().rev() {
                let _ = std::fs::remove_dir(d);
            }
            drop(temps);
            return Err(e);
        }
        let mut written = Vec::new();
        let mut first_err = None;
        for (tmp, target) in &renames {
            match std::fs::rename(tmp, target) {
                Ok(()) => written.push(target.clone()),
                Err(e) => {
                    let _ = std::fs::remove_file(tmp);
                    first_err.get_or_insert(anyhow!("{}: cannot write: {e}", target.display()));
                }
            }
            temps.retain(|t| t != tmp);
        }
        for f in &self.files {
            for x in &f.extra {
                let _ = std::fs::remove_file(x);
                temps.retain(|t| t != x);
            }
        }
        interrupt::set_committed();
        self.files.clear();
        self.dirs.clear();
        drop(temps);
        match first_err {
            Some(e) => Err(e),
            None => Ok(written),
        }
    }

    fn stage_figures(
        &self,
        temps: &mut Vec<PathBuf>,
        renames: &mut Vec<(PathBuf, PathBuf)>,
        created: &mut Vec<PathBuf>,
    ) -> Result<()> {
        for d in &self.dirs {
            if d.figures.is_empty() {
                continue;
            }
            let bad = |why: String| anyhow!("{} {}: {why}", d.flag, d.shown.display());
            let mut missing = Vec::new();
            let mut p = d.target.clone();
            while std::fs::metadata(&p).is_err() {
                missing.push(p.clone());
                match p.parent() {
                    Some(q) if !q.as_os_str().is_empty() => p = q.to_path_buf(),
                    _ => break,
                }
            }
            for m in missing.iter().rev() {
                std::fs::create_dir(m).map_err(|e| bad(format!("cannot create {}: {e}", m.display())))?;
                created.push(m.clone());
            }
            for (name, bytes) in &d.figures {
                let target = d.target.join(name);
                let shown = d.shown.join(name);
                if let Ok(m) = std::fs::symlink_metadata(&target) {
                    if !m.file_type().is_file() {
                        return Err(bad(format!(
                            "{} is {}, not a regular file",
                            shown.display(),
                            crate::input::kind_name(m.file_type())
                        )));
                    }
                    self.refuse_input(&d.flag, &shown, &target, &m)?;
                }
                let tmp = temp_beside(&target);
                temps.push(tmp.clone());
                renames.push((tmp.clone(), target));
                std::fs::File::create(&tmp)
                    .and_then(|mut w| w.write_all(bytes).and_then(|_| w.sync_all()))
                    .map_err(|e| bad(format!("cannot write {}: {e}", shown.display())))?;
            }
        }
        Ok(())
    }
}

impl Drop for Outputs {
    /// Without a commit: remove every temporary.
    fn drop(&mut self) {
        for f in &self.files {
            for p in std::iter::once(&f.tmp).chain(&f.extra) {
                let _ = std::fs::remove_file(p);
                interrupt::untrack(p);
            }
        }
    }
}

/// A CSV table built in memory.
#[derive(Debug, Clone, Default)]
pub struct Csv {
    text: String,
}

impl Csv {
    /// Start with a header row.
    pub fn new(header: &[&str]) -> Self {
        let mut text = header.join(",");
        text.push('\n');
        Csv { text }
    }
    /// Append a row of numbers (full precision).
    pub fn row(&mut self, values: &[f64]) {
        use std::fmt::Write as _;
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.text.push(',');
            }
            let _ = write!(self.text, "{v}");
        }
        self.text.push('\n');
    }
    /// Append a raw line (already comma separated).
    pub fn raw(&mut self, line: &str) {
        self.text.push_str(line);
        self.text.push('\n');
    }
    pub fn as_bytes(&self) -> &[u8] {
        self.text.as_bytes()
    }
    pub fn into_string(self) -> String {
        self.text
    }
}

/// `a/b.csv` -> `a/b.<suffix>.csv`; any other extension also becomes `.csv` (`a/b.toml` ->
/// `a/b.<suffix>.csv`), so a CSV never gets a scenario's extension.
pub fn sibling(path: &Path, suffix: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    path.with_file_name(format!("{stem}.{suffix}.csv"))
}
