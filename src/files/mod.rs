//! Reading inputs and writing results so that hostile files cannot hang or
//! exhaust a process, and a kill or a full disk never leaves a torn result.
//!
//! - [`read_text`] reads a regular file of at most a given size: a FIFO, a
//!   device or `/dev/zero` is refused before it is read.
//! - [`write_atomic`] writes a file through a temporary file in the same
//!   folder, flushed to disk, then renamed over the target: readers see the
//!   old file or the new one, never half of one, and a symbolic link at the
//!   target is replaced, not followed.
//!   [`sweep_temporaries`] removes what a kill during such a write left.
//! - [`ResultSet`] groups the files of one run: it locks the folder for
//!   the run's duration ([`FolderLock`]), marks the manifest incomplete
//!   before the first write and writes the manifest listing every file
//!   last, so a folder whose manifest says complete holds one complete set.
//!   No path under the folder is followed through a symbolic link.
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
use std::path::Path;

use crate::error::{Error, Result};

mod lock;
mod result_set;

pub use lock::{FolderLock, LOCK_FILE};
pub use result_set::ResultSet;

/// The largest input file [`read_text`] reads by default, bytes (16 MiB):
/// a scenario or a solution file is a few kilobytes.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// The manifest [`ResultSet`] writes last.
pub const MANIFEST: &str = "manifest.json";

/// The largest result file [`ResultSet::is_complete`] reads to check its
/// hash, bytes (1 GiB): a manifest listing more is not believed.
pub const MAX_RESULT_BYTES: u64 = 1 << 30;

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
    let prefix = temporary_prefix(path);
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(TEMPORARY_SUFFIX);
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

/// How the temporary files of [`write_atomic`] end.
const TEMPORARY_SUFFIX: &str = ".tmp";

/// How the temporary files of [`write_atomic`] for `path` begin: a dot,
/// the target's name (its first 100 bytes, so that the temporary's name
/// stays within a file system's limit) and a dot; a random part and
/// [`TEMPORARY_SUFFIX`] follow.
fn temporary_prefix(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut end = name.len().min(100);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    format!(".{}.", &name[..end])
}

/// Removes the temporary files that [`write_atomic`] left beside `path`
/// when it was killed between creating one and renaming it, and returns
/// how many it removed.
///
/// Only regular files named as `write_atomic`'s temporaries for this very
/// `path` are removed (`.<name>.<random>.tmp`); a link, a folder or any
/// other file is left alone. Call it when nothing else writes `path`:
/// [`Run::minimize_checkpointed`](crate::Run::minimize_checkpointed) does
/// for its checkpoint, and [`ResultSet::begin`] for the folder it locks.
///
/// ```
/// use hpsoga::files::{sweep_temporaries, write_atomic};
///
/// let dir = tempfile::tempdir().map_err(|e| hpsoga::Error::file("tmp", "create", e))?;
/// let path = dir.path().join("run.ckpt");
/// // What a kill during a write leaves behind:
/// std::fs::write(dir.path().join(".run.ckpt.a1b2c3.tmp"), b"half")
///     .map_err(|e| hpsoga::Error::file("tmp", "write", e))?;
/// write_atomic(&path, b"whole")?;
/// assert_eq!(sweep_temporaries(&path)?, 1);
/// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
/// # Ok::<(), hpsoga::Error>(())
/// ```
///
/// # Errors
/// [`Error::File`] when the folder cannot be listed or a temporary cannot
/// be removed. A folder that does not exist holds none: `Ok(0)`.
pub fn sweep_temporaries(path: &Path) -> Result<usize> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let prefix = temporary_prefix(path);
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(file_error(dir, "list", e)),
    };
    let mut removed = 0;
    for entry in entries {
        let entry = entry.map_err(|e| file_error(dir, "list", e))?;
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let Some(middle) = name
            .strip_prefix(&prefix)
            .and_then(|r| r.strip_suffix(TEMPORARY_SUFFIX))
        else {
            continue;
        };
        // tempfile's random part: six letters or digits.
        if middle.len() != 6 || !middle.bytes().all(|b| b.is_ascii_alphanumeric()) {
            continue;
        }
        let file = entry.path();
        // The entry itself, not what a link names.
        match std::fs::symlink_metadata(&file) {
            Ok(m) if m.is_file() => {}
            _ => continue,
        }
        match std::fs::remove_file(&file) {
            Ok(()) => removed += 1,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(file_error(&file, "remove", e)),
        }
    }
    Ok(removed)
}

pub(crate) use crate::fingerprint::fnv1a;
