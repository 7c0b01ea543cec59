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

    /// `true` when a recorded problem reads `text`.
    pub(crate) fn mentions(&self, text: &str) -> bool {
        self.list.iter().any(|e| e.to_string() == text)
    }

    /// Nothing wrong; the one problem; or all of them.
    pub(crate) fn finish(self) -> Result<(), InputError> {
        if self.is_empty() {
            Ok(())
        } else {
            Err(self.into_error())
        }
    }

    /// The one problem, or all of them (for a list that is not empty).
    pub(crate) fn into_error(mut self) -> InputError {
        if self.list.len() == 1 && self.more == 0 {
            self.list.remove(0)
        } else {
            InputError::Several {
                origin: self.origin,
                problems: self.list,
                more: self.more,
            }
        }
    }
}

/// The problems as lines, each without the file's name (said once, above them); the known
/// keys of a section, which every unknown key's message lists, only the first time.
pub(crate) fn listing(origin: &str, problems: &[InputError], more: usize) -> String {
    let prefix = format!("{origin}: ");
    let mut s = String::new();
    let mut lists_said: Vec<&str> = Vec::new();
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
            if !lists_said.contains(&known.as_str()) {
                s.push_str(&format!(". Known keys: {known}"));
                lists_said.push(known);
            }
            continue;
        }
        let text = e.to_string();
        s.push_str(text.strip_prefix(&prefix).unwrap_or(&text));
    }
    if more > 0 {
        s.push_str(&format!("\n  - … and {more} more"));
    }
    s
}
