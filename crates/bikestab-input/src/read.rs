//! Reading input files with bounded work: only regular files (a folder, a device such as
//! `/dev/zero`, a named pipe or a socket is refused before it is opened, so nothing
//! blocks), at most [`MAX_FILE_BYTES`] (a bicycle file is a few kilobytes), UTF-8 with an
//! optional byte-order mark (which is dropped).

use std::io::Read;
use std::path::Path;

/// The largest input file read, in bytes (1 MiB). Bicycle, rule and criteria files are a
/// few kilobytes; anything larger is refused before it is parsed.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// The UTF-8 byte-order mark, which some Windows editors write at the start of a file.
pub const BOM: char = '\u{feff}';

/// `text` without a leading byte-order mark.
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix(BOM).unwrap_or(text)
}

/// What a path names when it is not a regular file, in words (`None` for a regular file):
/// "a folder", "a named pipe (FIFO)", "a device", "a socket".
pub fn not_regular(meta: &std::fs::Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a folder");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("a named pipe (FIFO)");
        }
        if t.is_char_device() || t.is_block_device() {
            return Some("a device");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

/// Why a file could not be read, as a sentence (without the path).
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The operating system refused.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// Not a regular file.
    #[error("it is {0}; only a regular file is read")]
    NotRegular(&'static str),
    /// Larger than the cap.
    #[error("it is larger than {MAX_FILE_BYTES} bytes (1 MiB), the most an input file may be; a bicycle file is a few kilobytes")]
    TooLarge,
    /// Not UTF-8 text.
    #[error("it is not UTF-8 text (byte {0} is not valid UTF-8)")]
    NotUtf8(usize),
}

impl ReadError {
    /// As an `io::Error` (for errors that carry one), keeping the sentence.
    pub fn into_io(self) -> std::io::Error {
        match self {
            ReadError::Io(e) => e,
            other => std::io::Error::new(std::io::ErrorKind::InvalidData, other.to_string()),
        }
    }
}

/// The bytes of a regular file of at most [`MAX_FILE_BYTES`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, ReadError> {
    // `metadata` follows symlinks and never blocks, unlike opening a FIFO.
    let meta = std::fs::metadata(path)?;
    if let Some(what) = not_regular(&meta) {
        return Err(ReadError::NotRegular(what));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(ReadError::TooLarge);
    }
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // The file may grow after `metadata`: read one byte more than the cap, at most.
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ReadError::TooLarge);
    }
    Ok(bytes)
}

/// The text of a regular UTF-8 file of at most [`MAX_FILE_BYTES`], without a byte-order
/// mark. With `latin1`, bytes that are not UTF-8 are read as Latin-1 (each byte its code
/// point), as JBike6's Windows files are.
pub fn read_text(path: &Path, latin1: bool) -> Result<String, ReadError> {
    let bytes = read_bytes(path)?;
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) if latin1 => e.into_bytes().into_iter().map(char::from).collect(),
        Err(e) => return Err(ReadError::NotUtf8(e.utf8_error().valid_up_to())),
    };
    Ok(match text.strip_prefix(BOM) {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("bikestab-read-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d.join(name)
    }

    #[test]
    fn a_folder_is_refused() {
        let d = tmp("folder.toml");
        std::fs::create_dir_all(&d).unwrap();
        let e = read_text(&d, false).unwrap_err();
        assert!(matches!(e, ReadError::NotRegular("a folder")), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn dev_zero_is_refused_without_reading() {
        let e = read_text(Path::new("/dev/zero"), false).unwrap_err();
        assert!(matches!(e, ReadError::NotRegular("a device")), "{e}");
    }

    #[test]
    fn a_file_over_the_cap_is_refused_and_one_at_the_cap_is_read() {
        let p = tmp("big.toml");
        std::fs::write(&p, vec![b'#'; MAX_FILE_BYTES as usize + 1]).unwrap();
        assert!(matches!(read_text(&p, false), Err(ReadError::TooLarge)));
        std::fs::write(&p, vec![b'#'; MAX_FILE_BYTES as usize]).unwrap();
        assert_eq!(read_text(&p, false).unwrap().len(), MAX_FILE_BYTES as usize);
    }

    #[test]
    fn the_bom_is_dropped_and_latin1_read_when_asked() {
        let p = tmp("bom.txt");
        std::fs::write(&p, b"\xef\xbb\xbfw = 1").unwrap();
        assert_eq!(read_text(&p, false).unwrap(), "w = 1");
        std::fs::write(&p, b"% 90\xb0").unwrap();
        assert!(matches!(read_text(&p, false), Err(ReadError::NotUtf8(4))));
        assert_eq!(read_text(&p, true).unwrap(), "% 90°");
    }
}
