//! The CLI's errors: one line each, naming the file and, through the library's errors,
//! the position or segment; and the exit statuses.

use std::path::PathBuf;

/// Exit status of a command that failed: bad input, unreadable or unwritable files, options
/// that do not fit together (clap's usage errors use it too).
pub const EXIT_ERROR: u8 = 2;

/// Exit status of `ratmotion check` when the motion does not pass.
pub const EXIT_CHECK_FAILED: u8 = 1;

/// Exit status when standard output was closed early (a pipe into `head`): 128 + SIGPIPE,
/// as a shell reports a command that a closed pipe stopped.
pub const EXIT_BROKEN_PIPE: u8 = 141;

/// A number for a message: six decimals where that reads well, else six significant
/// digits in exponent form (never hundreds of digits).
pub(crate) fn num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x:.6}")
    } else {
        format!("{x:.6e}")
    }
}

/// A number for a summary: [`num`]'s six decimals or six significant digits with the
/// trailing zeros dropped (`57.29578`, `0.002`, `1`, `5e-4`).
pub(crate) fn short(x: f64) -> String {
    let s = num(x);
    let (mantissa, exponent) = s
        .split_once('e')
        .map_or((s.as_str(), None), |(m, e)| (m, Some(e)));
    let mantissa = if mantissa.contains('.') {
        mantissa.trim_end_matches('0').trim_end_matches('.')
    } else {
        mantissa
    };
    match exponent {
        Some(e) => format!("{mantissa}e{e}"),
        None => mantissa.to_string(),
    }
}

/// A number the user gave, for a message: as the library's messages print it
/// ([`rational_motion::poly::Shown`]: the shortest form that reads back, in exponent form
/// where that would run to dozens of digits, `1e-300`, not 300 zeros).
pub(crate) fn given(x: f64) -> String {
    rational_motion::poly::Shown(x).to_string()
}

#[derive(Debug)]
pub(crate) enum CliError {
    /// Reading or writing a file failed.
    Io {
        path: PathBuf,
        action: &'static str,
        source: std::io::Error,
    },
    /// The library refused the data (the message names position or segment).
    Motion {
        path: Option<PathBuf>,
        source: rational_motion::Error,
    },
    /// The arguments do not fit together, or an output would not be finite.
    Usage(String),
    /// A log that did not read (`fit`'s input; the message names the line).
    Log {
        path: PathBuf,
        source: crate::logs::LogError,
    },
    /// Standard output was closed by its reader: the command stops quietly.
    BrokenPipe,
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Io {
                path,
                action,
                source,
            } => write!(f, "{action} {}: {source}", crate::output::display(path)),
            CliError::Motion {
                path: Some(p),
                source,
            } => write!(
                f,
                "{}: {source}{}",
                crate::output::display(p),
                cli_hint(source)
            ),
            CliError::Motion { path: None, source } => write!(f, "{source}{}", cli_hint(source)),
            CliError::Usage(m) => f.write_str(m),
            CliError::Log { path, source } => {
                write!(f, "{}: {source}", crate::output::display(path))
            }
            CliError::BrokenPipe => f.write_str("standard output was closed"),
        }
    }
}

impl From<rational_motion::Error> for CliError {
    fn from(source: rational_motion::Error) -> Self {
        CliError::Motion { path: None, source }
    }
}

/// What the command line adds to a library error: its own command or flag for the advice
/// the library words in its terms.
fn cli_hint(e: &rational_motion::Error) -> &'static str {
    match e {
        rational_motion::Error::PositionsNotMotion => " (`ratmotion fit FILE -o FILE.motion.json`)",
        _ => "",
    }
}

/// Attaches the input file's path to a library error.
pub(crate) fn in_file(path: &std::path::Path) -> impl Fn(rational_motion::Error) -> CliError + '_ {
    move |source| CliError::Motion {
        path: Some(path.to_path_buf()),
        source,
    }
}

/// A value as a message quotes it: whole when short, else its start, an ellipsis and its
/// length (a 200 MB bad string is not echoed whole).
pub(crate) fn shorten(s: &str) -> String {
    const KEEP: usize = 40;
    if s.chars().count() <= 2 * KEEP {
        return s.to_string();
    }
    let start: String = s.chars().take(KEEP).collect();
    format!("{start}… ({} bytes)", s.len())
}

/// "1 position", "2 positions".
pub(crate) fn count(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_are_short_and_never_hundreds_of_digits() {
        for (x, shown) in [
            (0.002, "0.002"),
            (1.0f64.to_degrees(), "57.29578"),
            (1.0, "1"),
            (0.0, "0"),
            (5e-4, "5e-4"),
            (1e-300, "1e-300"),
            (-2.5e7, "-2.5e7"),
        ] {
            assert_eq!(short(x), shown, "{x}");
        }
        for (x, shown) in [
            (1e-300, "1e-300"),
            (0.25, "0.25"),
            (3.0089600086212157e-8, "3.0089600086212157e-8"),
            (f64::NAN, "NaN"),
            (1e9, "1000000000"),
        ] {
            assert_eq!(given(x), shown, "{x}");
        }
    }
}
