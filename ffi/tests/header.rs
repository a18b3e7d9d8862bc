//! The committed header `include/lrb.h` must be exactly what the pinned cbindgen makes of
//! the current sources, and its version macros must match `Cargo.toml`.
//!
//! Refresh the header after an ABI change with
//! `UPDATE_HEADER=1 cargo test --release -p lead-rubber-ffi --test header`.

use std::path::{Path, PathBuf};

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn header_path() -> PathBuf {
    crate_dir().join("../include/lrb.h")
}

/// The header as cbindgen generates it now (in memory).
fn generate() -> String {
    let dir = crate_dir();
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("ffi/cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_src(dir.join("src/lib.rs"))
        .with_config(config)
        .generate()
        .expect("cbindgen failed to generate the header");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("cbindgen output is UTF-8")
}

/// First differing line (1-based) with both versions, if the texts differ.
fn first_difference(a: &str, b: &str) -> Option<(usize, String, String)> {
    let (mut la, mut lb) = (a.lines(), b.lines());
    let mut n = 0;
    loop {
        n += 1;
        match (la.next(), lb.next()) {
            (None, None) => {
                return (a != b).then(|| (n, "(end)".into(), "(trailing newline)".into()));
            }
            (x, y) if x == y => continue,
            (x, y) => {
                return Some((
                    n,
                    x.unwrap_or("(end of file)").to_string(),
                    y.unwrap_or("(end of file)").to_string(),
                ));
            }
        }
    }
}

#[test]
fn header_is_up_to_date() {
    let fresh = generate();
    let path = header_path();
    if std::env::var("UPDATE_HEADER").is_ok_and(|v| !v.is_empty() && v != "0") {
        // Atomic replace: the other tests of this file read the header concurrently.
        let tmp = path.with_extension("h.tmp");
        std::fs::write(&tmp, &fresh).expect("write include/lrb.h.tmp");
        std::fs::rename(&tmp, &path).expect("replace include/lrb.h");
        eprintln!("rewrote {}", path.display());
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "cannot read {}: {e}; generate it with UPDATE_HEADER=1 cargo test --release -p \
             lead-rubber-ffi --test header",
            path.display()
        )
    });
    if let Some((line, have, want)) = first_difference(&committed, &fresh) {
        panic!(
            "include/lrb.h differs from what cbindgen generates from ffi/src (first at line \
             {line}):\n  committed: {have}\n  generated: {want}\nDo not edit the header by \
             hand; regenerate it with UPDATE_HEADER=1 cargo test --release -p lead-rubber-ffi \
             --test header"
        );
    }
}

#[test]
fn header_is_plain_ascii() {
    // Portable to every C compiler (MSVC warns on non-ASCII source without /utf-8).
    let header = std::fs::read_to_string(header_path()).expect("include/lrb.h");
    if let Some((n, l)) = header.lines().enumerate().find(|(_, l)| !l.is_ascii()) {
        panic!("include/lrb.h line {}: non-ASCII text: {l}", n + 1);
    }
}

#[test]
fn drift_check_catches_any_edit() {
    let fresh = generate();
    assert_eq!(first_difference(&fresh, &fresh), None);
    // An edited declaration, an added line and a dropped trailing newline are all caught.
    let edited = fresh.replacen("lrb_integrate(", "lrb_integrate_v2(", 1);
    assert!(first_difference(&edited, &fresh).is_some());
    let added = format!("{fresh}#define EXTRA 1\n");
    assert!(first_difference(&added, &fresh).is_some());
    let trimmed = fresh.trim_end().to_string();
    assert!(first_difference(&trimmed, &fresh).is_some());
}

/// `#define NAME value` in the header.
fn define(header: &str, name: &str) -> String {
    header
        .lines()
        .find_map(|l| {
            let rest = l.strip_prefix("#define ")?;
            let (n, v) = rest.split_once(char::is_whitespace)?;
            (n == name).then(|| v.trim().to_string())
        })
        .unwrap_or_else(|| panic!("include/lrb.h has no #define {name}"))
}

fn workspace_version() -> String {
    let root = crate_dir().join("..");
    let own: toml::Table =
        toml::from_str(&std::fs::read_to_string(crate_dir().join("Cargo.toml")).unwrap()).unwrap();
    let pkg = own["package"].as_table().unwrap();
    match &pkg["version"] {
        toml::Value::String(v) => v.clone(),
        toml::Value::Table(t) if t.get("workspace").and_then(|w| w.as_bool()) == Some(true) => {
            let ws: toml::Table =
                toml::from_str(&std::fs::read_to_string(root.join("Cargo.toml")).unwrap()).unwrap();
            ws["workspace"]["package"]["version"]
                .as_str()
                .expect("workspace.package.version")
                .to_string()
        }
        other => panic!("unexpected package.version {other:?}"),
    }
}

#[test]
fn version_macros_match_cargo_toml() {
    let header = std::fs::read_to_string(header_path()).expect("include/lrb.h");
    let version = workspace_version();
    assert_eq!(version, env!("CARGO_PKG_VERSION"));
    let parts: Vec<&str> = version.split(['.', '-', '+']).take(3).collect();
    assert_eq!(define(&header, "LRB_VERSION_MAJOR"), parts[0]);
    assert_eq!(define(&header, "LRB_VERSION_MINOR"), parts[1]);
    assert_eq!(define(&header, "LRB_VERSION_PATCH"), parts[2]);
    assert_eq!(
        define(&header, "LRB_ABI_VERSION"),
        "((LRB_VERSION_MAJOR << 16) | LRB_VERSION_MINOR)"
    );
    // The runtime value agrees with the macro's arithmetic.
    let major: u32 = parts[0].parse().unwrap();
    let minor: u32 = parts[1].parse().unwrap();
    assert_eq!(lrb::lrb_abi_version(), (major << 16) | minor);
    assert_eq!(lrb::LRB_ABI_VERSION, (major << 16) | minor);
}

#[test]
fn header_mentions_every_exported_function() {
    // Every `#[unsafe(no_mangle)]` function of the sources is declared in the header.
    let header = std::fs::read_to_string(header_path()).expect("include/lrb.h");
    let src = crate_dir().join("src");
    let mut n = 0;
    for entry in std::fs::read_dir(&src).unwrap() {
        let path: &Path = &entry.unwrap().path();
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        while let Some(l) = lines.next() {
            if l.trim() == "#[unsafe(no_mangle)]" {
                let sig = lines.next().unwrap();
                let name = sig.split("fn ").nth(1).unwrap().split('(').next().unwrap();
                assert!(
                    header.contains(&format!(" {name}(")) || header.contains(&format!("*{name}(")),
                    "{name} is missing from include/lrb.h"
                );
                n += 1;
            }
        }
    }
    assert!(n > 40, "found only {n} exported functions");
}
