//! The files of one run in one folder, marked complete by a manifest that
//! is written last.

use std::io::Read;
use std::path::{Component, Path, PathBuf};

use crate::error::{Error, Result};

use super::lock::{FolderLock, LOCK_FILE};
use super::{MANIFEST, MAX_INPUT_BYTES, MAX_RESULT_BYTES, fnv1a, read_text, sweep_temporaries};

/// The most names a manifest may list; one listing more is not believed.
const MAX_LISTED: usize = 100_000;

/// The files of one run in one folder, marked complete by a manifest that
/// is written last.
///
/// [`begin`](ResultSet::begin) locks the folder ([`FolderLock`]) until the
/// set is finished or dropped, so that a second run into the same folder
/// is refused, naming the first. The first [`write`](ResultSet::write)
/// marks the manifest incomplete (keeping the names of the previous set's
/// files), so that from then on the folder does not claim to hold a
/// complete set, while a run that fails before it writes leaves the
/// previous set as it was. Each write is atomic ([`write_atomic`]);
/// [`finish`](ResultSet::finish) writes [`MANIFEST`], listing every file
/// with its length and FNV-1a hash, and removes the files the previous
/// manifest listed that this set did not rewrite, so that no stale file of
/// an earlier run stays beside the new ones.
///
/// Nothing under the folder is followed through a symbolic link: a link
/// where a sub-folder goes is replaced by a folder, a link where a file
/// goes is replaced by the file ([`write_atomic`]), and a listed name that
/// passes through a link is neither removed nor read. A manifest that is
/// not one, or that lists a name outside the folder, a name with a NUL, a
/// folder, the lock or the manifest itself, is not obeyed for that name;
/// [`ignored`](ResultSet::ignored) says what, and the next manifest
/// replaces it.
///
/// [`write_atomic`]: super::write_atomic
#[derive(Debug)]
pub struct ResultSet {
    lock: FolderLock,
    previous: Vec<String>,
    written: Vec<Listed>,
    marked: bool,
    ignored: Vec<String>,
}

impl ResultSet {
    /// Starts a set in `dir`: creates the folder if needed, locks it and
    /// removes the temporary files a killed run left in it.
    ///
    /// ```
    /// use hpsoga::Error;
    /// use hpsoga::files::{MANIFEST, ResultSet};
    ///
    /// let dir = tempfile::tempdir().map_err(|e| Error::file("tmp", "create", e))?;
    /// // A manifest planted to make the next run remove a file elsewhere:
    /// std::fs::write(dir.path().join(MANIFEST),
    ///     r#"{"complete": true, "files": [{"name": "../x", "bytes": 0, "fnv1a": ""}]}"#)
    ///     .map_err(|e| Error::file("tmp", "write", e))?;
    /// let set = ResultSet::begin(dir.path())?;
    /// assert!(set.ignored()[0].contains("../x"));
    /// // A second run into the same folder is refused while this one runs.
    /// assert!(matches!(ResultSet::begin(dir.path()), Err(Error::FolderInUse { .. })));
    /// set.finish()?;
    /// # Ok::<(), Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::FolderInUse`] when another run holds the folder;
    /// [`Error::File`] when the folder cannot be created or locked, or a
    /// stale temporary cannot be removed.
    pub fn begin(dir: &Path) -> Result<Self> {
        let lock = FolderLock::acquire(dir)?;
        let (previous, ignored) = read_manifest(dir);
        sweep_temporaries(&dir.join(MANIFEST))?;
        for name in &previous {
            if parents_are_folders(dir, name) {
                sweep_temporaries(&dir.join(name))?;
            }
        }
        Ok(ResultSet {
            lock,
            previous,
            written: Vec::new(),
            marked: false,
            ignored,
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        self.lock.dir()
    }

    /// What the previous manifest held that is not obeyed, one line each
    /// (empty for a folder this crate wrote or a new one).
    pub fn ignored(&self) -> &[String] {
        &self.ignored
    }

    /// Writes one file of the set, `name` relative to the folder (a
    /// sub-folder is created if needed; a link in its place is replaced by
    /// a folder).
    ///
    /// # Errors
    /// [`Error::File`] as [`write_atomic`](super::write_atomic), or when a
    /// sub-folder cannot be made; [`Error::InvalidSetting`] for a name
    /// that is absolute, climbs out of the folder with `..`, holds a NUL,
    /// or is the manifest's or the lock's.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        if let Err(reason) = check_name(name) {
            return Err(Error::setting("result file name", name, reason));
        }
        let path = self.make_parents(name)?;
        let known = self.previous.iter().any(|n| n == name);
        if !known && !self.written.iter().any(|f| f.name == name) {
            // Named in the incomplete manifest before it exists, so that a
            // kill now leaves no file the next set does not know of.
            self.previous.push(name.to_string());
            self.marked = false;
        }
        if !self.marked {
            self.mark_incomplete()?;
            self.marked = true;
        }
        super::write_atomic(&path, bytes)?;
        self.written.retain(|f| f.name != name);
        self.written.push(Listed {
            name: name.to_string(),
            bytes: bytes.len() as u64,
            fnv1a: format!("{:016x}", fnv1a(bytes)),
        });
        Ok(())
    }

    /// Creates the sub-folders of `name`, each a real folder: a link in the
    /// place of one is removed (its target untouched) and a folder made.
    fn make_parents(&self, name: &str) -> Result<PathBuf> {
        let mut path = self.dir().to_path_buf();
        let parts: Vec<_> = Path::new(name).components().collect();
        for part in &parts[..parts.len() - 1] {
            path.push(part);
            match std::fs::symlink_metadata(&path) {
                Ok(m) if m.is_dir() => continue,
                Ok(m) if m.file_type().is_symlink() => {
                    std::fs::remove_file(&path).map_err(|e| Error::file(&path, "remove", e))?;
                }
                Ok(_) => {
                    return Err(Error::file(
                        &path,
                        "create",
                        std::io::Error::new(
                            std::io::ErrorKind::AlreadyExists,
                            "a file where a folder of the result set goes",
                        ),
                    ));
                }
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(Error::file(&path, "create", e)),
            }
            std::fs::create_dir(&path).map_err(|e| Error::file(&path, "create", e))?;
        }
        path.push(parts[parts.len() - 1]);
        Ok(path)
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
        let path = self.dir().join(MANIFEST);
        let text = serde_json::to_string_pretty(manifest)
            .map_err(|e| Error::file(&path, "encode", e.into()))?;
        super::write_atomic(&path, (text + "\n").as_bytes())
    }

    /// Writes the manifest, which marks the set complete, and removes the
    /// files of the previous sets (finished or not) that this one did not
    /// write. Then the folder is unlocked.
    ///
    /// # Errors
    /// [`Error::File`] when the manifest cannot be written or a stale file
    /// cannot be removed.
    pub fn finish(self) -> Result<()> {
        for stale in &self.previous {
            if self.written.iter().any(|f| &f.name == stale) {
                continue;
            }
            // Only a file or a link of the folder itself, reached through
            // real folders: never what a link names, never a folder.
            if !parents_are_folders(self.dir(), stale) {
                continue;
            }
            let path = self.dir().join(stale);
            match std::fs::symlink_metadata(&path) {
                Ok(m) if !m.is_dir() => {}
                _ => continue,
            }
            match std::fs::remove_file(&path) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(Error::file(&path, "remove", e)),
            }
        }
        self.write_manifest(&Manifest {
            complete: true,
            files: self.written.clone(),
        })
    }

    /// Whether `dir`'s manifest says complete and every file it lists
    /// matches it (length and hash), each a regular file reached through
    /// real folders. A file is read only if its length is the listed one,
    /// at most [`MAX_RESULT_BYTES`](super::MAX_RESULT_BYTES).
    ///
    /// # Errors
    /// [`Error::File`] when a listed file exists but cannot be read.
    pub fn is_complete(dir: &Path) -> Result<bool> {
        let Ok(text) = read_regular(&dir.join(MANIFEST)) else {
            return Ok(false);
        };
        let Ok(manifest) = serde_json::from_str::<Manifest>(&text) else {
            return Ok(false);
        };
        if !manifest.complete || manifest.files.len() > MAX_LISTED {
            return Ok(false);
        }
        for listed in &manifest.files {
            if check_name(&listed.name).is_err()
                || !parents_are_folders(dir, &listed.name)
                || listed.bytes > MAX_RESULT_BYTES
            {
                return Ok(false);
            }
            let path = dir.join(&listed.name);
            match std::fs::symlink_metadata(&path) {
                Ok(m) if m.is_file() && m.len() == listed.bytes => {}
                Ok(_) => return Ok(false),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
                Err(e) => return Err(Error::file(&path, "read", e)),
            }
            let mut bytes = Vec::new();
            std::fs::File::open(&path)
                .and_then(|f| f.take(listed.bytes + 1).read_to_end(&mut bytes))
                .map_err(|e| Error::file(&path, "read", e))?;
            if bytes.len() as u64 != listed.bytes
                || format!("{:016x}", fnv1a(&bytes)) != listed.fnv1a
            {
                return Ok(false);
            }
        }
        Ok(true)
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

/// A manifest file's text: a regular file, not a link, of at most
/// [`MAX_INPUT_BYTES`].
fn read_regular(path: &Path) -> std::result::Result<String, String> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_file() => {}
        Ok(_) => return Err("not a regular file".into()),
        Err(e) => return Err(e.to_string()),
    }
    read_text(path, MAX_INPUT_BYTES).map_err(|e| e.to_string())
}

/// The names the manifest in `dir` lists that a new set may obey, and a
/// line for each thing in it that it may not.
fn read_manifest(dir: &Path) -> (Vec<String>, Vec<String>) {
    let path = dir.join(MANIFEST);
    if std::fs::symlink_metadata(&path).is_err() {
        return (Vec::new(), Vec::new()); // a new folder
    }
    let not_one = |why: String| {
        let line = format!("{MANIFEST} is not a manifest ({why}): ignored, to be replaced");
        (Vec::new(), vec![line])
    };
    let text = match read_regular(&path) {
        Ok(t) => t,
        Err(why) => return not_one(why),
    };
    let manifest = match serde_json::from_str::<Manifest>(&text) {
        Ok(m) => m,
        Err(e) => return not_one(e.to_string()),
    };
    if manifest.files.len() > MAX_LISTED {
        return not_one(format!(
            "{} names, more than {MAX_LISTED}",
            manifest.files.len()
        ));
    }
    let (mut names, mut ignored) = (Vec::<String>::new(), Vec::new());
    for listed in manifest.files {
        let why = match check_name(&listed.name) {
            Err(reason) => Some(format!("not {reason}")),
            Ok(()) if names.contains(&listed.name) => Some("listed twice".to_string()),
            Ok(()) if parents(dir, &listed.name) == Parents::NotFolders => {
                Some("reached through a link or a file, not a folder of its own".to_string())
            }
            Ok(())
                if std::fs::symlink_metadata(dir.join(&listed.name)).is_ok_and(|m| m.is_dir()) =>
            {
                Some("a folder".to_string())
            }
            Ok(()) => None,
        };
        match why {
            None => names.push(listed.name),
            Some(why) => ignored.push(format!(
                "{MANIFEST} lists {:?}: {why}; ignored",
                listed.name
            )),
        }
    }
    (names, ignored)
}

/// `Ok` for a name a set may hold: a relative path of plain components
/// that stays inside the folder, without NUL, not the manifest or the lock.
fn check_name(name: &str) -> std::result::Result<(), &'static str> {
    let p = Path::new(name);
    let plain = !name.is_empty()
        && !p.is_absolute()
        && p.components().all(|c| matches!(c, Component::Normal(_)));
    if !plain || name.contains('\0') {
        return Err("a relative path inside the folder, without NUL");
    }
    if name == MANIFEST || name == LOCK_FILE {
        return Err("the manifest or the lock, which are the set's own");
    }
    Ok(())
}

/// Whether every folder on the way from `dir` to `name` (a checked name)
/// is a real folder: no link, no file.
fn parents_are_folders(dir: &Path, name: &str) -> bool {
    parents(dir, name) == Parents::Folders
}

#[derive(Debug, PartialEq, Eq)]
enum Parents {
    /// Every one a real folder.
    Folders,
    /// One does not exist.
    Missing,
    /// One is a link or a file.
    NotFolders,
}

fn parents(dir: &Path, name: &str) -> Parents {
    let parts: Vec<_> = Path::new(name).components().collect();
    let mut path = dir.to_path_buf();
    for part in &parts[..parts.len().saturating_sub(1)] {
        path.push(part);
        match std::fs::symlink_metadata(&path) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => return Parents::NotFolders,
            Err(_) => return Parents::Missing,
        }
    }
    Parents::Folders
}
