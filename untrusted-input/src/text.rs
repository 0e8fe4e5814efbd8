//! Reading a whole file that someone else named or shipped: only a regular file, only up
//! to a size checked before reading (and enforced while reading, should it grow).

use std::fs::File;
use std::io::Read;
use std::path::Path;

use crate::error::Error;
use crate::limits::Limit;

/// What a file that is not a regular one is, for the message.
#[cfg(unix)]
fn kind(file_type: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if file_type.is_dir() {
        "a folder"
    } else if file_type.is_fifo() {
        "a FIFO"
    } else if file_type.is_char_device() || file_type.is_block_device() {
        "a device"
    } else if file_type.is_socket() {
        "a socket"
    } else {
        "not a file"
    }
}

/// What a file that is not a regular one is, for the message (Windows and others: only
/// folders and links are told apart; the controller FMU's model-file check runs there too).
#[cfg(not(unix))]
fn kind(file_type: std::fs::FileType) -> &'static str {
    if file_type.is_dir() {
        "a folder"
    } else if file_type.is_symlink() {
        "a link"
    } else {
        "not a file"
    }
}

/// The regular file `path`, opened for reading, and its size, refused if it holds more than
/// `max_bytes` ([`Limit::TextSize`] in the message). The type is checked before the file is
/// opened, since opening a FIFO blocks until someone writes to it, and the opened file is
/// checked again. A reader that streams the file should read it through
/// `take(max_bytes + 1)`, should it grow.
pub fn open_regular(path: &Path, max_bytes: u64) -> Result<(File, u64), Error> {
    let io = |source| Error::File {
        path: path.to_owned(),
        source,
    };
    let check = |meta: std::fs::Metadata| -> Result<u64, Error> {
        if !meta.is_file() {
            return Err(Error::NotRegular {
                path: path.to_owned(),
                kind: kind(meta.file_type()),
            });
        }
        if meta.len() > max_bytes {
            return Err(too_large(path, meta.len(), max_bytes));
        }
        Ok(meta.len())
    };
    check(std::fs::metadata(path).map_err(io)?)?;
    let file = File::open(path).map_err(io)?;
    let len = check(file.metadata().map_err(io)?)?;
    Ok((file, len))
}

/// The bytes of the regular file `path`, refused if it holds more than `max_bytes`
/// ([`Limit::TextSize`] in the message): [`open_regular`], then read through a cap.
pub fn read_regular(path: &Path, max_bytes: u64) -> Result<Vec<u8>, Error> {
    let (file, len) = open_regular(path, max_bytes)?;
    // The capacity is the size the system reports, already checked against the cap.
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|source| Error::File {
            path: path.to_owned(),
            source,
        })?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(path, bytes.len() as u64, max_bytes));
    }
    Ok(bytes)
}

/// The error of a file past the cap `max_bytes`, of which `size` bytes or more were seen
/// ([`Limit::TextSize`] in the message).
pub fn too_large(path: &Path, size: u64, max_bytes: u64) -> Error {
    Error::Limit {
        path: path.to_owned(),
        what: format!("the file holds {size} bytes or more"),
        limit: Limit::TextSize,
        value: max_bytes,
    }
}

/// [`read_regular`] as UTF-8 text.
pub fn read_text(path: &Path, max_bytes: u64) -> Result<String, Error> {
    String::from_utf8(read_regular(path, max_bytes)?).map_err(|_| Error::NotUtf8 {
        path: path.to_owned(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_below_the_cap_are_read() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("a.txt");
        std::fs::write(&f, "hello").unwrap();
        assert_eq!(read_text(&f, 5).unwrap(), "hello");
        let err = read_text(&f, 4).unwrap_err().to_string();
        assert!(
            err.contains("holds 5 bytes") && err.contains("max-text-size limit of 4 bytes"),
            "{err}"
        );
        assert!(err.contains("--max-text-size"), "{err}");
        let err = read_text(dir.path(), 100).unwrap_err().to_string();
        assert!(err.ends_with("is a folder, not a regular file"), "{err}");
        let err = read_regular(Path::new("/dev/zero"), 100)
            .unwrap_err()
            .to_string();
        assert!(err.contains("is a device"), "{err}");
        std::fs::write(&f, [0xff, 0xfe]).unwrap();
        assert!(
            read_text(&f, 100)
                .unwrap_err()
                .to_string()
                .contains("not UTF-8")
        );
    }
}
