//! Writing output files, the same way for every command: never over an existing file
//! without `force`, never over anything but a regular file, never over one of the
//! command's own inputs, never one file for two outputs, and whole or not at all (a
//! temporary file in the same folder, created exclusively under a fresh name, renamed into
//! place, removed when the write fails); the outputs of one command are written together,
//! all or none ([`write_all`]). A path through a symlink writes the link's target and keeps
//! the link.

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
            // Through symlinks: what the write would replace.
            if let Ok(meta) = std::fs::metadata(out) {
                if meta.is_dir() {
                    return Err(Error::File {
                        path: out.display().to_string(),
                        message: "is a folder; give a file name".into(),
                    });
                }
                special(out, &meta)?;
                if !self.force {
                    return Err(Error::File {
                        path: out.display().to_string(),
                        message: "exists; use --force to overwrite it".into(),
                    });
                }
            }
        }
        Ok(())
    }
}

/// Refuses to write over anything but a regular file: a device, a named pipe or a socket
/// stays what it is, `--force` or not (`-o /dev/null --force` must not replace the
/// system's `/dev/null`).
fn special(out: &Path, meta: &std::fs::Metadata) -> Result<()> {
    match bikestab_input::read::not_regular(meta) {
        None => Ok(()),
        Some(what) => Err(Error::File {
            path: out.display().to_string(),
            message: format!(
                "is {what}, not a regular file; bikestab writes only regular files and never replaces anything else, with --force or not"
            ),
        }),
    }
}

/// The most symlinks followed from an output path (as the kernel's own limit, 40).
const MAX_LINKS: usize = 40;

/// The file a path writes: through a chain of symlinks (relative links resolved against
/// the link's folder), at most [`MAX_LINKS`] deep; the path itself when it is no link.
fn link_target(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::read_link(&p) {
            Ok(t) if t.is_absolute() => p = t,
            Ok(t) => p = p.parent().unwrap_or(Path::new(".")).join(t),
            Err(_) => return p,
        }
    }
    p
}

/// Writes `bytes` to `path` whole: a temporary file beside the target (beside the link's
/// target, for a symlink), renamed into place; the temporary file is removed on failure.
pub fn write_whole(path: &Path, bytes: &[u8]) -> Result<()> {
    write_all(&[(path, bytes)])
}

/// The most fresh temporary names tried in one folder.
const MAX_TEMP_TRIES: u64 = 100;

/// A new temporary file beside `target`, created exclusively (`create_new`: an existing
/// file, or a symlink planted under that name, is never opened).
fn temp_beside(target: &Path) -> std::io::Result<(PathBuf, std::fs::File)> {
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    for _ in 0..MAX_TEMP_TRIES {
        let k = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let tmp = target.with_file_name(format!(".{name}.{}.{k}.tmp", std::process::id()));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other(
        "no free temporary file name in its folder",
    ))
}

/// Writes every `(path, bytes)` whole and together: each to a temporary file first, and
/// only when all are written are they renamed into place, so a failure leaves none of
/// them (an output that did not exist before is removed again if a later rename fails).
/// Each target is checked again here (a regular file or absent), since the plan was
/// checked before the work.
pub fn write_all(files: &[(&Path, &[u8])]) -> Result<()> {
    use std::io::Write;
    struct Staged<'a> {
        path: &'a Path,
        target: PathBuf,
        tmp: PathBuf,
        existed: bool,
    }
    let file_error = |path: &Path, e: std::io::Error| Error::File {
        path: path.display().to_string(),
        message: format!("cannot write it: {e}"),
    };
    let mut staged: Vec<Staged> = Vec::with_capacity(files.len());
    let discard = |staged: &[Staged]| {
        for s in staged {
            let _ = std::fs::remove_file(&s.tmp);
        }
    };
    for (path, bytes) in files {
        let target = link_target(path);
        let meta = std::fs::metadata(&target).ok();
        if let Some(m) = &meta {
            let refused = if m.is_dir() {
                Err(Error::File {
                    path: path.display().to_string(),
                    message: "is a folder; give a file name".into(),
                })
            } else {
                special(path, m)
            };
            if let Err(e) = refused {
                discard(&staged);
                return Err(e);
            }
        }
        let written = temp_beside(&target).and_then(|(tmp, mut f)| {
            let r = f
                .write_all(bytes)
                .and_then(|()| f.sync_all())
                .and_then(|()| match &meta {
                    Some(m) => std::fs::set_permissions(&tmp, m.permissions()),
                    None => Ok(()),
                });
            match r {
                Ok(()) => Ok(tmp),
                Err(e) => {
                    let _ = std::fs::remove_file(&tmp);
                    Err(e)
                }
            }
        });
        match written {
            Ok(tmp) => staged.push(Staged {
                path,
                target,
                tmp,
                existed: meta.is_some(),
            }),
            Err(e) => {
                discard(&staged);
                return Err(file_error(path, e));
            }
        }
    }
    for (i, s) in staged.iter().enumerate() {
        if let Err(e) = std::fs::rename(&s.tmp, &s.target) {
            discard(&staged[i..]);
            for done in &staged[..i] {
                if !done.existed {
                    let _ = std::fs::remove_file(&done.target);
                }
            }
            return Err(file_error(s.path, e));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("bikestab-files-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn leftovers(d: &Path) -> Vec<String> {
        std::fs::read_dir(d)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect()
    }

    #[test]
    fn a_failed_write_leaves_no_temporary_file_and_says_why_in_a_sentence() {
        // The target is a folder that is not empty: refused before any write.
        let d = dir("fail");
        let target = d.join("out.svg");
        std::fs::create_dir_all(target.join("inside")).unwrap();
        let e = write_whole(&target, b"<svg/>").unwrap_err().to_string();
        assert!(e.contains("is a folder"), "{e}");
        assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
        // The second of two outputs cannot be written (its folder is gone): neither is.
        let first = d.join("m.csv");
        let second = d.join("gone").join("m.png");
        let e = write_all(&[(&first, b"a,b"), (&second, b"png")])
            .unwrap_err()
            .to_string();
        assert!(e.contains("cannot write it") && e.contains("m.png"), "{e}");
        assert!(!e.contains("Error("), "a debug chain, not a sentence: {e}");
        assert!(!first.exists(), "one output of two was written");
        assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_planted_under_a_temporary_name_is_not_followed() {
        // The names an earlier version used (`.<name>.<pid>.tmp`) and this one's first
        // tries, each a symlink to another file: none is opened, the victim is unchanged.
        let d = dir("planted");
        let victim = d.join("victim.txt");
        std::fs::write(&victim, "someone else's").unwrap();
        let pid = std::process::id();
        std::os::unix::fs::symlink(&victim, d.join(format!(".out.toml.{pid}.tmp"))).unwrap();
        for k in 0..20 {
            std::os::unix::fs::symlink(&victim, d.join(format!(".out.toml.{pid}.{k}.tmp")))
                .unwrap();
        }
        write_whole(&d.join("out.toml"), b"name = \"x\"").unwrap();
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "someone else's");
        assert_eq!(
            std::fs::read_to_string(d.join("out.toml")).unwrap(),
            "name = \"x\""
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_chain_writes_the_final_target_and_keeps_the_links() {
        let d = dir("link");
        let real = d.join("real.csv");
        std::fs::write(&real, "old").unwrap();
        std::os::unix::fs::symlink("real.csv", d.join("one.csv")).unwrap();
        std::os::unix::fs::symlink(d.join("one.csv"), d.join("two.csv")).unwrap();
        write_whole(&d.join("two.csv"), b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&real).unwrap(), "new");
        for l in ["one.csv", "two.csv"] {
            assert!(std::fs::symlink_metadata(d.join(l))
                .unwrap()
                .file_type()
                .is_symlink());
        }
        assert!(leftovers(&d).is_empty());
    }

    #[test]
    fn an_output_may_not_be_an_input_nor_named_twice() {
        let d = dir("plan");
        let input = d.join("bike.toml");
        std::fs::write(&input, "x").unwrap();
        let plan = |outputs: Vec<PathBuf>| WritePlan {
            outputs,
            inputs: vec![input.clone()],
            force: true,
        };
        let e = plan(vec![input.clone()]).check().unwrap_err().to_string();
        assert!(e.contains("inputs"), "{e}");
        let o = d.join("m.svg");
        let e = plan(vec![o.clone(), o]).check().unwrap_err().to_string();
        assert!(e.contains("two outputs"), "{e}");
    }
}
