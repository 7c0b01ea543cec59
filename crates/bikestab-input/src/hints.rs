//! Hints for unknown keys that do not mislead.
//!
//! A hint names only a key that means the same thing: the same key in another case, a
//! listed synonym, a likely typo of a key (a small edit distance, bounded work), or — for a
//! key of another parameterisation — that parameterisation, never a key of this one that
//! merely looks alike (`fork_offset`, the rake, is not `fork_cg_offset`, the steering
//! assembly's c.g. offset).

/// The bicycle parameterisations bikestab reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameterisation {
    /// The Calspan report's (Table 6).
    Calspan,
    /// The benchmark's 25 parameters (Meijaard et al. 2007).
    Benchmark,
    /// The bicycle as it is built ([`crate::geometry`]).
    Geometry,
}

impl Parameterisation {
    fn how(self) -> &'static str {
        match self {
            Parameterisation::Calspan => "a Calspan file (no `parameterization` key; see `bikestab show baseline --format toml`)",
            Parameterisation::Benchmark => "`parameterization = \"benchmark\"` (Meijaard et al. 2007, Table 1; see `bikestab show benchmark --format toml`)",
            Parameterisation::Geometry => "`parameterization = \"geometry\"` (a bicycle as it is built: head angle, fork offset, wheels, frame, rider; see `bikestab new --template road`)",
        }
    }
}

/// Keys longer than this are not compared by edit distance (and are shortened in messages).
pub const MAX_COMPARED_KEY: usize = 64;

/// Longest value or key echoed in a message, in characters.
pub const MAX_ECHO: usize = 60;

/// `text` cut to [`MAX_ECHO`] characters, with "…" when cut.
pub fn shorten(text: &str) -> String {
    if text.chars().count() <= MAX_ECHO {
        text.to_string()
    } else {
        let mut s: String = text.chars().take(MAX_ECHO).collect();
        s.push('…');
        s
    }
}

/// The longest source line a syntax error shows, in characters (a window around the caret).
pub const MAX_SHOWN_LINE: usize = 100;

/// A parser message in the caret layout (`N | source` then `  |    ^`) with every line at
/// most about [`MAX_SHOWN_LINE`] characters: the source line is cut to a window around the
/// caret (marked with `…`), the caret moved with it; any other long line is shortened. A
/// 600 KB line of brackets is not echoed whole.
pub fn shorten_layout(msg: &str) -> String {
    let lines: Vec<&str> = msg.lines().collect();
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    for i in 1..lines.len() {
        let caret_line = lines[i];
        let src_line = lines[i - 1];
        let (Some(bar), Some(caret)) = (caret_line.find('|'), caret_line.find('^')) else {
            continue;
        };
        let Some(sbar) = src_line.find(" | ") else {
            continue;
        };
        let prefix: String = src_line[..sbar + 3].to_string();
        let src: Vec<char> = src_line[sbar + 3..].chars().collect();
        if src.len() <= MAX_SHOWN_LINE || caret < bar {
            continue;
        }
        // Character offset of the caret within the source text.
        let k = caret_line[bar + 2..caret].chars().count();
        let start = k.saturating_sub(MAX_SHOWN_LINE / 2);
        let end = (start + MAX_SHOWN_LINE).min(src.len());
        let mut shown: String = if start > 0 {
            "…".into()
        } else {
            String::new()
        };
        shown.extend(&src[start..end]);
        if end < src.len() {
            shown.push('…');
        }
        out[i - 1] = format!("{prefix}{shown}");
        let offset = k - start + usize::from(start > 0);
        out[i] = format!(
            "{}{}{}",
            &caret_line[..bar + 2],
            " ".repeat(offset),
            caret_line[caret..].trim_end()
        );
    }
    out.iter()
        .map(|l| {
            if l.chars().count() > 2 * MAX_SHOWN_LINE {
                shorten(l)
            } else {
                l.clone()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Keys of one parameterisation that another has no equivalent of, with what they mean.
const FOREIGN: &[(&str, Parameterisation, &str)] = &[
    (
        "fork_offset",
        Parameterisation::Geometry,
        "the fork offset (rake): steer axis to front hub",
    ),
    (
        "fork_rake",
        Parameterisation::Geometry,
        "the fork offset (rake): steer axis to front hub",
    ),
    (
        "rake",
        Parameterisation::Geometry,
        "the fork offset (rake): steer axis to front hub",
    ),
    (
        "rear_wheel",
        Parameterisation::Geometry,
        "the rear wheel's radius or size, mass and inertias",
    ),
    (
        "front_wheel",
        Parameterisation::Geometry,
        "the front wheel's radius or size, mass and inertias",
    ),
    (
        "rear_frame",
        Parameterisation::Geometry,
        "the rear frame's mass, c.g. and inertia",
    ),
    (
        "front_assembly",
        Parameterisation::Geometry,
        "the front assembly's mass, c.g. and inertia",
    ),
    (
        "rider",
        Parameterisation::Geometry,
        "the rider's mass, stature and posture",
    ),
    (
        "body",
        Parameterisation::Geometry,
        "a further body: rack, bags, basket, battery",
    ),
    (
        "tyres",
        Parameterisation::Geometry,
        "tyre cornering stiffnesses",
    ),
    ("w", Parameterisation::Benchmark, "the wheelbase"),
    (
        "c",
        Parameterisation::Benchmark,
        "the trail, along the ground",
    ),
    ("lam", Parameterisation::Benchmark, "the steer-axis tilt"),
    ("rR", Parameterisation::Benchmark, "the rear wheel radius"),
    ("rF", Parameterisation::Benchmark, "the front wheel radius"),
    ("mB", Parameterisation::Benchmark, "the rear frame mass"),
    ("mH", Parameterisation::Benchmark, "the front frame mass"),
    ("xB", Parameterisation::Benchmark, "the rear frame c.o.m."),
    ("zB", Parameterisation::Benchmark, "the rear frame c.o.m."),
    (
        "IBxx",
        Parameterisation::Benchmark,
        "the rear frame inertia",
    ),
    (
        "fork_cg_offset",
        Parameterisation::Calspan,
        "the steering assembly's c.g. ahead of the steer axis",
    ),
    (
        "cg_ahead_of_rear_axle",
        Parameterisation::Calspan,
        "the total c.g. ahead of the rear axle",
    ),
    (
        "roll_inertia",
        Parameterisation::Calspan,
        "the roll inertia of the whole system",
    ),
    (
        "yaw_inertia",
        Parameterisation::Calspan,
        "the yaw inertia of the whole system",
    ),
    (
        "steer_inertia",
        Parameterisation::Calspan,
        "the steering assembly's inertia about the steer axis",
    ),
    (
        "total_weight",
        Parameterisation::Calspan,
        "the weight of bicycle and rider",
    ),
    (
        "total_mass",
        Parameterisation::Calspan,
        "the mass of bicycle and rider",
    ),
];

/// Other names people use for a key, per parameterisation: (written, meant).
const SYNONYMS: &[(&str, Parameterisation, &str)] = &[
    ("head_tube_angle", Parameterisation::Calspan, "head_angle"),
    ("caster_angle", Parameterisation::Calspan, "steer_axis_tilt"),
    ("caster", Parameterisation::Calspan, "steer_axis_tilt"),
    ("mechanical_trail", Parameterisation::Calspan, "trail"),
    ("normal_trail", Parameterisation::Calspan, "trail"),
    ("mass", Parameterisation::Calspan, "total_mass"),
    ("weight", Parameterisation::Calspan, "total_weight"),
    ("head_tube_angle", Parameterisation::Geometry, "head_angle"),
    ("rake", Parameterisation::Geometry, "fork_offset"),
    ("fork_rake", Parameterisation::Geometry, "fork_offset"),
    ("stature", Parameterisation::Geometry, "height"),
    (
        "diameter",
        Parameterisation::Geometry,
        "radius` (half the diameter) or `size",
    ),
    ("tire_size", Parameterisation::Geometry, "size"),
    ("tyre_size", Parameterisation::Geometry, "size"),
    ("tires", Parameterisation::Geometry, "tyres"),
    ("bodies", Parameterisation::Geometry, "body"),
    ("wheel_base", Parameterisation::Geometry, "wheelbase"),
    ("wheel_base", Parameterisation::Calspan, "wheelbase"),
];

/// Edit distance with adjacent transpositions counted as one edit (optimal string
/// alignment), or `None` when the two lengths differ by more than `limit` or a key is
/// longer than [`MAX_COMPARED_KEY`] (work is bounded by `MAX_COMPARED_KEY²`).
fn edit_distance(a: &str, b: &str, limit: usize) -> Option<usize> {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    if a.len() > MAX_COMPARED_KEY || b.len() > MAX_COMPARED_KEY || a.len().abs_diff(b.len()) > limit
    {
        return None;
    }
    // d[i][j]: distance between a[..i] and b[..j].
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    Some(d[a.len()][b.len()])
}

/// The candidate nearest to `word` by edit distance (at most 1 edit for words under 8
/// characters, 2 from 8 on), if exactly one is nearest: a typo's suggestion.
pub fn nearest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let limit = if word.chars().count() >= 8 { 2 } else { 1 };
    let mut found: Vec<(usize, &str)> = candidates
        .iter()
        .filter_map(|c| edit_distance(word, c, limit).map(|d| (d, *c)))
        .filter(|(d, _)| *d <= limit && *d > 0)
        .collect();
    found.sort();
    match found.as_slice() {
        [(_, c)] => Some(c),
        [(d0, c), (d1, _), ..] if d0 < d1 => Some(c),
        _ => None,
    }
}

/// The hint for an unknown `key` in a file of parameterisation `here` whose keys are `known`
/// (" (…)" text, or empty).
pub fn suggest(key: &str, here: Parameterisation, known: &[&str]) -> String {
    if let Some(k) = known.iter().find(|k| k.eq_ignore_ascii_case(key)) {
        return format!(" (did you mean `{k}`? names are case-sensitive)");
    }
    if let Some((_, _, meant)) = SYNONYMS
        .iter()
        .find(|(w, p, _)| *p == here && w.eq_ignore_ascii_case(key))
    {
        return format!(" (did you mean `{meant}`?)");
    }
    if let Some((k, p, meaning)) = FOREIGN
        .iter()
        .find(|(k, p, _)| *p != here && *k == key && !known.contains(k))
    {
        let extra = match (*k, here) {
            ("fork_offset" | "fork_rake" | "rake", Parameterisation::Calspan) => {
                "; a Calspan file gives the trail instead, and its `fork_cg_offset` is a different quantity (the steering assembly's c.g. ahead of the steer axis)"
            }
            _ => "",
        };
        return format!(" (`{k}`, {meaning}, belongs to {}{extra})", p.how());
    }
    // A typo: at most 1 edit for short keys, 2 for keys of 8 characters or more.
    let limit = if key.chars().count() >= 8 { 2 } else { 1 };
    let best = known
        .iter()
        .filter_map(|k| edit_distance(key, k, limit).map(|d| (d, *k)))
        .filter(|(d, _)| *d <= limit)
        .min();
    match best {
        Some((_, k)) => format!(" (did you mean `{k}`?)"),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fork_offset_in_a_calspan_file_points_to_the_geometry_form() {
        let known = ["wheelbase", "fork_cg_offset", "trail"];
        let s = suggest("fork_offset", Parameterisation::Calspan, &known);
        assert!(
            s.contains("parameterization = \\\"geometry\\\"")
                || s.contains("parameterization = \"geometry\""),
            "{s}"
        );
        assert!(!s.contains("did you mean `fork_cg_offset`"), "{s}");
    }

    #[test]
    fn typos_are_suggested_and_near_misses_of_other_meaning_are_not() {
        let known = ["wheelbase", "fork_cg_offset", "trail"];
        assert_eq!(
            suggest("wheelbse", Parameterisation::Calspan, &known),
            " (did you mean `wheelbase`?)"
        );
        assert_eq!(
            suggest("Trail", Parameterisation::Calspan, &known),
            " (did you mean `trail`? names are case-sensitive)"
        );
        // Three edits from fork_cg_offset: not offered.
        assert_eq!(
            suggest("fork_cgofst", Parameterisation::Geometry, &known),
            ""
        );
    }

    #[test]
    fn long_keys_are_bounded() {
        let long = "x".repeat(100_000);
        assert_eq!(
            suggest(&long, Parameterisation::Calspan, &["wheelbase"]),
            ""
        );
        assert_eq!(shorten(&long).chars().count(), MAX_ECHO + 1);
    }
}
