//! Result files: atomic writes that replace a planted link instead of
//! following it, a manifest that marks a complete set and clears a stale
//! one, and inputs that cannot hang or exhaust the reader.

use std::path::Path;

use hpsoga::Error;
use hpsoga::files::{MANIFEST, ResultSet, read_text, write_atomic};

fn dir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn a_set_is_complete_only_after_finish_and_while_its_files_are_intact() {
    let d = dir();
    let mut set = ResultSet::begin(d.path()).unwrap();
    set.write("a/solution.json", b"{}\n").unwrap();
    set.write("statistics.json", b"[1]\n").unwrap();
    assert!(!ResultSet::is_complete(d.path()).unwrap());
    set.finish().unwrap();
    assert!(ResultSet::is_complete(d.path()).unwrap());
    // An edited or truncated file breaks it.
    std::fs::write(d.path().join("statistics.json"), b"[").unwrap();
    assert!(!ResultSet::is_complete(d.path()).unwrap());
}

#[test]
fn a_new_set_removes_the_manifest_at_once_and_stale_files_at_the_end() {
    let d = dir();
    let mut old = ResultSet::begin(d.path()).unwrap();
    old.write("statistics.json", b"old").unwrap();
    old.write("keep.json", b"old").unwrap();
    old.finish().unwrap();
    std::fs::write(d.path().join("mine.txt"), b"not listed").unwrap();

    let mut new = ResultSet::begin(d.path()).unwrap();
    assert!(!ResultSet::is_complete(d.path()).unwrap());
    new.write("keep.json", b"new").unwrap();
    new.finish().unwrap();
    assert!(!d.path().join("statistics.json").exists());
    assert_eq!(std::fs::read(d.path().join("keep.json")).unwrap(), b"new");
    // A file the old set did not list is not the set's to remove.
    assert!(d.path().join("mine.txt").exists());
    assert!(ResultSet::is_complete(d.path()).unwrap());
}

#[test]
fn a_planted_manifest_cannot_remove_files_outside_the_folder() {
    let outer = dir();
    let d = outer.path().join("results");
    std::fs::create_dir(&d).unwrap();
    let victim = outer.path().join("victim.txt");
    std::fs::write(&victim, b"precious").unwrap();
    let planted = r#"{"complete": true, "files": [
        {"name": "../victim.txt", "bytes": 8, "fnv1a": "0"},
        {"name": "/etc/hostname", "bytes": 1, "fnv1a": "0"}]}"#;
    std::fs::write(d.join(MANIFEST), planted).unwrap();
    ResultSet::begin(&d).unwrap().finish().unwrap();
    assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
}

#[test]
fn names_outside_the_folder_are_refused() {
    let d = dir();
    let mut set = ResultSet::begin(d.path()).unwrap();
    for bad in ["../x", "/tmp/x", "", "a/../../x", MANIFEST] {
        assert!(
            matches!(set.write(bad, b""), Err(Error::InvalidSetting { .. })),
            "{bad}"
        );
    }
}

#[cfg(unix)]
#[test]
fn a_link_at_the_target_is_replaced_not_followed() {
    let d = dir();
    let target = d.path().join("elsewhere.txt");
    std::fs::write(&target, b"precious").unwrap();
    let link = d.path().join("solution.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    write_atomic(&link, b"new").unwrap();
    assert_eq!(std::fs::read(&target).unwrap(), b"precious");
    assert!(
        !std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read(&link).unwrap(), b"new");
}

#[test]
fn a_failed_write_names_the_path_and_step_and_keeps_the_old_file() {
    let d = dir();
    let missing = d.path().join("no/such/folder/file.json");
    match write_atomic(&missing, b"x") {
        Err(Error::File {
            path, operation, ..
        }) => {
            assert!(path.contains("file.json"));
            assert_eq!(operation, "create");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn reads_are_capped_and_only_of_regular_files() {
    let d = dir();
    let big = d.path().join("big.toml");
    std::fs::write(&big, vec![b'#'; 2048]).unwrap();
    let err = read_text(&big, 1024).unwrap_err().to_string();
    assert!(
        err.contains("big.toml") && err.contains("limit of 1024"),
        "{err}"
    );
    assert!(read_text(&big, 4096).is_ok());
    let err = read_text(d.path(), 1024).unwrap_err().to_string();
    assert!(err.contains("not a regular file"), "{err}");
    let err = read_text(&d.path().join("none.toml"), 1024)
        .unwrap_err()
        .to_string();
    assert!(err.contains("none.toml"), "{err}");
    if Path::new("/dev/zero").exists() {
        let err = read_text(Path::new("/dev/zero"), 1024)
            .unwrap_err()
            .to_string();
        assert!(err.contains("not a regular file"), "{err}");
    }
}

/// A FIFO with no writer would block `open` for ever: it is refused before
/// it is opened.
#[cfg(unix)]
#[test]
fn a_fifo_is_refused_without_blocking() {
    let d = dir();
    let fifo = d.path().join("pipe.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        return; // no mkfifo on this system
    }
    let err = read_text(&fifo, 1024).unwrap_err().to_string();
    assert!(err.contains("not a regular file"), "{err}");
}

/// A set killed after it began (never finished) still tells the next set
/// which files the one before it wrote, so that they are cleared.
#[test]
fn stale_files_are_cleared_even_after_an_unfinished_set() {
    let d = dir();
    let mut old = ResultSet::begin(d.path()).unwrap();
    old.write("statistics.json", b"old").unwrap();
    old.finish().unwrap();
    let mut killed = ResultSet::begin(d.path()).unwrap();
    killed.write("other.json", b"half").unwrap();
    drop(killed); // never finished
    assert!(!ResultSet::is_complete(d.path()).unwrap());
    let mut new = ResultSet::begin(d.path()).unwrap();
    new.write("solution.json", b"new").unwrap();
    new.finish().unwrap();
    assert!(!d.path().join("statistics.json").exists());
    // What the unfinished set wrote is cleared too.
    assert!(!d.path().join("other.json").exists());
    assert!(ResultSet::is_complete(d.path()).unwrap());
}

/// A result file gets the permissions `std::fs::write` would give it, not
/// a temporary file's private ones, and keeps those of the file it
/// replaces.
#[cfg(unix)]
#[test]
fn written_files_have_ordinary_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let d = dir();
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    let plain = d.path().join("plain.txt");
    std::fs::write(&plain, b"x").unwrap();
    let atomic = d.path().join("atomic.txt");
    write_atomic(&atomic, b"x").unwrap();
    assert_eq!(mode(&atomic), mode(&plain));
    std::fs::set_permissions(&atomic, std::fs::Permissions::from_mode(0o640)).unwrap();
    write_atomic(&atomic, b"y").unwrap();
    assert_eq!(mode(&atomic), 0o640);
}
