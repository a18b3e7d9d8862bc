//! Criterion benchmark of one state determination (trial solve + consistent tangent).
fn main() {}
