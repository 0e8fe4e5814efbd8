//! The archive policy on crafted archives: each refusal names the entry or the limit, and
//! a refused archive leaves nothing unpacked outside the folder it was unpacked into.

use std::io::Write;
use std::path::Path;
use std::time::Instant;

use untrusted_input::craft::{RawEntry, raw_zip};
use untrusted_input::{Archive, EntryKind, Error, Limit, Limits};

fn write(dir: &Path, name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn refused(dir: &Path, entries: &[RawEntry]) -> String {
    let zip = write(dir, "hostile.zip", &raw_zip(entries));
    Archive::open(&zip, &Limits::default())
        .unwrap_err()
        .to_string()
}

/// Every file under `dir`, relative.
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if e.file_type().unwrap().is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().display().to_string());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn a_plain_archive_unpacks_whole() {
    let dir = tempfile::tempdir().unwrap();
    let zip = write(
        dir.path(),
        "ok.zip",
        &raw_zip(&[
            RawEntry::file("modelDescription.xml", b"<fmiModelDescription/>"),
            RawEntry {
                unix_mode: 0o040755,
                ..RawEntry::file("resources/", b"")
            },
            RawEntry::file("resources/a/b.txt", b"b"),
        ]),
    );
    let mut archive = Archive::open(&zip, &Limits::default()).unwrap();
    let kinds: Vec<(String, EntryKind)> =
        archive.entries().map(|(n, k)| (n.to_owned(), k)).collect();
    assert_eq!(
        kinds,
        [
            ("modelDescription.xml".to_owned(), EntryKind::File),
            ("resources".to_owned(), EntryKind::Folder),
            ("resources/a/b.txt".to_owned(), EntryKind::File)
        ]
    );
    assert_eq!(archive.read(2).unwrap(), b"b");
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    archive.extract(&out).unwrap();
    assert_eq!(files(&out), ["modelDescription.xml", "resources/a/b.txt"]);
    assert_eq!(
        std::fs::read_to_string(out.join("modelDescription.xml")).unwrap(),
        "<fmiModelDescription/>"
    );
}

#[test]
fn symbolic_links_and_special_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let err = refused(
        dir.path(),
        &[RawEntry::symlink(
            "binaries/linux64/x.so",
            "/usr/lib/libc.so.6",
        )],
    );
    assert!(
        err.contains("entry \"binaries/linux64/x.so\" refused: it is a symbolic link"),
        "{err}"
    );
    let err = refused(dir.path(), &[RawEntry::fifo("modelDescription.xml")]);
    assert!(err.contains("it is a special file (mode 10000)"), "{err}");
    // A 16 TB declared link is refused for what it is, before any allocation.
    let err = refused(
        dir.path(),
        &[RawEntry::symlink("modelDescription.xml", "/etc/passwd").declaring(16 << 40)],
    );
    assert!(err.contains("it is a symbolic link"), "{err}");
}

#[test]
fn names_that_leave_the_folder_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (name, why) in [
        ("../escape.txt", "\"..\" part"),
        ("/tmp/escape.txt", "absolute path"),
        ("resources\\..\\..\\escape.txt", "backslash"),
        ("a\0b", "NUL"),
    ] {
        let err = refused(dir.path(), &[RawEntry::file(name, b"x")]);
        assert!(
            err.contains("refused") && err.contains(why),
            "{name:?}: {err}"
        );
    }
    assert!(!dir.path().parent().unwrap().join("escape.txt").exists());
}

#[test]
fn duplicate_and_conflicting_entries_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let err = refused(
        dir.path(),
        &[
            RawEntry::file("modelDescription.xml", b"first"),
            RawEntry::file("modelDescription.xml", b"second"),
        ],
    );
    assert!(
        err.contains("\"modelDescription.xml\" refused: the archive holds it twice"),
        "{err}"
    );
    let err = refused(
        dir.path(),
        &[RawEntry::file("a", b""), RawEntry::file("a/b", b"")],
    );
    assert!(
        err.contains("it is a file, but \"a/b\" is inside it"),
        "{err}"
    );
}

#[test]
fn declared_sizes_and_entry_counts_are_bounded_before_unpacking() {
    let dir = tempfile::tempdir().unwrap();
    let err = refused(
        dir.path(),
        &[RawEntry::file("big.bin", b"small really").declaring(16 << 40)],
    );
    assert!(
        err.contains("its entries declare 17592186044416 bytes unpacked, past the max-unpacked-size limit of 1 GiB (raise it with --max-unpacked-size)"),
        "{err}"
    );
    let many: Vec<RawEntry> = (0..11)
        .map(|i| RawEntry::file(&format!("f{i}"), b""))
        .collect();
    let zip = write(dir.path(), "many.zip", &raw_zip(&many));
    let limits = Limits {
        max_entries: 10,
        ..Limits::default()
    };
    let err = Archive::open(&zip, &limits).unwrap_err();
    assert!(
        matches!(
            err,
            Error::Limit {
                limit: Limit::Entries,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("holds 11 entries"), "{err}");
}

/// A deflated entry of `mib` MiB of zeros (about 1000:1).
fn bomb(path: &Path, mib: usize) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("resources/zeros.bin", options).unwrap();
    let block = vec![0u8; 1 << 20];
    for _ in 0..mib {
        zip.write_all(&block).unwrap();
    }
    zip.finish().unwrap();
}

#[test]
fn a_zip_bomb_stops_at_the_ratio_limit_after_a_few_mib() {
    let dir = tempfile::tempdir().unwrap();
    let zip = dir.path().join("bomb.zip");
    bomb(&zip, 256);
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let start = Instant::now();
    let err = Archive::open(&zip, &Limits::default())
        .unwrap()
        .extract(&out)
        .unwrap_err();
    let took = start.elapsed();
    assert!(
        matches!(
            err,
            Error::Limit {
                limit: Limit::Ratio,
                ..
            }
        ),
        "{err}"
    );
    assert!(
        err.to_string()
            .contains("past the max-ratio limit of 200:1"),
        "{err}"
    );
    // Stopped long before the 256 MiB: the ratio is held against the compressed bytes
    // consumed so far (read ahead by the inflater), so a few MiB at most are written.
    let written = std::fs::metadata(out.join("resources/zeros.bin"))
        .unwrap()
        .len();
    assert!(
        written > Limits::RATIO_FLOOR && written < 4 << 20,
        "{written}"
    );
    assert!(took.as_secs_f64() < 2.0, "{took:?}");
}

#[test]
fn the_unpacked_size_is_capped_whatever_the_entries_declare() {
    let dir = tempfile::tempdir().unwrap();
    let zip = dir.path().join("bomb.zip");
    bomb(&zip, 3);
    let limits = Limits {
        max_unpacked_size: 2 << 20,
        max_ratio: u64::MAX,
        ..Limits::default()
    };
    // The writer declared the true 3 MiB: refused on opening.
    let err = Archive::open(&zip, &limits).unwrap_err().to_string();
    assert!(err.contains("declare 3145728 bytes"), "{err}");
    // An entry that declares less than it holds is cut off while streaming.
    let lying = write(
        dir.path(),
        "lying.zip",
        &raw_zip(&[RawEntry::file("a.bin", &vec![7u8; 3 << 20]).declaring(10)]),
    );
    let mut archive = Archive::open(&lying, &limits).unwrap();
    let err = archive.read(0).unwrap_err().to_string();
    assert!(
        err.contains("unpacks to more than 2097152 bytes (at entry \"a.bin\")")
            && err.contains("max-unpacked-size limit of 2 MiB"),
        "{err}"
    );
}

#[test]
fn a_fifo_or_folder_is_not_opened_as_an_archive() {
    let dir = tempfile::tempdir().unwrap();
    let err = Archive::open(dir.path(), &Limits::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("is a folder, not a regular file"), "{err}");
}
