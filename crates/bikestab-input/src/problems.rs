//! Every problem of a file in one run: the readers record each unknown, missing or invalid
//! key here and go on, and report them together ([`InputError::Several`]) before anything
//! is computed from the values.

use crate::bicycle::InputError;

/// Most problems listed in one error; the rest are counted.
pub const MAX_LISTED: usize = 20;

/// The problems found so far in one file.
pub(crate) struct Problems {
    origin: String,
    list: Vec<InputError>,
    more: usize,
}

impl Problems {
    pub(crate) fn new(origin: &str) -> Problems {
        Problems {
            origin: origin.to_string(),
            list: Vec::new(),
            more: 0,
        }
    }

    /// Records `e` (bounded: past [`MAX_LISTED`] only counted).
    pub(crate) fn push(&mut self, e: InputError) {
        if self.list.len() < MAX_LISTED {
            self.list.push(e);
        } else {
            self.more += 1;
        }
    }

    /// The value, or `None` with the error recorded.
    pub(crate) fn take<T>(&mut self, r: Result<T, InputError>) -> Option<T> {
        match r {
            Ok(v) => Some(v),
            Err(e) => {
                self.push(e);
                None
            }
        }
    }

    /// `true` when nothing is wrong so far.
    pub(crate) fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Nothing wrong; the one problem; or all of them.
    pub(crate) fn finish(mut self) -> Result<(), InputError> {
        match self.list.len() {
            0 => Ok(()),
            1 if self.more == 0 => Err(self.list.remove(0)),
            _ => Err(InputError::Several {
                origin: self.origin,
                problems: self.list,
                more: self.more,
            }),
        }
    }
}

/// The problems as lines, each without the file's name (said once, above them); the known
/// keys, which every unknown key's message lists, once at the end.
pub(crate) fn listing(origin: &str, problems: &[InputError], more: usize) -> String {
    let prefix = format!("{origin}: ");
    let mut s = String::new();
    let mut known_keys: Option<&str> = None;
    for e in problems {
        s.push_str("\n  - ");
        if let InputError::UnknownKey {
            key,
            suggestion,
            known,
            ..
        } = e
        {
            s.push_str(&format!("unknown key `{key}`{suggestion}"));
            known_keys.get_or_insert(known);
            continue;
        }
        let text = e.to_string();
        s.push_str(text.strip_prefix(&prefix).unwrap_or(&text));
    }
    if more > 0 {
        s.push_str(&format!("\n  - … and {more} more"));
    }
    if let Some(k) = known_keys {
        s.push_str(&format!("\n  Known keys: name, notes, {k}"));
    }
    s
}
