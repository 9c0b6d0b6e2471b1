//! Every file is read through `load::read_text`: its size checked before anything is read, no
//! more than its kind's bound plus one byte ever read (a pipe has no size), devices and
//! folders refused. Here for each kind of file a scenario names, and for the function itself
//! (the CLI's tests run the same through each command).

use std::io::Write;
use std::path::{Path, PathBuf};

use spacearm_scenario::load::{ReadLimit, load_case, parse_toml, read_at_most, read_text};

const ALL: [ReadLimit; 4] = [
    ReadLimit::TOML,
    ReadLimit::URDF,
    ReadLimit::FUZZY_SYSTEM,
    ReadLimit::TABLE,
];

/// A sparse file of `bytes` (no block written: creating it is instant, reading it is not).
fn sparse(dir: &Path, name: &str, bytes: u64) -> PathBuf {
    let path = dir.join(name);
    std::fs::File::create(&path)
        .unwrap()
        .set_len(bytes)
        .unwrap();
    path
}

fn err(r: anyhow::Result<impl std::fmt::Debug>) -> String {
    let e = format!("{:#}", r.expect_err("should be refused"));
    assert!(!e.contains('\n'), "{e}");
    e
}

#[test]
fn a_file_larger_than_its_kind_allows_is_refused_by_its_size() {
    let dir = tempfile::tempdir().unwrap();
    let big = sparse(dir.path(), "big", 1 << 30);
    for limit in ALL {
        let e = err(read_text(&big, limit));
        let says = format!(
            "1073741824 bytes, more than the {} accepted for {}",
            limit.max_bytes, limit.what
        );
        assert!(e.contains(&says) && e.contains("big"), "{e}");
    }
}

#[test]
fn exactly_the_bound_is_read_and_one_byte_more_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let small = ReadLimit {
        max_bytes: 10,
        what: "a test file",
    };
    let path = dir.path().join("ten");
    std::fs::write(&path, "0123456789").unwrap();
    assert_eq!(read_text(&path, small).unwrap(), "0123456789");
    std::fs::write(&path, "0123456789A").unwrap();
    let e = err(read_text(&path, small));
    assert!(e.contains("11 bytes, more than the 10 accepted"), "{e}");
}

#[test]
fn devices_and_folders_are_refused_before_they_are_read() {
    let dir = tempfile::tempdir().unwrap();
    for limit in ALL {
        let e = err(read_text(Path::new("/dev/zero"), limit));
        assert!(e.contains("/dev/zero: not a regular file or a pipe"), "{e}");
        let e = err(read_text(dir.path(), limit));
        assert!(e.contains("a directory, expected a file"), "{e}");
        let e = err(read_text(&dir.path().join("absent"), limit));
        assert!(e.contains("cannot read") && e.contains("absent"), "{e}");
    }
}

/// Standard input or a pipe, endless: read up to the bound and one byte more, then refused.
#[test]
fn an_endless_source_is_read_only_to_its_bound() {
    let limit = ReadLimit {
        max_bytes: 1 << 20,
        what: "a test stream",
    };
    let e = err(read_at_most(std::io::repeat(b'a'), "<endless>", limit));
    assert!(
        e.contains("<endless>: more than the 1048576 bytes accepted for a test stream"),
        "{e}"
    );
    assert_eq!(
        read_at_most(&b"t, x\n"[..], "<short>", limit).unwrap(),
        "t, x\n"
    );
}

/// A named pipe fed without end (as `mkfifo f; cat /dev/zero > f`): refused after the bound,
/// for every kind; one fed a short text is read.
#[cfg(unix)]
#[test]
fn a_fifo_is_bounded_as_any_pipe() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let feed = |endless: bool| {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut w = std::fs::OpenOptions::new().write(true).open(&fifo).unwrap();
            if !endless {
                w.write_all(b"hello").unwrap();
                return;
            }
            let block = vec![0u8; 1 << 16];
            // Ends when the reader closes its end (a broken pipe).
            while w.write_all(&block).is_ok() {}
        })
    };
    for limit in [ReadLimit::TOML, ReadLimit::URDF] {
        let writer = feed(true);
        let e = err(read_text(&fifo, limit));
        assert!(e.contains("more than the") && e.contains(limit.what), "{e}");
        writer.join().unwrap();
    }
    let writer = feed(false);
    assert_eq!(read_text(&fifo, ReadLimit::TOML).unwrap(), "hello");
    writer.join().unwrap();
}

#[test]
fn text_that_is_not_utf8_is_refused_where_it_stops_being_text() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("latin1.toml");
    std::fs::write(&path, b"name = \"x\"\n# caf\xe9\n").unwrap();
    let e = err(read_text(&path, ReadLimit::TOML));
    assert!(e.ends_with("latin1.toml:2:6: not UTF-8 text"), "{e}");
}

/// A scenario given as text (as the Python package does) is bounded as a file is, before the
/// TOML parser sees it.
#[test]
fn scenario_text_over_the_bound_is_refused_before_parsing() {
    let text = format!("name = \"x\"\n#{}\n", " ".repeat(ReadLimit::TOML.max_bytes));
    let e = err(parse_toml::<toml::Table>(Path::new("big.toml"), &text));
    assert!(
        e.starts_with("big.toml: 4194317 bytes, more than the 4194304"),
        "{e}"
    );
}

/// Each file a scenario names, 1 GiB (sparse) or `/dev/zero`: refused naming the key that
/// names it, the file and the bound.
#[test]
fn every_file_a_scenario_names_is_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let big = sparse(dir.path(), "big.dat", 1 << 30);
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../spatial/models/paper_arm.urdf");
    let pid = "[controller]\nkind = \"pid\"\n";
    let cases = [
        (
            "plant.model",
            ReadLimit::URDF,
            format!("[plant]\nmodel = \"FILE\"\nbase = \"fixed\"\n{pid}"),
        ),
        (
            "controller.fuzzy.fis",
            ReadLimit::FUZZY_SYSTEM,
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\nfis = \"FILE\"\n".to_string(),
        ),
        (
            "trajectory.file",
            ReadLimit::TABLE,
            format!("[plant]\nbase = \"fixed\"\n[trajectory]\nkind = \"csv\"\nfile = \"FILE\"\n{pid}"),
        ),
        (
            "trajectory.file",
            ReadLimit::TABLE,
            format!(
                "[plant]\nmodel = \"{}\"\nbase = \"fixed\"\n[trajectory]\nkind = \"joint-csv\"\nfile = \"FILE\"\n{pid}",
                urdf.display()
            ),
        ),
    ];
    let scenario = dir.path().join("s.toml");
    for (key, limit, template) in cases {
        let too_big = format!(
            "more than the {} accepted for {}",
            limit.max_bytes, limit.what
        );
        for (file, says) in [
            (big.display().to_string(), too_big.as_str()),
            ("/dev/zero".to_string(), "not a regular file or a pipe"),
        ] {
            std::fs::write(&scenario, template.replace("FILE", &file)).unwrap();
            let e = err(load_case(&scenario));
            assert!(
                e.contains(&format!("key {key}")) && e.contains(&file) && e.contains(says),
                "{key} {file}: {e}"
            );
        }
    }
    let e = err(load_case(&big));
    assert!(
        e.contains("more than the 4194304 accepted for a TOML file"),
        "{e}"
    );
}
