//! `ffi/install.sh` into a scratch prefix (with the libraries of this `cargo test` run),
//! then the C example built the way a user of the installed library would: with
//! pkg-config (if present) and the shared library.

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

    // Build the example against the installed library, dynamically.
    let flags: Vec<String> = if has_pkg_config() {
        let out = sh(Command::new("pkg-config")
            .args(["--cflags", "--libs", "lrb"])
            .env("PKG_CONFIG_PATH", lib.join("pkgconfig")));
        out.split_whitespace().map(str::to_string).collect()
    } else {
        vec![
            format!("-I{}", prefix.join("include").display()),
            format!("-L{}", lib.display()),
            "-llrb".to_string(),
        ]
    };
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
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .arg("-o")
        .arg(&exe));
    let out = sh(Command::new(&exe)
        .arg(root.join("ffi/examples/data/FF02a_NORTHR_LOS000.csv"))
        .arg(root.join("ffi/examples/data/lrb-700.toml"))
        .args(["2000", "1", "300"]));
    assert!(out.contains("peak displacement:"), "{out}");
    assert!(out.contains(&format!("liblrb {v}")), "{out}");
}
