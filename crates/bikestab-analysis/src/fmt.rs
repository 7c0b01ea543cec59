//! Number formatting for tables and CSV: significant digits for people, shortest
//! round-trip decimals for machines.

/// Significant-digit formatting for tables: `sig(0.0123456, 4)` = `0.01235`; "—" for a
/// non-finite number (never printed as a result: the analyses refuse them first).
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..=7).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1), x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

/// An optional number, or "—".
pub fn opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map(f).unwrap_or_else(|| "—".into())
}

/// A number without trailing zeros (`12`, `0.5`).
pub fn trim(x: f64) -> String {
    format!("{x}")
}

/// Appends the shortest decimal that reads back as `x` (zmij, shortest round trip; `1`, not `1.0`; `1e-7`
/// written out as `1e-7`). A non-finite number is written as nothing (an empty CSV cell).
pub fn push_num(out: &mut String, x: f64) {
    let mut buf = zmij::Buffer::new();
    out.push_str(digits(&mut buf, x));
}

/// [`push_num`] into bytes (the CSV rows of a sweep, written straight to their writer).
#[inline]
pub fn push_num_bytes(out: &mut Vec<u8>, x: f64) {
    let mut buf = zmij::Buffer::new();
    out.extend_from_slice(digits(&mut buf, x).as_bytes());
}

/// The digits of [`push_num`], formatted in `buf`.
#[inline]
fn digits(buf: &mut zmij::Buffer, x: f64) -> &str {
    if !x.is_finite() {
        return "";
    }
    if x == 0.0 {
        // The imaginary part of every real root: the commonest number of a sweep.
        return if x.is_sign_negative() { "-0" } else { "0" };
    }
    let s = buf.format_finite(x);
    s.strip_suffix(".0").unwrap_or(s)
}

/// The shortest round-trip decimal of `x`, as a string.
pub fn num(x: f64) -> String {
    let mut s = String::new();
    push_num(&mut s, x);
    s
}

/// An optional number as a CSV cell (empty when absent).
pub fn opt_num(x: Option<f64>) -> String {
    x.map(num).unwrap_or_default()
}

/// A CSV field, quoted when it needs to be (RFC 4180).
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A comfy-table with the project's style.
pub fn table(header: Vec<String>) -> comfy_table::Table {
    let mut t = comfy_table::Table::new();
    t.load_style(comfy_table::presets::UTF8_FULL_CONDENSED)
        .set_content_arrangement(comfy_table::ContentArrangement::Disabled)
        .set_header(header);
    t
}

/// `note: …` lines, one per note.
pub fn notes_text(notes: &[String]) -> String {
    notes.iter().map(|n| format!("note: {n}\n")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_shortest_round_trip() {
        // Every value reads back to the same double, and exact inputs print as written.
        let mut x = 1.0e-300f64;
        let mut k = 0u64;
        while x < 1e300 {
            for v in [x, -x, x * 1.000_000_1, 1.0 / x] {
                let s = num(v);
                assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
            }
            x *= 1.37;
            k += 1;
        }
        assert!(k > 1000);
        for (v, s) in [
            (1.0, "1"),
            (0.5, "0.5"),
            (12.0, "12"),
            (0.44704, "0.44704"),
            (0.0, "0"),
            (3.0, "3"),
        ] {
            assert_eq!(num(v), s);
        }
        assert_eq!(num(f64::NAN), "");
        assert_eq!(num(5e-324).parse::<f64>().unwrap(), 5e-324);
    }
}
