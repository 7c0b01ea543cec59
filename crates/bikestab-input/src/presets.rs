//! Built-in bicycles: Table 6 of the Calspan report and the seven variants of section 2.5,
//! in Table 7's column order. Each is an ordinary bicycle file (`presets/*.toml`), so
//! `bikestab show PRESET --format toml` prints a file to start a new design from.

use crate::bicycle::{parse_bicycle, InputError, LoadedBicycle};

/// A built-in bicycle.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    /// Name on the command line.
    pub name: &'static str,
    /// Other accepted names.
    pub aliases: &'static [&'static str],
    /// Table 7 configuration number.
    pub configuration: u8,
    /// One line.
    pub summary: &'static str,
    /// The file's text.
    pub text: &'static str,
}

/// The eight presets.
pub const PRESETS: [Preset; 8] = [
    Preset {
        name: "baseline",
        aliases: &["suburban", "config1"],
        configuration: 1,
        summary: "Schwinn Suburban, Table 6",
        text: include_str!("../presets/baseline.toml"),
    },
    Preset {
        name: "short-trail",
        aliases: &["config2"],
        configuration: 2,
        summary: "trail 1 in",
        text: include_str!("../presets/short-trail.toml"),
    },
    Preset {
        name: "long-trail",
        aliases: &["config3"],
        configuration: 3,
        summary: "trail 4 in",
        text: include_str!("../presets/long-trail.toml"),
    },
    Preset {
        name: "steep-head",
        aliases: &["config4"],
        configuration: 4,
        summary: "head angle 74 deg (caster 16 deg)",
        text: include_str!("../presets/steep-head.toml"),
    },
    Preset {
        name: "shallow-head",
        aliases: &["config5"],
        configuration: 5,
        summary: "head angle 64 deg (caster 26 deg)",
        text: include_str!("../presets/shallow-head.toml"),
    },
    Preset {
        name: "low-spin-inertia",
        aliases: &["config6"],
        configuration: 6,
        summary: "wheel spin inertia 0.73 lbf*in*s^2",
        text: include_str!("../presets/low-spin-inertia.toml"),
    },
    Preset {
        name: "soft-tyres",
        aliases: &["soft-tires", "config7"],
        configuration: 7,
        summary: "cornering stiffness -9.44 / -7.38 lbf/deg",
        text: include_str!("../presets/soft-tyres.toml"),
    },
    Preset {
        name: "light-fork",
        aliases: &["config8"],
        configuration: 8,
        summary: "steer inertia 0.71 lbf*in*s^2",
        text: include_str!("../presets/light-fork.toml"),
    },
];

/// The preset of a name or alias.
pub fn find(name: &str) -> Option<&'static Preset> {
    PRESETS
        .iter()
        .find(|p| p.name == name || p.aliases.contains(&name))
}

/// Parses a preset.
pub fn load(p: &Preset) -> Result<LoadedBicycle, InputError> {
    parse_bicycle(p.text, &format!("preset:{}", p.name))
}

/// Names of all presets, comma-separated.
pub fn names() -> String {
    PRESETS
        .iter()
        .map(|p| p.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Loads `spec`: a path to a bicycle file, or a preset name. A path that exists wins over
/// a preset of the same name.
pub fn load_bicycle(spec: &str) -> Result<LoadedBicycle, InputError> {
    let path = std::path::Path::new(spec);
    if path.exists() {
        return crate::bicycle::load_file(path);
    }
    if let Some(p) = find(spec) {
        return load(p);
    }
    let looks_like_path = spec.contains('/') || spec.contains('.');
    Err(InputError::NotFound {
        name: spec.to_string(),
        why: if looks_like_path {
            " (the file does not exist)".into()
        } else {
            String::new()
        },
        presets: names(),
    })
}
