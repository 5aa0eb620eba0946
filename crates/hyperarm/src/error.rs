//! The one error type of the core. Every variant names the field, the value and
//! the rule or bound it broke, so a message can be shown to a user as it is.

/// Result alias of the core.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in the core.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter breaks a rule ("segments must be >= 1, got 0").
    #[error("{field} must be {rule}, got {value}")]
    InvalidParameter {
        /// Dotted name of the parameter, e.g. `segments[2].link_length`.
        field: String,
        /// The offending value, as text.
        value: String,
        /// The rule it breaks, e.g. `>= 1`.
        rule: String,
    },
    /// An input holds NaN or an infinity.
    #[error("{field}[{index}] must be finite, got {value}")]
    NonFinite {
        /// Name of the input.
        field: String,
        /// Flat index of the first bad entry.
        index: usize,
        /// The bad entry.
        value: f64,
    },
    /// An input has the wrong number of entries or the wrong shape.
    #[error("{field}: expected {expected}, got {actual}")]
    ShapeMismatch {
        /// Name of the input.
        field: String,
        /// What was expected, e.g. `10 values (2N, N = 5)`.
        expected: String,
        /// What was given.
        actual: String,
    },
    /// A joint angle lies outside its limit.
    #[error("{field} = {} rad is outside the joint limit [{}, {}] rad", short(*.value), short(*.lower), short(*.upper))]
    JointLimit {
        /// Name of the joint angle, e.g. `theta[2][1]`.
        field: String,
        /// The angle (rad).
        value: f64,
        /// Lower bound (rad).
        lower: f64,
        /// Upper bound (rad).
        upper: f64,
    },
    /// A long call was stopped from outside (an interrupt) before its work
    /// was done.
    #[error("interrupted after {nodes_done} of {nodes} nodes")]
    Interrupted {
        /// Nodes completed before the stop.
        nodes_done: usize,
        /// Nodes asked for.
        nodes: usize,
    },
    /// A wall-clock budget ran out before the work was done.
    #[error("{field} exceeded: {elapsed:.3e} s elapsed > {field} = {limit} s, after {nodes_done} of {nodes} nodes")]
    TimeLimit {
        /// Name of the budget, e.g. `time_limit`.
        field: String,
        /// The budget (s).
        limit: f64,
        /// Wall-clock time spent when the budget was found exceeded (s).
        elapsed: f64,
        /// Nodes completed before it ran out.
        nodes_done: usize,
        /// Nodes asked for.
        nodes: usize,
    },
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What the operating system said.
        message: String,
    },
}

/// A float as text, in exponent form when very large or very small (`1.8e308`
/// rather than 309 digits).
pub fn short(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-6..1e16).contains(&a) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// A value as an error message shows it: a float in [`short`] form, anything
/// else as it displays.
pub trait Shown {
    /// The text of the value.
    fn shown(&self) -> String;
}

impl Shown for f64 {
    fn shown(&self) -> String {
        short(*self)
    }
}

impl Shown for &f64 {
    fn shown(&self) -> String {
        short(**self)
    }
}

macro_rules! shown_as_displayed {
    ($($t:ty),*) => {
        $(impl Shown for $t {
            fn shown(&self) -> String {
                self.to_string()
            }
        })*
    };
}
shown_as_displayed!(usize, u64, u32, i64, i32, bool, &str, String, &String);

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(field: impl Into<String>, value: impl Shown, rule: impl Into<String>) -> Self {
        Error::InvalidParameter {
            field: field.into(),
            value: value.shown(),
            rule: rule.into(),
        }
    }

    /// Shorthand for [`Error::ShapeMismatch`].
    pub fn shape(
        field: impl Into<String>,
        expected: impl Into<String>,
        actual: impl Into<String>,
    ) -> Self {
        Error::ShapeMismatch {
            field: field.into(),
            expected: expected.into(),
            actual: actual.into(),
        }
    }
}

impl Error {
    /// The same error about another input: a field named `from`, or
    /// starting with it (`theta[2][1]`), is renamed `to` (`start[2][1]`).
    pub fn renamed(self, from: &str, to: &str) -> Error {
        self.map_field(|field| match field.strip_prefix(from) {
            Some(rest) => format!("{to}{rest}"),
            None => field,
        })
    }

    /// The same error with its field name mapped by `f` (the names a caller
    /// shows its users).
    pub fn map_field(self, f: impl FnOnce(String) -> String) -> Error {
        match self {
            Error::InvalidParameter { field, value, rule } => Error::InvalidParameter {
                field: f(field),
                value,
                rule,
            },
            Error::NonFinite {
                field,
                index,
                value,
            } => Error::NonFinite {
                field: f(field),
                index,
                value,
            },
            Error::ShapeMismatch {
                field,
                expected,
                actual,
            } => Error::ShapeMismatch {
                field: f(field),
                expected,
                actual,
            },
            Error::JointLimit {
                field,
                value,
                lower,
                upper,
            } => Error::JointLimit {
                field: f(field),
                value,
                lower,
                upper,
            },
            Error::TimeLimit {
                field,
                limit,
                elapsed,
                nodes_done,
                nodes,
            } => Error::TimeLimit {
                field: f(field),
                limit,
                elapsed,
                nodes_done,
                nodes,
            },
            other => other,
        }
    }
}

/// Checks that every entry of `values` is finite.
pub fn check_finite(field: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite {
            field: field.to_string(),
            index,
            value: values[index],
        }),
    }
}

/// Checks that `values` has `expected` entries and that they are finite.
pub fn check_vector(field: &str, values: &[f64], expected: usize, what: &str) -> Result<()> {
    if values.len() != expected {
        return Err(Error::shape(
            field,
            format!("{expected} values ({what})"),
            format!("{}", values.len()),
        ));
    }
    check_finite(field, values)
}
