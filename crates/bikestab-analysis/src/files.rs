//! Writing output files, the same way for every command: never over an existing file
//! without `force`, never over one of the command's own inputs, never one file for two
//! outputs, and whole or not at all (a temporary file in the same folder, renamed into
//! place, removed when the write fails). A path through a symlink writes the link's target
//! and keeps the link.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// Where a command writes, and what it reads.
#[derive(Clone, Debug, Default)]
pub struct WritePlan {
    /// Output files, in order.
    pub outputs: Vec<PathBuf>,
    /// Input files (bicycle and rule files); presets are not files.
    pub inputs: Vec<PathBuf>,
    /// Overwrite existing outputs.
    pub force: bool,
}

fn identity(p: &Path) -> PathBuf {
    // The real file a path names (through symlinks), or the path made absolute.
    std::fs::canonicalize(p).unwrap_or_else(|_| {
        let parent = p
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let parent = std::fs::canonicalize(parent).unwrap_or_else(|_| parent.to_path_buf());
        parent.join(p.file_name().unwrap_or_default())
    })
}

impl WritePlan {
    /// Checks the plan before any work: folders exist, no output is an input, no file is
    /// named twice, nothing is overwritten without `force`.
    pub fn check(&self) -> Result<()> {
        let inputs: Vec<PathBuf> = self
            .inputs
            .iter()
            .filter(|p| p.is_file())
            .map(|p| identity(p))
            .collect();
        let mut seen: Vec<PathBuf> = Vec::new();
        for out in &self.outputs {
            let dir = match out.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            if !dir.is_dir() {
                return Err(Error::File {
                    path: out.display().to_string(),
                    message: format!(
                        "cannot write it: the folder {} does not exist",
                        dir.display()
                    ),
                });
            }
            let id = identity(out);
            if inputs.contains(&id) {
                return Err(Error::File {
                    path: out.display().to_string(),
                    message: "is one of this command's inputs; refusing to write over it (choose another output name)".into(),
                });
            }
            if seen.contains(&id) {
                return Err(Error::File {
                    path: out.display().to_string(),
                    message:
                        "is named for two outputs of one command; give each output its own file"
                            .into(),
                });
            }
            seen.push(id);
            if out.exists() && !self.force {
                return Err(Error::File {
                    path: out.display().to_string(),
                    message: "exists; use --force to overwrite it".into(),
                });
            }
            if out.is_dir() {
                return Err(Error::File {
                    path: out.display().to_string(),
                    message: "is a folder; give a file name".into(),
                });
            }
        }
        Ok(())
    }
}

/// Writes `bytes` to `path` whole: a temporary file beside the target (beside the link's
/// target, for a symlink), renamed into place; the temporary file is removed on failure.
pub fn write_whole(path: &Path, bytes: &[u8]) -> Result<()> {
    let target = match std::fs::read_link(path) {
        Ok(t) if t.is_absolute() => t,
        Ok(t) => path.parent().unwrap_or(Path::new(".")).join(t),
        Err(_) => path.to_path_buf(),
    };
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = target.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let fail = |e: std::io::Error| {
        let _ = std::fs::remove_file(&tmp);
        Error::File {
            path: path.display().to_string(),
            message: format!("cannot write it: {e}"),
        }
    };
    std::fs::write(&tmp, bytes).map_err(fail)?;
    std::fs::rename(&tmp, &target).map_err(fail)
}
