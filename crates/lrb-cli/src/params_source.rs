//! Where a command gets its bearing parameters: a built-in preset or a parameter file
//! (`.toml` or `.json`; any other extension is read as TOML).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use lead_rubber::BearingParams;

use crate::CliResult;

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
    /// Loads and validates the parameters; returns them with a label for outputs (the
    /// preset name, else the file's `name` field, else the file stem).
    pub fn load(&self) -> CliResult<(Arc<BearingParams>, String)> {
        match (&self.preset, &self.params) {
            (Some(name), _) => {
                let p = BearingParams::preset(name).map_err(|e| e.to_string())?;
                Ok((Arc::new(p), name.clone()))
            }
            (None, Some(path)) => {
                let p = load_file(path)?;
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
