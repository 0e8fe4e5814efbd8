//! A zip archive from someone else, checked whole before anything is unpacked and
//! unpacked within the limits.

use std::collections::HashSet;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::central::listed_names;
use crate::error::Error;
use crate::limits::{Limit, Limits};
use crate::names::check_entry_name;

/// What an entry is (symbolic links and special files are refused when the archive is
/// opened, so nothing else remains).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EntryKind {
    File,
    Folder,
}

#[derive(Debug, Clone)]
struct Entry {
    index: usize,
    /// The checked name, without a folder's trailing `/`.
    name: String,
    kind: EntryKind,
}

/// The archive file, counting the bytes read from it: the compressed bytes an entry has
/// consumed so far, against which its unpacked bytes are held (a bomb stops after the
/// ratio floor, not after the ratio times its whole compressed size).
#[derive(Debug)]
struct Counted {
    file: File,
    read: Arc<AtomicU64>,
}

impl Read for Counted {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.file.read(buf)?;
        self.read.fetch_add(n as u64, Ordering::Relaxed);
        Ok(n)
    }
}

impl Seek for Counted {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.file.seek(pos)
    }
}

/// An opened archive whose entries all passed the policy (see the crate documentation).
#[derive(Debug)]
pub struct Archive {
    path: PathBuf,
    zip: zip::ZipArchive<Counted>,
    read: Arc<AtomicU64>,
    entries: Vec<Entry>,
    limits: Limits,
    /// The archive's size on disk: no entry can hold more compressed bytes than this,
    /// whatever it declares.
    archive_len: u64,
    /// Bytes unpacked so far, by [`Archive::read`] and [`Archive::extract`] together.
    unpacked: u64,
}

const S_IFMT: u32 = 0o170000;
const S_IFREG: u32 = 0o100000;
const S_IFDIR: u32 = 0o040000;
const S_IFLNK: u32 = 0o120000;

impl Archive {
    /// Opens `path` and checks every entry: name, type, duplicates, count and the sizes
    /// the entries declare (which are trusted for nothing else).
    pub fn open(path: &Path, limits: &Limits) -> Result<Archive, Error> {
        let io = |source| Error::File {
            path: path.to_owned(),
            source,
        };
        let zip_error = |source| Error::Zip {
            path: path.to_owned(),
            source,
        };
        let meta = std::fs::metadata(path).map_err(io)?;
        if !meta.is_file() {
            // Opening a FIFO would block; a folder is no archive.
            return Err(Error::NotRegular {
                path: path.to_owned(),
                kind: if meta.is_dir() {
                    "a folder"
                } else {
                    "a special file"
                },
            });
        }
        let mut file = File::open(path).map_err(io)?;
        let archive_len = file.metadata().map_err(io)?.len();
        let refuse = |entry: &str, problem: String| Error::Entry {
            archive: path.to_owned(),
            entry: entry.to_owned(),
            problem,
        };
        // The directory as listed, duplicates included (see `central`), bounded first.
        let listed = listed_names(&mut file, archive_len, limits.max_entries).map_err(|p| {
            if p.ends_with(" entries") {
                Error::Limit {
                    path: path.to_owned(),
                    what: format!("the archive holds {p}"),
                    limit: Limit::Entries,
                    value: limits.max_entries,
                }
            } else {
                Error::Zip {
                    path: path.to_owned(),
                    source: zip::result::ZipError::InvalidArchive(p.into()),
                }
            }
        })?;
        let mut distinct = HashSet::new();
        if let Some(twice) = listed.iter().find(|n| !distinct.insert(n.as_slice())) {
            return Err(refuse(
                &String::from_utf8_lossy(twice),
                "the archive holds it twice".into(),
            ));
        }
        let read = Arc::new(AtomicU64::new(0));
        let counted = Counted {
            file,
            read: Arc::clone(&read),
        };
        let mut zip = zip::ZipArchive::new(counted).map_err(zip_error)?;
        let mut entries = Vec::with_capacity(zip.len());
        let mut seen = HashSet::new();
        let mut declared: u64 = 0;
        for index in 0..zip.len() {
            let entry = zip.by_index_raw(index).map_err(zip_error)?;
            let raw = entry.name().to_owned();
            check_entry_name(&raw).map_err(|p| refuse(&raw, p))?;
            let by_name = if raw.ends_with('/') {
                EntryKind::Folder
            } else {
                EntryKind::File
            };
            let kind = match entry.unix_mode().map(|m| m & S_IFMT) {
                None | Some(0) | Some(S_IFREG) => by_name,
                Some(S_IFDIR) => EntryKind::Folder,
                Some(S_IFLNK) => {
                    return Err(refuse(&raw, "it is a symbolic link".into()));
                }
                Some(other) => {
                    return Err(refuse(
                        &raw,
                        format!("it is a special file (mode {other:o}), not a file or folder"),
                    ));
                }
            };
            let name = raw.trim_end_matches('/').to_owned();
            if !seen.insert(name.clone()) {
                return Err(refuse(&raw, "the archive holds it twice".into()));
            }
            declared = declared.saturating_add(entry.size());
            entries.push(Entry { index, name, kind });
        }
        // A file may not also be a folder that other entries are in.
        let files: HashSet<&str> = entries
            .iter()
            .filter(|e| e.kind == EntryKind::File)
            .map(|e| e.name.as_str())
            .collect();
        for e in &entries {
            let mut parent = e.name.as_str();
            while let Some((up, _)) = parent.rsplit_once('/') {
                if files.contains(up) {
                    return Err(refuse(
                        up,
                        format!("it is a file, but \"{}\" is inside it", e.name),
                    ));
                }
                parent = up;
            }
        }
        if declared > limits.max_unpacked_size {
            return Err(Error::Limit {
                path: path.to_owned(),
                what: format!("its entries declare {declared} bytes unpacked"),
                limit: Limit::UnpackedSize,
                value: limits.max_unpacked_size,
            });
        }
        Ok(Archive {
            path: path.to_owned(),
            zip,
            read,
            entries,
            limits: *limits,
            archive_len,
            unpacked: 0,
        })
    }

    /// Where the archive is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The entries in archive order: checked name (a folder's without its `/`) and kind.
    pub fn entries(&self) -> impl Iterator<Item = (&str, EntryKind)> {
        self.entries.iter().map(|e| (e.name.as_str(), e.kind))
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True without entries.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The bytes of the file entry at position `position` of [`Archive::entries`], within
    /// what the limits leave.
    pub fn read(&mut self, position: usize) -> Result<Vec<u8>, Error> {
        let mut bytes = Vec::new();
        self.copy(position, &mut bytes)?;
        Ok(bytes)
    }

    /// Unpacks every entry into the folder `dest` (which should be new and empty: files
    /// are created, never overwritten or followed through a link).
    pub fn extract(&mut self, dest: &Path) -> Result<(), Error> {
        for position in 0..self.entries.len() {
            let target = dest.join(&self.entries[position].name);
            let io = |source| Error::File {
                path: target.clone(),
                source,
            };
            match self.entries[position].kind {
                EntryKind::Folder => std::fs::create_dir_all(&target).map_err(io)?,
                EntryKind::File => {
                    if let Some(parent) = target.parent() {
                        std::fs::create_dir_all(parent).map_err(io)?;
                    }
                    let mut out = OpenOptions::new()
                        .write(true)
                        .create_new(true)
                        .open(&target)
                        .map_err(io)?;
                    self.copy(position, &mut out)?;
                    out.flush().map_err(io)?;
                }
            }
        }
        Ok(())
    }

    /// Streams one entry into `out` through the unpacked-size and ratio caps.
    fn copy(&mut self, position: usize, out: &mut impl Write) -> Result<(), Error> {
        let entry = self.entries[position].clone();
        let problem = |p: String| Error::Entry {
            archive: self.path.clone(),
            entry: entry.name.clone(),
            problem: p,
        };
        if entry.kind == EntryKind::Folder {
            return Err(problem("it is a folder".into()));
        }
        let read_before = self.read.load(Ordering::Relaxed);
        let mut reader = self
            .zip
            .by_index(entry.index)
            .map_err(|source| Error::Zip {
                path: self.path.clone(),
                source,
            })?;
        let limits = self.limits;
        let mut buf = vec![0u8; 64 << 10];
        let mut entry_bytes: u64 = 0;
        loop {
            let n = reader
                .read(&mut buf)
                .map_err(|e| problem(format!("cannot unpack it: {e}")))?;
            if n == 0 {
                break;
            }
            entry_bytes += n as u64;
            self.unpacked += n as u64;
            if self.unpacked > limits.max_unpacked_size {
                return Err(Error::Limit {
                    path: self.path.clone(),
                    what: format!(
                        "the archive unpacks to more than {} bytes (at entry \"{}\")",
                        limits.max_unpacked_size, entry.name
                    ),
                    limit: Limit::UnpackedSize,
                    value: limits.max_unpacked_size,
                });
            }
            // What the entry consumed of the archive so far (its local header included).
            let compressed = (self.read.load(Ordering::Relaxed) - read_before)
                .min(self.archive_len)
                .max(1);
            if entry_bytes > Limits::RATIO_FLOOR
                && entry_bytes > limits.max_ratio.saturating_mul(compressed)
            {
                return Err(Error::Limit {
                    path: self.path.clone(),
                    what: format!(
                        "entry \"{}\" unpacks {entry_bytes} bytes or more from {compressed} compressed",
                        entry.name
                    ),
                    limit: Limit::Ratio,
                    value: limits.max_ratio,
                });
            }
            out.write_all(&buf[..n]).map_err(|source| Error::File {
                path: self.path.clone(),
                source,
            })?;
        }
        Ok(())
    }
}
