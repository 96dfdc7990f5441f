//! Tolerant linear scan of an MCAP file, complete or cut short.
//!
//! Independent readers open a file through its summary (at the end), which a
//! killed run never wrote. This scan walks the data section from the start
//! instead: top-level records one by one, and each chunk only once it is
//! complete and all its records decode (its CRC is checked by the MCAP
//! chunk reader), so a chunk cut by the end of the file is dropped whole.
//! The scan stops at the first record that cannot be read; everything
//! before it is delivered. A record of unknown opcode counts as unreadable:
//! MCAP lets readers skip those, but frostrock writes none, so one is a
//! damaged opcode, and skipping it (a chunk whose opcode byte was hit) would
//! drop a node from the middle of the log instead of giving a prefix.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use super::LogError;

/// Largest record or uncompressed chunk believed, in bytes (a chunk only
/// exceeds the writer's 1 MiB target when one message does).
const MAX_RECORD_BYTES: usize = 2 << 30;
/// Largest zstd expansion ratio: a 128 KiB block stored as one RLE byte plus
/// a 3-byte block header (RFC 8878, section 3.1.1.2).
const MAX_ZSTD_RATIO: usize = 32 * 1024;

/// How a scan ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanEnd {
    /// The file has its footer and end magic (it was finished).
    pub complete: bool,
    /// The scan stopped at a record it could not read (truncation or damage).
    pub stopped_early: bool,
}

/// Calls `visit` on every readable record of the file at `path`, in file
/// order: header, metadata, attachments, and the schema, channel and message
/// records from inside complete chunks (chunk records themselves are not
/// passed on). A file that does not start with the MCAP magic is
/// [`LogError::NotMcap`].
///
/// The file is streamed: memory holds one record or chunk at a time. Each
/// chunk is decompressed whole and its CRC checked before any of its
/// records is passed on. No record or chunk may claim more than
/// `min(2 GiB, 32768 · file size)` bytes (no file can expand further), so a
/// damaged length field cannot make the reader allocate without bound.
pub fn scan(
    path: &Path,
    mut visit: impl FnMut(&Record<'_>) -> Result<(), LogError>,
) -> Result<ScanEnd, LogError> {
    scan_while(path, |r| visit(r).map(|()| true))
}

/// The file's header record, if its first record is one.
pub fn header(path: &Path) -> Result<Option<mcap::records::Header>, LogError> {
    let mut found = None;
    scan_while(path, |r| {
        if let Record::Header(h) = r {
            found = Some(h.clone());
        }
        Ok(false)
    })?;
    Ok(found)
}

/// [`scan`], stopping after the first record for which `visit` returns
/// `Ok(false)`.
fn scan_while(
    path: &Path,
    mut visit: impl FnMut(&Record<'_>) -> Result<bool, LogError>,
) -> Result<ScanEnd, LogError> {
    let io = |e| LogError::io(path, e);
    let mut file = File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    let mut magic = [0u8; 8];
    if len < magic.len() as u64 || file.read_exact(&mut magic).is_err() || magic != mcap::MAGIC {
        return Err(LogError::NotMcap {
            path: path.to_path_buf(),
        });
    }
    let limit = usize::try_from(len)
        .unwrap_or(usize::MAX)
        .saturating_mul(MAX_ZSTD_RATIO)
        .min(MAX_RECORD_BYTES);
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_skip_start_magic(true)
            .with_skip_end_magic(true)
            .with_prevalidate_chunk_crcs(true)
            .with_record_length_limit(limit),
    );
    let mut footer = false;
    let mut stopped_early = false;
    while let Some(event) = reader.next_event() {
        match event {
            Ok(LinearReadEvent::ReadRequest(need)) => {
                let n = read_some(&mut file, reader.insert(need)).map_err(io)?;
                reader.notify_read(n);
            }
            Ok(LinearReadEvent::Record { data, opcode }) => {
                let record = match mcap::parse_record(opcode, data) {
                    Ok(Record::Unknown { .. }) | Err(_) => {
                        stopped_early = true;
                        break;
                    }
                    Ok(r) => r,
                };
                if matches!(record, Record::Chunk { .. }) {
                    continue;
                }
                footer |= matches!(record, Record::Footer(_));
                if !visit(&record)? {
                    break;
                }
            }
            Err(_) => {
                stopped_early = true;
                break;
            }
        }
    }
    let complete = footer && !stopped_early && ends_with_magic(&mut file, len);
    Ok(ScanEnd {
        complete,
        stopped_early,
    })
}

/// Reads up to `buf.len()` bytes, retrying on interruption; 0 at the end.
fn read_some(file: &mut File, buf: &mut [u8]) -> std::io::Result<usize> {
    loop {
        match file.read(buf) {
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            r => return r,
        }
    }
}

/// Whether the file's last 8 bytes are the MCAP magic.
fn ends_with_magic(file: &mut File, len: u64) -> bool {
    let mut tail = [0u8; 8];
    len >= 16
        && file.seek(SeekFrom::Start(len - 8)).is_ok()
        && file.read_exact(&mut tail).is_ok()
        && tail == mcap::MAGIC
}
