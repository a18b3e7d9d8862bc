#!/bin/sh
# Installs the C library of the lead-rubber bearing element under a prefix, the way a
# C/C++ user expects it (Linux, ELF shared libraries):
#
#   PREFIX/include/lrb.h, lrb.hpp (the header-only C++17 interface over it)
#   PREFIX/lib/liblrb.a
#   PREFIX/lib/liblrb.so.X.Y.Z, liblrb.so.X.Y -> liblrb.so.X.Y.Z (the SONAME),
#              liblrb.so -> liblrb.so.X.Y (for -llrb)
#   PREFIX/lib/pkgconfig/lrb.pc  (Libs: carries -Wl,-rpath,PREFIX/lib)
#
# The libraries are installed without debug info (strip --strip-debug; the build keeps
# it for profiling). Programs built with `pkg-config --libs lrb` find liblrb.so through
# the run path, under any prefix. When PREFIX/lib is a directory of the dynamic linker's
# cache (/usr/lib, /usr/local/lib, ...), the cache is refreshed (ldconfig) if run as root,
# else the script prints the command to run.
#
# usage: ffi/install.sh [--no-build] [--lib-dir DIR] PREFIX
#   --no-build     do not run `cargo build --release -p lead-rubber-ffi` first
#   --lib-dir DIR  take liblrb.so and liblrb.a from DIR
#                  (default: ${CARGO_TARGET_DIR:-target}/release)
# Then: cc app.c $(PKG_CONFIG_PATH=PREFIX/lib/pkgconfig pkg-config --cflags --libs lrb)
#       runs as built (no LD_LIBRARY_PATH needed).
set -eu

usage() {
    sed -n '2,/^set -eu/p' "$0" | sed '/^set -eu/d; s/^# \{0,1\}//'
}

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
build=1
libsrc=""
while [ $# -gt 0 ]; do
    case "$1" in
        --no-build) build=0; shift ;;
        --lib-dir) [ $# -ge 2 ] || { usage >&2; exit 2; }; libsrc=$2; shift 2 ;;
        -h|--help) usage; exit 0 ;;
        -*) echo "install.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
        *) break ;;
    esac
done
[ $# -eq 1 ] || { usage >&2; exit 2; }
prefix=$1
case "$prefix" in
    /*) ;;
    *) prefix=$(pwd)/$prefix ;;
esac

if [ "$build" = 1 ]; then
    (cd "$root" && cargo build --release -p lead-rubber-ffi)
fi
if [ -z "$libsrc" ]; then
    libsrc=${CARGO_TARGET_DIR:-$root/target}/release
fi
header=$root/include/lrb.h
for f in "$header" "$root/include/lrb.hpp" "$libsrc/liblrb.so" "$libsrc/liblrb.a"; do
    [ -f "$f" ] || { echo "install.sh: missing $f (build with cargo build --release -p lead-rubber-ffi)" >&2; exit 1; }
done

macro() { sed -n "s/^#define $1 \([0-9][0-9]*\)\$/\1/p" "$header"; }
major=$(macro LRB_VERSION_MAJOR)
minor=$(macro LRB_VERSION_MINOR)
patch=$(macro LRB_VERSION_PATCH)
[ -n "$major" ] && [ -n "$minor" ] && [ -n "$patch" ] || { echo "install.sh: no version macros in $header" >&2; exit 1; }
version=$major.$minor.$patch

mkdir -p "$prefix/include" "$prefix/lib/pkgconfig"
cp "$header" "$prefix/include/lrb.h"
chmod 644 "$prefix/include/lrb.h"
strip_cmd=${STRIP:-strip}
command -v "$strip_cmd" >/dev/null 2>&1 || { echo "install.sh: $strip_cmd not found (binutils); set STRIP" >&2; exit 1; }
cp "$root/include/lrb.hpp" "$prefix/include/lrb.hpp"
chmod 644 "$prefix/include/lrb.hpp"
cp "$libsrc/liblrb.a" "$prefix/lib/liblrb.a"
"$strip_cmd" --strip-debug "$prefix/lib/liblrb.a"
chmod 644 "$prefix/lib/liblrb.a"
rm -f "$prefix/lib/liblrb.so.$version"
cp "$libsrc/liblrb.so" "$prefix/lib/liblrb.so.$version"
"$strip_cmd" --strip-debug "$prefix/lib/liblrb.so.$version"
chmod 755 "$prefix/lib/liblrb.so.$version"
ln -sf "liblrb.so.$version" "$prefix/lib/liblrb.so.$major.$minor"
ln -sf "liblrb.so.$major.$minor" "$prefix/lib/liblrb.so"

cat > "$prefix/lib/pkgconfig/lrb.pc" <<PC
prefix=$prefix
libdir=\${prefix}/lib
includedir=\${prefix}/include

Name: lrb
Description: Lead-rubber seismic isolation bearing element, C API (lead-rubber-ffi)
Version: $version
Libs: -L\${libdir} -Wl,-rpath,\${libdir} -llrb
Libs.private: -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc
Cflags: -I\${includedir}
PC

echo "installed liblrb $version under $prefix ($(du -k "$prefix/lib/liblrb.so.$version" | cut -f1) kB shared, $(du -k "$prefix/lib/liblrb.a" | cut -f1) kB static)"

# Is PREFIX/lib one of the directories of the dynamic linker's cache?
libdir=$(cd "$prefix/lib" && pwd -P)
ldconfig_cmd=$(command -v ldconfig || echo /sbin/ldconfig)
in_cache=0
if [ -x "$ldconfig_cmd" ]; then
    for d in $("$ldconfig_cmd" -v -N 2>/dev/null | sed -n 's|^\(/[^:]*\):.*|\1|p'); do
        [ "$(cd "$d" 2>/dev/null && pwd -P)" = "$libdir" ] && in_cache=1
    done
fi
if [ "$in_cache" = 1 ]; then
    if [ "$(id -u)" = 0 ]; then
        "$ldconfig_cmd" && echo "refreshed the dynamic linker cache (ldconfig)"
    else
        echo "next: sudo ldconfig   (so that programs linked without the run path find liblrb)"
    fi
else
    echo "programs built with \$(pkg-config --libs lrb) find liblrb through the run path $libdir;"
    echo "others need -Wl,-rpath,$libdir or LD_LIBRARY_PATH=$libdir"
fi
