//! Reading an input file safely: only regular files (a named pipe, a device such as
//! `/dev/zero`, a socket or a directory is refused before it is opened, so nothing blocks or
//! reads without end), and at most a stated number of bytes. Shared by every reader of the
//! simulator (RAO files here; scenario, parameter and motion-record files in gw-scenario).

use std::io::Read;
use std::path::Path;

/// Largest scenario or parameter file (TOML) [bytes]: 4 MiB, a thousand times the built-in
/// parameter file.
pub const MAX_TOML_BYTES: u64 = 4 << 20;
/// Largest RAO file (CSV, WAMIT `.4`, Capytaine NetCDF) [bytes]: 256 MiB, far above a
/// fine Capytaine grid (200 frequencies × 72 headings × 6 DOF with all coefficients is a few
/// tens of MB).
pub const MAX_RAO_BYTES: u64 = 256 << 20;
/// Largest motion record [bytes]: 1 GiB, a 24-hour record at 100 Hz with 13 columns.
pub const MAX_RECORD_BYTES: u64 = 1 << 30;

/// Why an input file was not read.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The path does not resolve (missing, a dangling or looping symbolic link, no
    /// permission): the operating system's reason.
    #[error("cannot read: {0}")]
    Io(#[from] std::io::Error),
    /// The path is not a regular file.
    #[error("is {0}, not a regular file")]
    NotRegular(&'static str),
    /// The file is larger than the limit for its kind.
    #[error("is {size} bytes, more than the {limit} bytes accepted for {what}")]
    TooLarge {
        /// Size of the file (or bytes read when it grew) [bytes].
        size: u64,
        /// The limit [bytes].
        limit: u64,
        /// Which kind of file.
        what: &'static str,
    },
    /// The file is not UTF-8 text.
    #[error("line {line}: byte {byte} is not UTF-8 text (expected a text file in UTF-8)")]
    NotUtf8 {
        /// 1-based line of the first invalid byte.
        line: usize,
        /// 0-based offset of the first invalid byte in the file.
        byte: usize,
    },
}

fn kind(ft: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a named pipe";
        }
        if ft.is_char_device() {
            return "a character device";
        }
        if ft.is_block_device() {
            return "a block device";
        }
        if ft.is_socket() {
            return "a socket";
        }
    }
    if ft.is_dir() {
        "a directory"
    } else {
        "a special file"
    }
}

/// Checks that `path` resolves to a regular file (following symbolic links), without opening
/// it; the error says what it is instead.
pub fn check_regular(path: &Path) -> Result<u64, InputError> {
    let md = std::fs::metadata(path)?;
    if !md.is_file() {
        return Err(InputError::NotRegular(kind(md.file_type())));
    }
    Ok(md.len())
}

/// Reads the regular file `path`, at most `limit` bytes (`what` names the kind of file in
/// the error).
pub fn read_capped(path: &Path, limit: u64, what: &'static str) -> Result<Vec<u8>, InputError> {
    let size = check_regular(path)?;
    if size > limit {
        return Err(InputError::TooLarge { size, limit, what });
    }
    let f = std::fs::File::open(path)?;
    // the file may have been swapped since the check: look at what was opened
    let md = f.metadata()?;
    if !md.is_file() {
        return Err(InputError::NotRegular(kind(md.file_type())));
    }
    let mut buf = Vec::with_capacity(md.len().min(limit) as usize);
    f.take(limit + 1).read_to_end(&mut buf)?;
    if buf.len() as u64 > limit {
        return Err(InputError::TooLarge {
            size: buf.len() as u64,
            limit,
            what,
        });
    }
    Ok(buf)
}

/// The crate's error for input file `file`: an I/O error as [`crate::SeaError::Io`], a
/// refusal (not a regular file, too large, not UTF-8) as [`crate::SeaError::Input`].
pub fn sea_error(file: &str, e: InputError) -> crate::SeaError {
    match e {
        InputError::Io(source) => crate::SeaError::Io {
            file: file.into(),
            source,
        },
        source => crate::SeaError::Input {
            file: file.into(),
            source,
        },
    }
}

/// UTF-8 text from `bytes`, or the line and offset of the first byte that is not.
pub fn utf8(bytes: Vec<u8>) -> Result<String, InputError> {
    String::from_utf8(bytes).map_err(|e| {
        let byte = e.utf8_error().valid_up_to();
        let b = e.as_bytes();
        let line = b[..byte].iter().filter(|&&c| c == b'\n').count() + 1;
        InputError::NotUtf8 { line, byte }
    })
}

/// Reads the regular file `path` as UTF-8 text of at most `limit` bytes.
pub fn read_text(path: &Path, limit: u64, what: &'static str) -> Result<String, InputError> {
    utf8(read_capped(path, limit, what)?)
}
