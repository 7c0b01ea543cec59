//! The seeded mutator shared by the fuzz harnesses (`bikestab-input/tests/fuzz.rs`,
//! `bikestab-analysis/tests/fuzz_criteria.rs`): no dependency, the same sequence on every
//! machine, so a failure found in CI reproduces from its seed.
#![allow(dead_code)]

/// xorshift64*: a small, fixed generator (no dependency, same sequence on every machine).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Fragments a mutation splices in: what broke parsers before (extreme numbers, units with
/// large powers, YAML anchors and aliases, a BOM, quotes, brackets).
pub const TOKENS: &[&str] = &[
    "1e308",
    "-1e308",
    "1e-308",
    "2.2250738585072014e-308",
    "nan",
    "inf",
    "0",
    "-0",
    "1e30",
    " m",
    " mm",
    " kg*m^2",
    " mph",
    "*s^4",
    "^-4",
    "/s",
    "\u{feff}",
    "&a ",
    "*a",
    "[",
    "]",
    "{",
    "\"",
    "'",
    "=",
    ":",
    "\n",
    "+/-",
    ";",
    "...",
    "%",
    "#",
    "plausibility = \"off\"\n",
    "parameterization = \"geometry\"\n",
    "[rider]\n",
];

pub fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut bytes: Vec<u8> = text.as_bytes().to_vec();
    for _ in 0..1 + rng.below(6) {
        let at = rng.below(bytes.len() + 1);
        match rng.below(6) {
            5 => {
                // A long run (long keys, values and lines: messages must stay short).
                let t = TOKENS[rng.below(TOKENS.len())];
                let n = 1 + rng.below(20_000);
                let run = t.repeat(n).into_bytes();
                bytes.splice(at..at, run);
            }
            0 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                bytes.splice(at..at, t.iter().copied());
            }
            1 if !bytes.is_empty() => {
                let end = (at + 1 + rng.below(16)).min(bytes.len());
                let at = at.min(end);
                bytes.drain(at..end);
            }
            2 if !bytes.is_empty() => {
                let i = at.min(bytes.len() - 1);
                bytes[i] = (rng.next() & 0x7f) as u8;
            }
            3 => {
                // Duplicate a line (keys given twice, long files).
                let s = String::from_utf8_lossy(&bytes).into_owned();
                let lines: Vec<&str> = s.lines().collect();
                if !lines.is_empty() {
                    let l = lines[rng.below(lines.len())].to_string();
                    bytes.splice(at..at, (l + "\n").into_bytes());
                }
            }
            _ => {
                // Replace a digit by an extreme number.
                let at = at.min(bytes.len());
                if let Some(p) = bytes[..at].iter().rposition(|c| c.is_ascii_digit()) {
                    let t = TOKENS[rng.below(4)];
                    bytes.splice(p..p + 1, t.bytes());
                }
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}
