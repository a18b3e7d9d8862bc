//! `lrb-fuzz`: the in-project fuzz driver (`ffi/tests/fuzz/driver.rs`,
//! `docs/reliability.md` §5) as a program, for long runs (`scripts/fuzz.sh`).
//!
//! ```text
//! cargo run --release -p lead-rubber-ffi --example lrb-fuzz -- [--seconds S] [--seed N] [--case K]
//!     [--from K [--count N]]
//! ```
//! `--case K` replays case `K` of the seed alone and prints what it drew; `--from K`
//! starts at case `K` (and stops after `N` cases). Exits 1 if anything was found. With
//! `LRB_FUZZ_DUMP` set, a success that does not re-solve prints its input and record
//! (shortest round-trip decimals) to stderr, to replay it through the Rust API.

#[path = "../tests/fuzz/driver.rs"]
mod driver;

use std::time::Duration;

fn arg(args: &[String], flag: &str) -> Option<u64> {
    let i = args.iter().position(|a| a == flag)?;
    match args.get(i + 1).and_then(|v| v.parse().ok()) {
        Some(v) => Some(v),
        None => {
            eprintln!("lrb-fuzz: {flag} needs a non-negative integer");
            std::process::exit(2);
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seconds = arg(&args, "--seconds").unwrap_or(60);
    let seed = arg(&args, "--seed").unwrap_or(11);
    let (tally, elapsed) = match (arg(&args, "--case"), arg(&args, "--from")) {
        (Some(k), _) => {
            println!("{}", driver::describe_case(seed, k));
            driver::run(seed, Duration::from_secs(3600), k, Some(1))
        }
        (None, Some(k)) => {
            let count = arg(&args, "--count");
            driver::run(seed, Duration::from_secs(seconds), k, count)
        }
        (None, None) => driver::run(seed, Duration::from_secs(seconds), 0, None),
    };
    println!("{}", tally.report(seed, elapsed));
    if tally.total_findings() > 0 {
        std::process::exit(1);
    }
}
