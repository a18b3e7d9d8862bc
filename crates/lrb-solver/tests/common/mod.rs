//! Shared helpers of the solver tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use lrb_solver::{GroundMotion, Model, ModelSpec, Results, RunOptions, ground_motion, run};

/// `docs/examples/` of the repository.
pub fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples")
}

/// A sample model file's text.
pub fn sample_text(name: &str) -> String {
    std::fs::read_to_string(examples().join(name)).unwrap()
}

/// Builds a model from TOML text whose parameter paths are relative to docs/examples.
pub fn model_from(text: &str) -> Model {
    let spec = ModelSpec::from_toml_str(text).unwrap();
    Model::build(&spec, &examples()).unwrap()
}

/// The shipped sample model.
pub fn sample(name: &str) -> Model {
    Model::from_file(&examples().join(name)).unwrap()
}

/// Record components from the repository copy.
pub fn record(name: &str) -> Vec<GroundMotion> {
    ground_motion::load(name, None).unwrap()
}

/// Runs with a scale and duration.
pub fn run_for(model: &mut Model, motions: &[GroundMotion], scale: f64, duration: f64) -> Results {
    run(
        model,
        motions,
        &RunOptions {
            scale,
            duration: Some(duration),
            ..Default::default()
        },
        &mut |_, _| {},
    )
    .unwrap()
}

/// Largest absolute value of a series.
pub fn peak(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, |m, x| m.max(x.abs()))
}
