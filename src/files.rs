//! Reading inputs and writing results so that hostile files cannot hang or
//! exhaust a process, and a kill or a full disk never leaves a torn result.
//!
//! - [`read_text`] reads a regular file of at most a given size: a FIFO, a
//!   device or `/dev/zero` is refused before it is read.
//! - [`write_atomic`] writes a file through a temporary file in the same
//!   folder, flushed to disk, then renamed over the target: readers see the
//!   old file or the new one, never half of one, and a symbolic link at the
//!   target is replaced, not followed.
//! - [`ResultSet`] groups the files of one run: it marks the manifest
//!   incomplete before the first write and writes the manifest listing
//!   every file last, so a folder whose manifest says complete holds one
//!   complete set.
//!
//! ```
//! use hpsoga::files::{ResultSet, read_text};
//!
//! let dir = tempfile::tempdir().map_err(|e| hpsoga::Error::file("tmp", "create", e))?;
//! let mut set = ResultSet::begin(dir.path())?;
//! set.write("answer.txt", b"42\n")?;
//! set.finish()?;
//! assert_eq!(read_text(&dir.path().join("answer.txt"), 1024)?, "42\n");
//! assert!(ResultSet::is_complete(dir.path())?);
//! # Ok::<(), hpsoga::Error>(())
//! ```

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The largest input file [`read_text`] reads by default, bytes (16 MiB):
/// a scenario or a solution file is a few kilobytes.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// The manifest [`ResultSet`] writes last.
pub const MANIFEST: &str = "manifest.json";

fn file_error(path: &Path, operation: &'static str, e: std::io::Error) -> Error {
    Error::file(path, operation, e)
}

/// A failure that is not the system's (a file too long, not UTF-8, not a
/// regular file), as an [`std::io::Error`] of kind `InvalidData`.
fn invalid(reason: impl Into<String>) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidData, reason.into())
}

/// Reads a UTF-8 text file of at most `limit` bytes.
///
/// # Errors
/// [`Error::File`] naming the path when it does not exist, is not a regular
/// file (a folder, FIFO or device, refused before it is opened, so that
/// reading never blocks), is longer than `limit`, is not UTF-8, or cannot
/// be read.
pub fn read_text(path: &Path, limit: u64) -> Result<String> {
    let meta = std::fs::metadata(path).map_err(|e| file_error(path, "read", e))?;
    if !meta.is_file() {
        return Err(file_error(path, "read", invalid("not a regular file")));
    }
    if meta.len() > limit {
        return Err(file_error(
            path,
            "read",
            invalid(format!(
                "{} bytes, more than the limit of {limit}",
                meta.len()
            )),
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| file_error(path, "open", e))?;
    // The length may have changed since: read one byte past the limit to
    // know.
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| file_error(path, "read", e))?;
    if bytes.len() as u64 > limit {
        return Err(file_error(
            path,
            "read",
            invalid(format!("more than the limit of {limit} bytes")),
        ));
    }
    String::from_utf8(bytes)
        .map_err(|e| file_error(path, "read", invalid(format!("not UTF-8: {e}"))))
}

/// Writes `bytes` to `path` atomically: to a temporary file in the same
/// folder, flushed to disk, then renamed over `path`. A kill at any moment
/// leaves the previous file or the new one; a full disk fails before the
/// rename and leaves the previous file; a symbolic link at `path` is
/// replaced by the file, its target untouched.
///
/// # Errors
/// [`Error::File`] naming the path and the step that failed (`create`,
/// `write`, `flush`, `rename`).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    // A temporary file is private (0600) by default; a result file gets
    // what `std::fs::write` would give it: the mode of the file it
    // replaces, or 0666 less the umask.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut file = builder
        .tempfile_in(dir)
        .map_err(|e| file_error(path, "create", e))?;
    if let Ok(old) = std::fs::symlink_metadata(path)
        && old.is_file()
    {
        file.as_file()
            .set_permissions(old.permissions())
            .map_err(|e| file_error(path, "create", e))?;
    }
    file.write_all(bytes)
        .map_err(|e| file_error(path, "write", e))?;
    file.as_file()
        .sync_all()
        .map_err(|e| file_error(path, "flush", e))?;
    file.persist(path)
        .map_err(|e| file_error(path, "rename", e.error))?;
    Ok(())
}

/// The files of one run in one folder, marked complete by a manifest that
/// is written last.
///
/// [`begin`](ResultSet::begin) marks the manifest incomplete (keeping the
/// names of the previous set's files), so that from the first write on the
/// folder does not claim to hold a complete set; each
/// [`write`](ResultSet::write) is atomic ([`write_atomic`]);
/// [`finish`](ResultSet::finish) writes [`MANIFEST`], listing every file
/// with its length and FNV-1a hash, and removes the files the previous
/// manifest listed that this set did not rewrite, so that no stale file of
/// an earlier run stays beside the new ones.
#[derive(Debug)]
pub struct ResultSet {
    dir: PathBuf,
    previous: Vec<String>,
    written: Vec<Listed>,
}

impl ResultSet {
    /// Starts a set in `dir`, creating the folder if needed and marking its
    /// manifest incomplete.
    ///
    /// # Errors
    /// [`Error::File`] when the folder cannot be created or the manifest
    /// cannot be written.
    pub fn begin(dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(dir).map_err(|e| file_error(dir, "create", e))?;
        // Only names inside the folder: a planted manifest cannot make
        // `finish` remove anything elsewhere.
        let previous: Vec<Listed> = read_manifest(dir)
            .map(|m| m.files.into_iter().filter(|f| is_inside(&f.name)).collect())
            .unwrap_or_default();
        let set = ResultSet {
            dir: dir.to_path_buf(),
            previous: previous.into_iter().map(|f| f.name).collect(),
            written: Vec::new(),
        };
        // The manifest now says "incomplete" but keeps the old names, so
        // that a set killed before it finishes still tells the next one
        // which stale files to remove.
        set.mark_incomplete()?;
        Ok(set)
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Writes one file of the set, `name` relative to the folder (a
    /// sub-folder is created if needed).
    ///
    /// # Errors
    /// [`Error::File`] as [`write_atomic`]; [`Error::InvalidSetting`] for a
    /// name that is absolute, climbs out of the folder with `..`, or is the
    /// manifest's.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        if !is_inside(name) || name == MANIFEST {
            return Err(Error::setting(
                "result file name",
                name,
                "a relative path inside the folder, other than the manifest",
            ));
        }
        let path = self.dir.join(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| file_error(parent, "create", e))?;
        }
        let known = self.previous.iter().any(|n| n == name);
        if !known && !self.written.iter().any(|f| f.name == name) {
            // Named in the incomplete manifest before it exists, so that a
            // kill now leaves no file the next set does not know of.
            self.previous.push(name.to_string());
            self.mark_incomplete()?;
        }
        write_atomic(&path, bytes)?;
        self.written.retain(|f| f.name != name);
        self.written.push(Listed {
            name: name.to_string(),
            bytes: bytes.len() as u64,
            fnv1a: format!("{:016x}", fnv1a(bytes)),
        });
        Ok(())
    }

    /// Writes the manifest as incomplete, naming every file of this set
    /// and of the sets before it.
    fn mark_incomplete(&self) -> Result<()> {
        let files = self
            .previous
            .iter()
            .map(|name| Listed {
                name: name.clone(),
                bytes: 0,
                fnv1a: String::new(),
            })
            .collect();
        self.write_manifest(&Manifest {
            complete: false,
            files,
        })
    }

    fn write_manifest(&self, manifest: &Manifest) -> Result<()> {
        let path = self.dir.join(MANIFEST);
        let text = serde_json::to_string_pretty(manifest)
            .map_err(|e| file_error(&path, "encode", e.into()))?;
        write_atomic(&path, (text + "\n").as_bytes())
    }

    /// Writes the manifest, which marks the set complete, and removes the
    /// files of the previous sets (finished or not) that this one did not
    /// write.
    ///
    /// # Errors
    /// [`Error::File`] when the manifest cannot be written or a stale file
    /// cannot be removed.
    pub fn finish(self) -> Result<()> {
        for stale in &self.previous {
            if self.written.iter().any(|f| &f.name == stale) {
                continue;
            }
            let path = self.dir.join(stale);
            match std::fs::remove_file(&path) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(file_error(&path, "remove", e)),
            }
        }
        self.write_manifest(&Manifest {
            complete: true,
            files: self.written.clone(),
        })
    }

    /// Whether `dir`'s manifest says complete and every file it lists
    /// matches it (length and hash).
    ///
    /// # Errors
    /// [`Error::File`] when a listed file exists but cannot be read.
    pub fn is_complete(dir: &Path) -> Result<bool> {
        let Some(manifest) = read_manifest(dir) else {
            return Ok(false);
        };
        for listed in &manifest.files {
            let path = dir.join(&listed.name);
            let bytes = match std::fs::read(&path) {
                Ok(b) => b,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
                Err(e) => return Err(file_error(&path, "read", e)),
            };
            if bytes.len() as u64 != listed.bytes
                || format!("{:016x}", fnv1a(&bytes)) != listed.fnv1a
            {
                return Ok(false);
            }
        }
        Ok(manifest.complete)
    }
}

#[derive(serde::Serialize, serde::Deserialize)]
struct Manifest {
    complete: bool,
    files: Vec<Listed>,
}

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Listed {
    name: String,
    bytes: u64,
    fnv1a: String,
}

fn read_manifest(dir: &Path) -> Option<Manifest> {
    let text = read_text(&dir.join(MANIFEST), MAX_INPUT_BYTES).ok()?;
    serde_json::from_str(&text).ok()
}

/// Whether `name` is a relative path that stays inside its folder.
fn is_inside(name: &str) -> bool {
    let p = Path::new(name);
    !name.is_empty()
        && !p.is_absolute()
        && p.components()
            .all(|c| matches!(c, std::path::Component::Normal(_)))
}

/// FNV-1a, 64 bits: a check against torn or edited files, not a
/// cryptographic hash.
pub(crate) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
