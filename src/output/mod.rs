//! Outputs: result files written so that nothing already written is lost or half-overwritten.
//!
//! - [`summary`] writes `summary.json`;
//! - [`designs_csv`] writes `designs.csv`;
//! - [`simulation`]: `simulate`'s `summary.json`.

pub mod designs_csv;
pub mod simulation;
pub mod summary;

use std::io::Write;
use std::path::{Path, PathBuf};

/// Errors of the output layer.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file or folder could not be written.
    #[error("{path}: cannot write: {source}")]
    Io {
        /// The path.
        path: String,
        /// Cause.
        source: std::io::Error,
    },
    /// A value could not be serialised.
    #[error("{path}: cannot serialise: {message}")]
    Serialize {
        /// The path.
        path: String,
        /// Cause.
        message: String,
    },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Writes `bytes` to `path` atomically: to a temporary file in the same folder, flushed to
/// disk, then renamed over `path`. A crash leaves either the old file or the new one, never a
/// half-written one. Creates the parent folder if needed.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(io_err(&dir))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io_err(path))
}

/// Serialises `value` as pretty JSON (fields in declaration order, so the bytes are stable)
/// and writes it atomically.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|e| OutputError::Serialize {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    text.push('\n');
    atomic_write(path, text.as_bytes())
}

/// Writes the files of a run into `dir`: `summary.json` and `designs.csv`, each atomically.
/// Returns the paths written.
pub fn write_run(
    dir: &Path,
    study: &crate::study::Study,
    result: &crate::run::RunResult,
) -> Result<Vec<PathBuf>, OutputError> {
    let summary_path = dir.join("summary.json");
    write_json(&summary_path, &summary::Summary::new(study, result))?;
    let designs_path = dir.join("designs.csv");
    let bytes = designs_csv::to_bytes(&result.screening).map_err(|e| OutputError::Serialize {
        path: designs_path.display().to_string(),
        message: e.to_string(),
    })?;
    atomic_write(&designs_path, &bytes)?;
    Ok(vec![summary_path, designs_path])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("motorsizer-aw-{}", std::process::id()));
        let p = dir.join("sub/x.txt");
        atomic_write(&p, b"one").unwrap();
        atomic_write(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let leftovers: Vec<_> = std::fs::read_dir(p.parent().unwrap())
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
