//! Where a command gets its bearing parameters: a built-in preset or a parameter file
//! (`.toml` or `.json`; any other extension is read as TOML), and the one place their
//! plausibility warnings (likely unit slips, `docs/reliability.md` §1) are shown, or, with
//! `--strict`, refused.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use lead_rubber::BearingParams;
use lead_rubber::params::{UNIT_SYSTEMS, Warning};
use lrb_solver::ModelSpec;

use crate::{CliResult, Progress};

/// `--preset NAME | --params FILE` (exactly one).
#[derive(Debug, Clone, Args)]
#[group(required = true, multiple = false)]
pub struct ParamsSource {
    /// Built-in parameter set (thesis-elastomeric, thesis-lrb).
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// Parameter file: .toml or .json (other extensions are read as TOML).
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
}

impl ParamsSource {
    /// Loads and validates the parameters, shows their plausibility warnings (an error
    /// with `--strict`); returns them with a label for outputs (the preset name, else the
    /// file's `name` field, else the file stem).
    pub fn load(&self, progress: Progress) -> CliResult<(Arc<BearingParams>, String)> {
        match (&self.preset, &self.params) {
            (Some(name), _) => {
                let p = BearingParams::preset(name).map_err(|e| e.to_string())?;
                report(&p.warnings(), name, progress)?;
                Ok((Arc::new(p), name.clone()))
            }
            (None, Some(path)) => {
                let p = load_file(path)?;
                report(&p.warnings(), &path.display().to_string(), progress)?;
                let label = p.spec().name.clone().unwrap_or_else(|| {
                    path.file_stem().map_or_else(
                        || path.display().to_string(),
                        |s| s.to_string_lossy().into(),
                    )
                });
                Ok((Arc::new(p), label))
            }
            (None, None) => Err("give --preset NAME or --params FILE".into()),
        }
    }
}

/// Reads a parameter file, choosing the format from the extension.
pub fn load_file(path: &Path) -> CliResult<BearingParams> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read parameter file `{}`: {e}", path.display()))?;
    let is_json = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let parsed = if is_json {
        BearingParams::from_json_str(&text)
    } else {
        BearingParams::from_toml_str(&text)
    };
    parsed.map_err(|e| format!("{}: {e}", path.display()))
}

/// Shows `warnings` of the parameters from `source` on stderr, one `warning:` line each;
/// with `--strict`, fails with all of them instead.
pub fn report(warnings: &[Warning], source: &str, progress: Progress) -> CliResult<()> {
    if warnings.is_empty() {
        return Ok(());
    }
    if progress.is_strict() {
        let each: Vec<String> = warnings
            .iter()
            .map(|w| w.to_violation().to_string())
            .collect();
        return Err(format!(
            "{source}: implausible parameters (--strict): {}",
            each.join("; ")
        ));
    }
    for w in warnings {
        progress.warn(format!("{source}: {w}"));
    }
    Ok(())
}

/// The plausibility warnings of the parameter files a building model file names (shown,
/// or refused with `--strict`), and a warning for a file not in kN-mm-s: the model file
/// is in kN, mm, s and its bearings' parameters are used as written. A model or
/// parameter file that does not load is left to the model's own error.
pub fn check_model_params(model: &Path, progress: Progress) -> CliResult<()> {
    let Ok(text) = std::fs::read_to_string(model) else {
        return Ok(());
    };
    let Ok(spec) = ModelSpec::from_toml_str(&text) else {
        return Ok(());
    };
    let dir = model.parent().unwrap_or(Path::new("."));
    let mut seen: Vec<PathBuf> = Vec::new();
    for (i, group) in spec.bearings.iter().enumerate() {
        let Some(file) = &group.params else { continue };
        let path = dir.join(file);
        if seen.contains(&path) {
            continue;
        }
        seen.push(path.clone());
        let Ok(p) = load_file(&path) else { continue };
        let source = format!("bearings[{i}].params `{}`", path.display());
        let mut warnings = Vec::new();
        if p.spec().units != UNIT_SYSTEMS[0].label() {
            let units = &p.spec().units;
            let text = format!(
                "{source}: declares units = \"{units}\", but a model file is in kN, mm, s and \
                 uses its bearings' numbers as written (convert the file to kN-mm-s)"
            );
            if progress.is_strict() {
                return Err(text);
            }
            progress.warn(text);
        }
        warnings.extend(p.warnings());
        report(&warnings, &source, progress)?;
    }
    Ok(())
}
