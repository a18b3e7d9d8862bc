//! `ffi/install.sh` into a scratch prefix (with the libraries of this `cargo test` run),
//! then the C example built the way a user of the installed library would: with the
//! pkg-config line of `docs/ffi.md` and nothing else (the run path comes from `lrb.pc`),
//! and run with an empty environment (no `LD_LIBRARY_PATH`).

use std::path::Path;
use std::process::Command;

use lead_rubber_ffi_tests::*;

fn sh(cmd: &mut Command) -> String {
    let out = cmd.output().expect("spawn");
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn has_pkg_config() -> bool {
    Command::new("pkg-config")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

#[cfg(target_os = "linux")]
#[test]
fn install_script_gives_header_libraries_and_pkg_config() {
    let dir = scratch_dir(env!("CARGO_TARGET_TMPDIR"), "install");
    let prefix = dir.join("prefix");
    let root = repo_root();
    sh(Command::new("sh")
        .arg(root.join("ffi/install.sh"))
        .arg("--no-build")
        .arg("--lib-dir")
        .arg(artifact_dir())
        .arg(&prefix));

    let v = env!("CARGO_PKG_VERSION");
    let mut parts = v.split('.');
    let (major, minor) = (parts.next().unwrap(), parts.next().unwrap());
    let lib = prefix.join("lib");
    for f in [
        "include/lrb.h".to_string(),
        "include/lrb.hpp".to_string(),
        "lib/liblrb.a".to_string(),
        format!("lib/liblrb.so.{v}"),
        "lib/pkgconfig/lrb.pc".to_string(),
    ] {
        assert!(prefix.join(&f).is_file(), "{f} not installed");
    }
    let link = |name: &str| std::fs::read_link(lib.join(name)).unwrap();
    assert_eq!(
        link(&format!("liblrb.so.{major}.{minor}")),
        Path::new(&format!("liblrb.so.{v}"))
    );
    assert_eq!(
        link("liblrb.so"),
        Path::new(&format!("liblrb.so.{major}.{minor}"))
    );
    assert_eq!(
        std::fs::read(prefix.join("include/lrb.h")).unwrap(),
        std::fs::read(root.join("include/lrb.h")).unwrap()
    );
    let pc = std::fs::read_to_string(lib.join("pkgconfig/lrb.pc")).unwrap();
    assert!(pc.contains(&format!("Version: {v}")), "{pc}");

    for f in [format!("lib/liblrb.so.{v}"), "lib/liblrb.a".to_string()] {
        let sections = sh(Command::new("readelf").arg("-SW").arg(prefix.join(&f)));
        assert!(
            !sections.contains(".debug_"),
            "{f} is installed with debug sections:\n{sections}"
        );
    }

    // Build the example against the installed library, dynamically, with exactly the
    // flags `pkg-config --cflags --libs lrb` gives (docs/ffi.md §Installing).
    let flags: Vec<String> = if has_pkg_config() {
        let out = sh(Command::new("pkg-config")
            .args(["--cflags", "--libs", "lrb"])
            .env("PKG_CONFIG_PATH", lib.join("pkgconfig")));
        out.split_whitespace().map(str::to_string).collect()
    } else {
        // The same flags read from lrb.pc by hand.
        let field = |k: &str| {
            pc.lines()
                .find_map(|l| l.strip_prefix(k))
                .unwrap_or_else(|| panic!("no {k} in lrb.pc:\n{pc}"))
                .replace("${libdir}", &lib.display().to_string())
                .replace(
                    "${includedir}",
                    &prefix.join("include").display().to_string(),
                )
        };
        format!("{} {}", field("Cflags:"), field("Libs:"))
            .split_whitespace()
            .map(str::to_string)
            .collect()
    };
    assert!(
        flags.contains(&format!("-Wl,-rpath,{}", lib.display())),
        "lrb.pc gives no run path: {flags:?}"
    );
    let exe = dir.join("sdof");
    sh(Command::new(c_compiler())
        .args([
            "-std=c99",
            "-pedantic",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
        ])
        .arg(root.join("ffi/examples/sdof.c"))
        .args(&flags)
        .arg("-lm")
        .arg("-o")
        .arg(&exe));
    let out = sh(Command::new(&exe)
        .env_clear()
        .arg(root.join("ffi/examples/data/FF02a_NORTHR_LOS000.csv"))
        .arg(root.join("ffi/examples/data/lrb-700.toml"))
        .args(["2000", "1", "300"]));
    assert!(out.contains("peak displacement:"), "{out}");
    assert!(out.contains(&format!("liblrb {v}")), "{out}");
}
