//! Typed errors of the analysis layer.
//!
//! Every message is a sentence a user can act on: it names the option or key, the value as
//! written, the unit and what is allowed. The `Display` of each error includes its cause, so
//! a front end prints it once (`{}`), never as a chain.

use bikestab_input::InputError;
use bikestab_model::model::AnalysisError;
use bikestab_plot::PlotError;

/// Why an analysis could not be done.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A bicycle file or preset could not be loaded.
    #[error("{0}")]
    Input(Box<InputError>),
    /// The model refused or failed.
    #[error("{0}")]
    Model(#[from] AnalysisError),
    /// A quantity could not be read.
    #[error("{0}")]
    Quantity(#[from] bikestab_input::units::QuantityError),
    /// A picture could not be drawn or written.
    #[error("{0}")]
    Plot(#[from] PlotError),
    /// An option of the request is not allowed: `option` names it as the user wrote it.
    #[error("{option} {value}: {reason}")]
    Option {
        /// The option or field (`--speed`, `--points`).
        option: String,
        /// The value as written (quoted when it is text).
        value: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// A request the analysis cannot answer (a model that does not apply, a format a
    /// command does not have).
    #[error("{0}")]
    Unsupported(String),
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    File {
        /// The path.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// Writing the output failed (a closed pipe among them: front ends ignore that one).
    #[error("cannot write the output: {0}")]
    Io(#[source] std::io::Error),
    /// An error with what was being done when it happened.
    #[error("{context}: {source}")]
    Context {
        /// What was being done (`bicycle baseline, model calspan-full`).
        context: String,
        /// The error.
        source: Box<Error>,
    },
}

impl From<InputError> for Error {
    fn from(e: InputError) -> Error {
        Error::Input(Box::new(e))
    }
}

/// The result type of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An option error: `option "value": reason`.
    pub fn option(option: &str, value: &str, reason: impl Into<String>) -> Error {
        Error::Option {
            option: option.to_string(),
            value: format!("\"{value}\""),
            reason: reason.into(),
        }
    }
    /// An option error for a number (written without quotes).
    pub fn option_number(
        option: &str,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Error {
        // A long number is shown compactly (`1e300 s`, not 301 digits and a unit); any
        // other long text is shortened.
        let text = value.to_string();
        let value = if text.chars().count() <= 20 {
            text
        } else {
            let (num, unit) = text.split_once(' ').unwrap_or((&text, ""));
            match num.parse::<f64>() {
                Ok(x) if x.is_finite() => {
                    let x = bikestab_model::calspan::compact(x);
                    if unit.is_empty() {
                        x
                    } else {
                        format!("{x} {}", crate::options::echo(unit))
                    }
                }
                _ => crate::options::echo(&text),
            }
        };
        Error::Option {
            option: option.to_string(),
            value,
            reason: reason.into(),
        }
    }
}

/// Adds context to an error, like `anyhow::Context`, but typed.
pub trait Context<T> {
    /// Wraps the error with `context()`.
    fn context_with(self, context: impl FnOnce() -> String) -> Result<T>;
}

impl<T, E: Into<Error>> Context<T> for std::result::Result<T, E> {
    fn context_with(self, context: impl FnOnce() -> String) -> Result<T> {
        self.map_err(|e| Error::Context {
            context: context(),
            source: Box::new(e.into()),
        })
    }
}
