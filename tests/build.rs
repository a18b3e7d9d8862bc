//! Compiles the C99 and C++17 test programs and the reliability reproducers
//! (`c/repro/`) against the committed header `include/lrb.h`, warnings as errors. Their `lrb_*` references are resolved by the ffi
//! rlib that this crate links, so no library path is needed here.

fn main() {
    let include = "../include";
    for f in ["../include/lrb.h", "c/capi_test.c", "cpp/capi_test.cpp"] {
        println!("cargo:rerun-if-changed={f}");
    }
    cc::Build::new()
        .file("c/capi_test.c")
        .include(include)
        .std("c99")
        .flag("-pedantic")
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true)
        .compile("lrb_capi_test_c");
    cc::Build::new()
        .cpp(true)
        .file("cpp/capi_test.cpp")
        .include(include)
        .std("c++17")
        .flag("-pedantic")
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true)
        .compile("lrb_capi_test_cpp");
    // The reliability reproducers (issue 11), one C file per group, same warnings.
    let repro = ["params", "inputs", "messages", "element", "tension"];
    println!("cargo:rerun-if-changed=c/repro/repro.h");
    let mut build = cc::Build::new();
    for f in repro {
        println!("cargo:rerun-if-changed=c/repro/{f}.c");
        build.file(format!("c/repro/{f}.c"));
    }
    build
        .include(include)
        .std("c99")
        .flag("-pedantic")
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true)
        .compile("lrb_repro_c");
}
