//! The CLI's errors: one line each, naming the file and, through the library's errors,
//! the position or segment.

use std::path::PathBuf;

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
    /// The arguments do not fit together.
    Usage(String),
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Io {
                path,
                action,
                source,
            } => write!(f, "{action} {}: {source}", path.display()),
            CliError::Motion {
                path: Some(p),
                source,
            } => write!(f, "{}: {source}", p.display()),
            CliError::Motion { path: None, source } => write!(f, "{source}"),
            CliError::Usage(m) => f.write_str(m),
        }
    }
}

impl From<rational_motion::Error> for CliError {
    fn from(source: rational_motion::Error) -> Self {
        CliError::Motion { path: None, source }
    }
}

/// Attaches the input file's path to a library error.
pub(crate) fn in_file(path: &std::path::Path) -> impl Fn(rational_motion::Error) -> CliError + '_ {
    move |source| CliError::Motion {
        path: Some(path.to_path_buf()),
        source,
    }
}
