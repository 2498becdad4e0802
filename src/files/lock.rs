//! An exclusive, advisory lock on a result folder for the duration of a run.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The file in a result folder whose lock [`FolderLock`] holds.
pub const LOCK_FILE: &str = ".hpsoga.lock";

/// An exclusive lock on a folder, held until it is dropped: two runs
/// writing one folder at once would mix their files, so the second is
/// refused, naming the first.
///
/// The lock is the operating system's advisory lock on [`LOCK_FILE`] in
/// the folder (`flock` on Unix, `LockFileEx` on Windows): it is released
/// when the process ends, however it ends, so a killed run never leaves
/// the folder locked. The file holds the process id of the holder, for the
/// message; it stays in the folder between runs. Advisory means that only
/// programs that take the lock (this crate) respect it, and a network file
/// system that does not support locks refuses to lock, with its error.
///
/// ```
/// use hpsoga::Error;
/// use hpsoga::files::FolderLock;
///
/// let dir = tempfile::tempdir().map_err(|e| Error::file("tmp", "create", e))?;
/// let first = FolderLock::acquire(dir.path())?;
/// let second = FolderLock::acquire(dir.path()).unwrap_err();
/// assert!(matches!(second, Error::FolderInUse { .. }));
/// assert!(second.to_string().contains(&std::process::id().to_string()));
/// drop(first);
/// assert!(FolderLock::acquire(dir.path()).is_ok());
/// # Ok::<(), Error>(())
/// ```
#[derive(Debug)]
pub struct FolderLock {
    // Held open: closing it releases the lock.
    _file: std::fs::File,
    dir: PathBuf,
}

impl FolderLock {
    /// Locks `dir`, creating it if needed.
    ///
    /// # Errors
    /// [`Error::FolderInUse`] when another run holds the lock, naming its
    /// process; [`Error::File`] when the folder or its lock file cannot be
    /// created or the file system cannot lock.
    pub fn acquire(dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(dir).map_err(|e| Error::file(dir, "create", e))?;
        let path = dir.join(LOCK_FILE);
        // A link planted as the lock file is removed, not followed: the
        // lock file is written, and its target is not the run's to write.
        if std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink()) {
            std::fs::remove_file(&path).map_err(|e| Error::file(&path, "remove", e))?;
        }
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| Error::file(&path, "create", e))?;
        if !same_regular_file(&file, &path) {
            return Err(Error::file(
                &path,
                "lock",
                std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    "not a regular file of the folder (replaced while it was opened)",
                ),
            ));
        }
        match try_lock_briefly(&file) {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let mut text = String::new();
                // The holder's process id, if it wrote one: a few bytes.
                let _ = (&file).take(64).read_to_string(&mut text);
                let holder = match text.trim().parse::<u32>() {
                    Ok(pid) => format!("process {pid}"),
                    Err(_) => "another process".to_string(),
                };
                return Err(Error::FolderInUse {
                    path: dir.display().to_string(),
                    holder,
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(Error::file(&path, "lock", e)),
        }
        // Ours now: say whose it is.
        file.set_len(0)
            .and_then(|()| file.write_all(format!("{}\n", std::process::id()).as_bytes()))
            .map_err(|e| Error::file(&path, "write", e))?;
        Ok(FolderLock {
            _file: file,
            dir: dir.to_path_buf(),
        })
    }

    /// The locked folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

/// Tries the lock a few times over about 50 ms before calling it held.
///
/// A lock on Unix belongs to the open file, which a child process shares
/// from its fork until its program starts (the file is closed on exec): a
/// run that spawns a process just as the previous set's lock is released
/// would otherwise see that lock held for a moment after it was dropped.
fn try_lock_briefly(file: &std::fs::File) -> std::result::Result<(), std::fs::TryLockError> {
    const TRIES: u32 = 6;
    for _ in 1..TRIES {
        match file.try_lock() {
            Err(std::fs::TryLockError::WouldBlock) => {
                std::thread::sleep(std::time::Duration::from_millis(10));
            }
            other => return other,
        }
    }
    file.try_lock()
}

/// Whether the open `file` is the regular file at `path` itself (not one a
/// link swapped in after the check named).
fn same_regular_file(file: &std::fs::File, path: &Path) -> bool {
    let (Ok(opened), Ok(named)) = (file.metadata(), std::fs::symlink_metadata(path)) else {
        return false;
    };
    if !opened.is_file() || !named.is_file() {
        return false;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        opened.dev() == named.dev() && opened.ino() == named.ino()
    }
    #[cfg(not(unix))]
    {
        true
    }
}
