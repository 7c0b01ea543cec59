//! Plausibility ranges: every parameter of a file is checked against the range a real
//! bicycle takes (`bikestab_model::calspan::CALSPAN_PLAUSIBLE`,
//! `bikestab_model::whipple::WHIPPLE_PLAUSIBLE`); a value outside is an error naming the
//! key and the range. A file turns the check off with the key `plausibility = "off"`
//! (`plausibility: off` in YAML, `plausibility = off` in a BicycleParameters text file),
//! for the curious: the model's own validity checks (finite, positive, positive definite)
//! always apply.

use crate::bicycle::InputError;

/// The file key.
pub const KEY: &str = "plausibility";

/// What a message adds so that the user knows how to go on, in the syntax of the file's
/// format (`origin`'s extension picks it, as it picks the reader).
pub fn how_to_override(origin: &str) -> String {
    let lower = origin.to_ascii_lowercase();
    let line = if lower.ends_with(".yml") || lower.ends_with(".yaml") {
        "`plausibility: off`"
    } else if lower.ends_with(".txt") {
        "a line `plausibility = off`"
    } else if lower.ends_with(".m") {
        "`plausibility = 'off';`"
    } else {
        "`plausibility = \"off\"`"
    };
    format!("if the value is meant, add {line} to the file to analyse it anyway")
}

/// Whether a file's values are checked against the plausible ranges.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Plausibility {
    /// Checked (the default).
    #[default]
    Checked,
    /// Not checked: the file says `plausibility = "off"`.
    Off,
}

impl Plausibility {
    /// The key's value as written: `"on"` or `"off"`.
    pub fn parse(origin: &str, value: &str) -> Result<Plausibility, InputError> {
        match value.trim() {
            "on" => Ok(Plausibility::Checked),
            "off" => Ok(Plausibility::Off),
            other => Err(InputError::Parameter {
                origin: origin.to_string(),
                key: KEY.into(),
                raw: crate::hints::shorten(other),
                si: "text".into(),
                allowed: "\"on\" (the default: every value is checked against the range of a real bicycle) or \"off\"".into(),
            }),
        }
    }
}

/// The `allowed` text of a plausibility error: the model's range and how to override it.
pub fn allowed(range_text: &str, origin: &str) -> String {
    format!("{range_text}; {}", how_to_override(origin))
}
