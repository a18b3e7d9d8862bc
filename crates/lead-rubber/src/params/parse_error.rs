//! Messages of a parameter text that does not parse: the field it is about by its dotted
//! schema path (`rubber.shear_modulu`), no Rust type names (`expected i64` →
//! `expected an integer`), the TOML parser's excerpt kept on its lines, and no position
//! in JSON text a tool generated (the field says where).

use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::error::MAX_EXCERPT;

/// Serde's type names as a reader says them.
const PLAIN_TYPES: &[(&str, &str)] = &[
    ("expected i64", "expected an integer"),
    ("expected u64", "expected an integer"),
    ("expected i32", "expected an integer"),
    ("expected u32", "expected an integer"),
    ("expected usize", "expected an integer"),
    ("expected f64", "expected a number"),
    ("expected a boolean", "expected true or false"),
    ("expected a map", "expected a table"),
    ("floating point `", "the number `"),
    ("integer `", "the integer `"),
];

/// `message` without serde's Rust jargon (`expected i64`, `expected struct RubberSpec`).
pub(crate) fn plain(message: &str) -> String {
    let mut m = message.to_string();
    for (jargon, plain) in PLAIN_TYPES {
        m = m.replace(jargon, plain);
    }
    // `expected struct GeometrySpec` / `expected enum TensionEnvelope`.
    for kind in ["struct", "enum"] {
        while let Some(at) = m.find(&format!("expected {kind} ")) {
            let rest = &m[at + 10 + kind.len()..];
            let end = rest
                .find(|c: char| !c.is_alphanumeric() && c != '_')
                .unwrap_or(rest.len());
            let what = if kind == "struct" {
                "expected a table"
            } else {
                "expected one of the names listed in the docs"
            };
            m = format!("{}{what}{}", &m[..at], &rest[end..]);
        }
    }
    m
}

/// A parser's message kept on its lines (the TOML excerpt and its `^^^` marker), control
/// characters other than the line breaks replaced, trailing blanks cut, at most
/// [`MAX_EXCERPT`] × 2 bytes.
pub(crate) fn multiline(text: &str) -> String {
    let lines: Vec<String> = text
        .lines()
        .map(|l| {
            l.chars()
                .map(|c| if c.is_control() { ' ' } else { c })
                .collect::<String>()
                .trim_end()
                .to_string()
        })
        .filter(|l| !l.is_empty())
        .collect();
    let mut out = lines.join("\n");
    if out.len() > 2 * MAX_EXCERPT {
        let mut cut = 2 * MAX_EXCERPT;
        while !out.is_char_boundary(cut) {
            cut -= 1;
        }
        out.truncate(cut);
        out.push_str("...");
    }
    out
}

/// The dotted path of the field that makes `root` fail to deserialize as `T`: the
/// deepest key whose removal changes the error (an unknown or mistyped field; a table
/// missing a field is named itself). `None` when no single key is to blame.
pub(crate) fn culprit<T: DeserializeOwned>(root: &Value) -> Option<String> {
    let error = |v: &Value| T::deserialize(v).err().map(|e| e.to_string());
    let original = error(root)?;
    let mut path: Vec<String> = Vec::new();
    'descend: while let Some(Value::Object(here)) = at(root, &path) {
        for key in here.keys() {
            let mut trial = root.clone();
            if let Some(Value::Object(m)) = at_mut(&mut trial, &path) {
                m.remove(key);
            }
            if error(&trial).as_ref() != Some(&original) {
                path.push(key.clone());
                continue 'descend;
            }
        }
        break;
    }
    (!path.is_empty()).then(|| path.join("."))
}

fn at<'a>(v: &'a Value, path: &[String]) -> Option<&'a Value> {
    path.iter().try_fold(v, |v, k| v.get(k))
}

fn at_mut<'a>(v: &'a mut Value, path: &[String]) -> Option<&'a mut Value> {
    path.iter().try_fold(v, |v, k| v.get_mut(k))
}

/// The message of a spec that parsed as JSON (or TOML) data but not as `T`: the field's
/// path first, then serde's words without jargon or a position.
pub(crate) fn schema_message<T: DeserializeOwned>(root: &Value, message: &str) -> String {
    let message = plain(strip_position(message));
    match culprit::<T>(root) {
        Some(path) => format!("{path}: {message}"),
        None => message,
    }
}

/// serde_json's ` at line L column C` suffix removed.
fn strip_position(message: &str) -> &str {
    match message.rfind(" at line ") {
        Some(at) if message[at..].contains(" column ") => &message[..at],
        _ => message,
    }
}

#[cfg(test)]
mod tests {
    use crate::error::ParamError;
    use crate::params::BearingParams;

    const GOOD: &str = "[geometry]\nouter_diameter = 152.0\ninner_diameter = 30.0\n\
                        rubber_layer_thickness = 3.0\nrubber_layers = 20\nshim_thickness = 3.0\n\
                        [rubber]\nshear_modulus = 1.08e-3\nshape_factor = \"hole-free\"\n";

    fn message(r: Result<BearingParams, ParamError>) -> String {
        match r {
            Err(ParamError::Parse { message, .. }) => message,
            other => panic!("not a parse error: {other:?}"),
        }
    }

    #[test]
    fn toml_unknown_field_names_its_section_path_and_keeps_the_excerpt_lines() {
        assert!(BearingParams::from_toml_str(GOOD).is_ok());
        let bad = GOOD.replace(
            "shear_modulus = 1.08e-3\n",
            "shear_modulus = 1.08e-3\nshear_modulu = 1\n",
        );
        let m = message(BearingParams::from_toml_str(&bad));
        assert!(m.starts_with("rubber.shear_modulu: "), "{m}");
        assert!(m.contains("\n9 | shear_modulu = 1\n"), "{m}");
        assert!(
            !m.contains(" | 10 |"),
            "excerpt squashed onto one line: {m}"
        );
    }

    #[test]
    fn a_float_count_is_expected_an_integer_not_i64() {
        let bad = GOOD.replace("rubber_layers = 20", "rubber_layers = 20.5");
        let m = message(BearingParams::from_toml_str(&bad));
        assert!(m.starts_with("geometry.rubber_layers: "), "{m}");
        assert!(m.contains("expected an integer"), "{m}");
        assert!(!m.contains("i64"), "{m}");
    }

    #[test]
    fn json_schema_errors_name_the_field_not_a_position() {
        let good = BearingParams::preset("thesis-lrb")
            .unwrap()
            .to_json_string();
        // One line, as a tool writes it.
        let compact: serde_json::Value = serde_json::from_str(&good).unwrap();
        let mut v = compact.clone();
        v["lead"]["alfa"] = 0.1.into();
        let m = message(BearingParams::from_json_str(&v.to_string()));
        assert!(m.starts_with("lead.alfa: unknown field `alfa`"), "{m}");
        assert!(!m.contains("line 1 column"), "{m}");
        let mut v = compact.clone();
        v["section"]["springs"] = "twenty".into();
        let m = message(BearingParams::from_json_str(&v.to_string()));
        assert!(m.starts_with("section.springs: "), "{m}");
        assert!(m.contains("expected an integer"), "{m}");
        let mut v = compact;
        v["rubber"].as_object_mut().unwrap().remove("shear_modulus");
        let m = message(BearingParams::from_json_str(&v.to_string()));
        assert!(
            m.starts_with("rubber: missing field `shear_modulus`"),
            "{m}"
        );
        // A syntax error keeps its position: there is no field to name.
        let m = message(BearingParams::from_json_str("{\"geometry\": {,}}"));
        assert!(m.contains("line 1 column"), "{m}");
    }
}
