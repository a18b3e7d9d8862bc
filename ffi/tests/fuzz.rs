//! A bounded run of the in-project fuzz driver (`fuzz/driver.rs`, `docs/reliability.md`
//! §5): `LRB_FUZZ_SECONDS` seconds (default 30) of seed 11, which must find no violation
//! of the contract of any kind (records with springs' memory included). Long runs:
//! `scripts/fuzz.sh [SECONDS]`.

#[path = "fuzz/driver.rs"]
mod driver;

use std::time::Duration;

#[test]
fn a_bounded_fuzz_run_finds_no_contract_violation() {
    let seconds: u64 = std::env::var("LRB_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(30);
    let (tally, elapsed) = driver::run(11, Duration::from_secs(seconds), 0, None);
    let report = tally.report(11, elapsed);
    println!("{report}");
    assert_eq!(tally.total_findings(), 0, "{report}");
    // The run did exercise the library: parameter sets both ways, successes re-solved.
    assert!(
        tally.params_accepted > 10 && tally.params_refused > 10,
        "{report}"
    );
    assert!(tally.resolves > 100, "{report}");
}
