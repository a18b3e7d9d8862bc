//! Compiles the C99 and C++17 test programs and the reliability reproducers
//! (`c/repro/`) against the committed header `include/lrb.h`, warnings as errors. Their
//! `lrb_*` references are resolved by the ffi rlib that this crate links, so no library
//! path is needed here.

const INCLUDE: &str = "../include";

/// A build of `files` in language standard `std`, pedantic, every warning an error.
fn strict(files: &[String], std: &str, cpp: bool, lib: &str) {
    let mut build = cc::Build::new();
    for f in files {
        println!("cargo:rerun-if-changed={f}");
        build.file(f);
    }
    build
        .cpp(cpp)
        .include(INCLUDE)
        .std(std)
        .flag("-pedantic")
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true)
        .compile(lib);
}

fn main() {
    println!("cargo:rerun-if-changed=../include/lrb.h");
    strict(&["c/capi_test.c".into()], "c99", false, "lrb_capi_test_c");
    strict(
        &["cpp/capi_test.cpp".into()],
        "c++17",
        true,
        "lrb_capi_test_cpp",
    );
    // The C++ header include/lrb.hpp, as C++17 and as C++20 (std::span overloads).
    println!("cargo:rerun-if-changed=../include/lrb.hpp");
    println!("cargo:rerun-if-changed=cpp/hpp_test.cpp");
    strict(
        &["cpp/hpp_test.cpp".into()],
        "c++17",
        true,
        "lrb_hpp_test_17",
    );
    strict(
        &["cpp/hpp_test20.cpp".into()],
        "c++20",
        true,
        "lrb_hpp_test_20",
    );
    // The reliability reproducers (`docs/reliability.md`), one C file per group.
    println!("cargo:rerun-if-changed=c/repro/repro.h");
    let repro: Vec<String> = [
        "params", "inputs", "messages", "element", "tension", "purity", "abi", "solver",
    ]
    .iter()
    .map(|f| format!("c/repro/{f}.c"))
    .collect();
    strict(&repro, "c99", false, "lrb_repro_c");
}
