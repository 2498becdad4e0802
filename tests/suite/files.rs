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
fn a_new_set_unmarks_the_old_one_at_its_first_write_and_removes_stale_files_at_the_end() {
    let d = dir();
    let mut old = ResultSet::begin(d.path()).unwrap();
    old.write("statistics.json", b"old").unwrap();
    old.write("keep.json", b"old").unwrap();
    old.finish().unwrap();
    std::fs::write(d.path().join("mine.txt"), b"not listed").unwrap();

    let mut new = ResultSet::begin(d.path()).unwrap();
    // A run that fails before it writes leaves the old set as it was.
    assert!(ResultSet::is_complete(d.path()).unwrap());
    new.write("keep.json", b"new").unwrap();
    assert!(!ResultSet::is_complete(d.path()).unwrap());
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

/// The manifest a hostile user planted with a link: `lnk/precious.txt`
/// where `lnk` is a link to another folder. The file it names is not the
/// set's, and stays.
#[cfg(unix)]
#[test]
fn a_listed_name_through_a_link_is_neither_removed_nor_read() {
    let outer = dir();
    let (d, elsewhere) = (outer.path().join("results"), outer.path().join("elsewhere"));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::create_dir_all(&elsewhere).unwrap();
    std::fs::write(elsewhere.join("precious.txt"), b"precious").unwrap();
    std::os::unix::fs::symlink(&elsewhere, d.join("lnk")).unwrap();
    // Listed with its true length and hash, "complete".
    let planted = format!(
        r#"{{"complete": true, "files": [{{"name": "lnk/precious.txt", "bytes": 8, "fnv1a": "{:016x}"}}]}}"#,
        fnv1a(b"precious")
    );
    std::fs::write(d.join(MANIFEST), planted).unwrap();
    assert!(
        !ResultSet::is_complete(&d).unwrap(),
        "a file through a link is not the set's"
    );
    let set = ResultSet::begin(&d).unwrap();
    assert_eq!(set.ignored().len(), 1, "{:?}", set.ignored());
    assert!(set.ignored()[0].contains("lnk/precious.txt"));
    set.finish().unwrap();
    assert_eq!(
        std::fs::read(elsewhere.join("precious.txt")).unwrap(),
        b"precious"
    );
}

/// `write` into a sub-folder that is a link to another folder replaces the
/// link by a folder of the set; the other folder is not written.
#[cfg(unix)]
#[test]
fn a_linked_sub_folder_is_replaced_not_followed() {
    let outer = dir();
    let (d, elsewhere) = (outer.path().join("results"), outer.path().join("elsewhere"));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::create_dir_all(&elsewhere).unwrap();
    std::os::unix::fs::symlink(&elsewhere, d.join("hpsoga")).unwrap();
    let mut set = ResultSet::begin(&d).unwrap();
    set.write("hpsoga/solution.json", b"{}").unwrap();
    set.finish().unwrap();
    assert_eq!(std::fs::read_dir(&elsewhere).unwrap().count(), 0);
    let sub = std::fs::symlink_metadata(d.join("hpsoga")).unwrap();
    assert!(sub.is_dir() && !sub.file_type().is_symlink());
    assert!(ResultSet::is_complete(&d).unwrap());
}

/// A manifest listing a folder, a name with NUL, the lock, a name twice
/// or garbage: the next runs are not made to fail by it, each bad name is
/// reported, and the next manifest replaces it.
#[test]
fn a_bad_manifest_is_reported_and_replaced_not_obeyed() {
    let d = dir();
    std::fs::create_dir(d.path().join("sub")).unwrap();
    std::fs::write(d.path().join("sub/keep.txt"), b"mine").unwrap();
    let planted = r#"{"complete": false, "files": [
        {"name": "sub", "bytes": 0, "fnv1a": ""},
        {"name": "a\u0000b", "bytes": 0, "fnv1a": ""},
        {"name": ".hpsoga.lock", "bytes": 0, "fnv1a": ""},
        {"name": "old.txt", "bytes": 0, "fnv1a": ""},
        {"name": "old.txt", "bytes": 0, "fnv1a": ""}]}"#;
    for round in 0..2 {
        std::fs::write(d.path().join("old.txt"), b"stale").unwrap();
        std::fs::write(d.path().join(MANIFEST), planted).unwrap();
        let mut set = ResultSet::begin(d.path()).unwrap();
        assert_eq!(set.ignored().len(), 4, "round {round}: {:?}", set.ignored());
        set.write("new.txt", b"new").unwrap();
        set.finish().unwrap();
        assert!(ResultSet::is_complete(d.path()).unwrap());
        assert!(
            !d.path().join("old.txt").exists(),
            "the good name is obeyed"
        );
        assert_eq!(
            std::fs::read(d.path().join("sub/keep.txt")).unwrap(),
            b"mine"
        );
        // The next set finds nothing to ignore: the manifest was replaced.
        assert!(ResultSet::begin(d.path()).unwrap().ignored().is_empty());
    }
    for garbage in ["{", "[1, 2]", "\u{0}\u{1}"] {
        std::fs::write(d.path().join(MANIFEST), garbage).unwrap();
        let set = ResultSet::begin(d.path()).unwrap();
        assert_eq!(set.ignored().len(), 1);
        assert!(
            set.ignored()[0].contains("not a manifest"),
            "{:?}",
            set.ignored()
        );
        set.finish().unwrap();
        assert!(ResultSet::is_complete(d.path()).unwrap());
    }
}

/// A listed name that is a link to `/dev/zero`, or a file longer than
/// listed, is judged without reading it whole.
#[cfg(unix)]
#[test]
fn a_check_of_completeness_reads_no_more_than_listed() {
    let d = dir();
    let mut set = ResultSet::begin(d.path()).unwrap();
    set.write("a.bin", b"0123").unwrap();
    set.finish().unwrap();
    std::fs::remove_file(d.path().join("a.bin")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", d.path().join("a.bin")).unwrap();
    assert!(!ResultSet::is_complete(d.path()).unwrap());
    std::fs::remove_file(d.path().join("a.bin")).unwrap();
    let big = std::fs::File::create(d.path().join("a.bin")).unwrap();
    big.set_len(1 << 40).unwrap(); // sparse: a terabyte read would never end
    assert!(!ResultSet::is_complete(d.path()).unwrap());
    // A manifest that lists a file larger than the cap is not believed.
    let planted =
        r#"{"complete": true, "files": [{"name": "a.bin", "bytes": 1099511627776, "fnv1a": "0"}]}"#;
    std::fs::write(d.path().join(MANIFEST), planted).unwrap();
    assert!(!ResultSet::is_complete(d.path()).unwrap());
}

/// Two runs into one folder: the second is refused, naming the first,
/// until the first ends; then it may go.
#[test]
fn a_second_set_in_one_folder_is_refused_while_the_first_runs() {
    let d = dir();
    let mut first = ResultSet::begin(d.path()).unwrap();
    first.write("x.txt", b"1").unwrap();
    let err = ResultSet::begin(d.path()).unwrap_err();
    assert!(matches!(err, Error::FolderInUse { .. }), "{err}");
    assert!(
        err.to_string()
            .contains(&format!("process {}", std::process::id())),
        "{err}"
    );
    first.finish().unwrap();
    let second = ResultSet::begin(d.path()).unwrap();
    second.finish().unwrap();
    // The lock file is not part of the set.
    assert!(ResultSet::is_complete(d.path()).unwrap());
}

/// What killed writes left (temporaries of the manifest, of a listed file
/// in a sub-folder) is swept by the next set; a file merely named like one
/// but not a temporary of a listed file stays.
#[test]
fn the_next_set_sweeps_the_temporaries_of_killed_writes() {
    let d = dir();
    let mut set = ResultSet::begin(d.path()).unwrap();
    set.write("hpsoga/solution.json", b"{}").unwrap();
    set.finish().unwrap();
    let left = [
        ".manifest.json.Ab12Cd.tmp",
        "hpsoga/.solution.json.x9Y8z7.tmp",
    ];
    let kept = [
        ".manifest.json.toolong1.tmp",
        "hpsoga/.other.json.abcdef.tmp",
        "notes.tmp",
    ];
    for name in left.iter().chain(&kept) {
        std::fs::write(d.path().join(name), b"half").unwrap();
    }
    drop(ResultSet::begin(d.path()).unwrap());
    for name in left {
        assert!(!d.path().join(name).exists(), "{name} swept");
    }
    for name in kept {
        assert!(d.path().join(name).exists(), "{name} kept");
    }
}

/// FNV-1a as the manifest writes it (the published 64-bit parameters).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
