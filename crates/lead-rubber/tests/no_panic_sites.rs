//! No `expect`, `unwrap`, `panic!`, `unreachable!`, `todo!` or `unimplemented!` in the
//! non-test code of the core and the C ABI (`docs/reliability.md` §1): every
//! failure reachable from input is a typed error. The test modules (from the first
//! `#[cfg(test)]` of a file on) are not scanned; the deliberate panics of the test-only
//! `lrb_debug_panic`/`lrb_element_debug_panic` and a compile-time `panic!` in a `const`
//! are listed below. Indexing is not grep-checkable; the fuzzer covers it.

use std::path::{Path, PathBuf};

const ALLOWED: &[(&str, &str)] = &[
    (
        "ffi/src/lib.rs",
        "panic!(\"the package version contains a NUL byte\")",
    ),
    (
        "ffi/src/lib.rs",
        "panic!(\"deliberate panic (lrb_debug_panic, test only)\")",
    ),
    (
        "ffi/src/element.rs",
        "panic!(\"deliberate panic (lrb_element_debug_panic, test only)\")",
    ),
];

const PATTERNS: &[&str] = &[
    ".expect(",
    ".unwrap()",
    "panic!(",
    "unreachable!(",
    "todo!(",
    "unimplemented!(",
];

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let p = entry.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn non_test_code_has_no_panicking_calls() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files = Vec::new();
    for dir in ["crates/lead-rubber/src", "ffi/src"] {
        sources(&root.join(dir), &mut files);
    }
    assert!(files.len() > 20, "found only {} files", files.len());
    let mut found = Vec::new();
    for f in &files {
        let rel = f
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let text = std::fs::read_to_string(f).unwrap();
        for (n, line) in text.lines().enumerate() {
            if line.trim_start().starts_with("#[cfg(test)]") {
                break;
            }
            let code = line.split("//").next().unwrap_or("");
            let hit = PATTERNS.iter().any(|p| code.contains(p));
            let allowed = ALLOWED
                .iter()
                .any(|(file, s)| rel == *file && code.contains(s));
            if hit && !allowed {
                found.push(format!("{rel}:{}: {}", n + 1, line.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "panicking calls in non-test code:\n{}",
        found.join("\n")
    );
}
