//! Reading inputs, writing outputs atomically, and parsing comma lists.

use crate::error::CliError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Reads a whole text file.
pub(crate) fn read(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|source| CliError::Io {
        path: path.to_path_buf(),
        action: "cannot read",
        source,
    })
}

/// Writes `contents` to `path` through a temporary file in the same directory and a
/// rename, so that a reader never sees a partial file and a failed run leaves any
/// existing file untouched.
pub(crate) fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), CliError> {
    let io = |action, source| CliError::Io {
        path: path.to_path_buf(),
        action,
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| CliError::Usage(format!("{} is not a file name", path.display())))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io("cannot write", e));
    }
    Ok(())
}

/// Writes to the file (atomically) or to standard output.
pub(crate) fn emit(path: Option<&Path>, contents: &str) -> Result<(), CliError> {
    match path {
        Some(p) => write_atomic(p, contents.as_bytes()),
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(contents.as_bytes())
                .and_then(|()| out.flush())
                .map_err(|source| CliError::Io {
                    path: PathBuf::from("<stdout>"),
                    action: "cannot write",
                    source,
                })
        }
    }
}

fn parse_list<const N: usize>(s: &str, what: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(format!(
            "expected {N} comma-separated numbers for {what}, got {}",
            parts.len()
        ));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(&parts) {
        let v: f64 = p.parse().map_err(|_| format!("`{p}` is not a number"))?;
        if !v.is_finite() {
            return Err(format!("`{p}` is not a finite number"));
        }
        *o = v;
    }
    Ok(out)
}

/// `x,y,z`.
pub(crate) fn parse_point(s: &str) -> Result<[f64; 3], String> {
    parse_list(s, "a point (x,y,z)")
}

/// `x0,y0,z0,x1,y1,z1`.
pub(crate) fn parse_box(s: &str) -> Result<[f64; 6], String> {
    parse_list(s, "a box (x0,y0,z0,x1,y1,z1)")
}
