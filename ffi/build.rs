//! Gives the shared library an exact-version SONAME (`liblrb.so.MAJOR.MINOR`): before 1.0
//! every minor release may change the ABI, so the loader must not mix them. Nothing else is
//! built here (the C test programs live in the separate `tests/` crate, so a stale header
//! can never break this crate's build).

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if os == "linux" {
        let major = std::env::var("CARGO_PKG_VERSION_MAJOR").unwrap();
        let minor = std::env::var("CARGO_PKG_VERSION_MINOR").unwrap();
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,liblrb.so.{major}.{minor}");
    }
}
