//! Commented geometry files to start a new design from (`bikestab new --template KIND`):
//! typical values, what each key means, and what is assumed. Each loads
//! ([`crate::geometry::parse_geometry_toml`]) and is analysable.

/// The kinds of template.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Template {
    /// A road bicycle, 700x25c, rider on the hoods.
    Road,
    /// A Dutch-style city bicycle, upright rider.
    City,
    /// A 29 in hardtail mountain bicycle.
    Mtb,
    /// A long-john cargo bicycle with a load in the box.
    Cargo,
    /// A 16 in child's bicycle.
    Kids,
}

impl Template {
    /// Every template.
    pub const ALL: [Template; 5] = [
        Template::Road,
        Template::City,
        Template::Mtb,
        Template::Cargo,
        Template::Kids,
    ];

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Template::Road => "road",
            Template::City => "city",
            Template::Mtb => "mtb",
            Template::Cargo => "cargo",
            Template::Kids => "kids",
        }
    }

    /// Parses [`Template::name`].
    pub fn from_name(name: &str) -> Option<Template> {
        Self::ALL.into_iter().find(|t| t.name() == name)
    }

    /// One line saying what it is.
    pub fn summary(self) -> &'static str {
        match self {
            Template::Road => "road bicycle, 995 mm wheelbase, 73 deg head angle, 700x25c, 75 kg rider on the hoods",
            Template::City => "city bicycle, 1120 mm, 68 deg, 28 x 1.75 in, upright 75 kg rider",
            Template::Mtb => "29 in hardtail, 1190 mm, 65.5 deg, 80 kg rider",
            Template::Cargo => "long-john cargo bicycle, 1900 mm, 20 in front wheel, 20 kg in the box",
            Template::Kids => "16 in child's bicycle, 770 mm, 20 kg rider",
        }
    }
}

/// The template's file text.
pub fn template(kind: Template) -> &'static str {
    match kind {
        Template::Road => include_str!("../templates/road.toml"),
        Template::City => include_str!("../templates/city.toml"),
        Template::Mtb => include_str!("../templates/mtb.toml"),
        Template::Cargo => include_str!("../templates/cargo.toml"),
        Template::Kids => include_str!("../templates/kids.toml"),
    }
}
