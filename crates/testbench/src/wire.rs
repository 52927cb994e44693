//! Byte-level building blocks of the test bench's frames: byte order and real type, chosen
//! per connection (a PLC usually speaks big-endian, IEC 61131 `REAL` = f32 or `LREAL` = f64).

use std::io::{self, Read, Write};

/// Byte order of integers and reals in a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ByteOrder {
    /// Most significant byte first (network order; the default).
    Big,
    /// Least significant byte first.
    Little,
}

/// Width of the reals in a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Real {
    /// IEEE 754 single precision (IEC 61131 `REAL`).
    F32,
    /// IEEE 754 double precision (IEC 61131 `LREAL`; the default).
    F64,
}

/// The encoding of a connection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Encoding {
    /// Byte order.
    pub order: ByteOrder,
    /// Real width.
    pub real: Real,
}

impl Default for Encoding {
    fn default() -> Self {
        Encoding {
            order: ByteOrder::Big,
            real: Real::F64,
        }
    }
}

impl Encoding {
    /// Bytes of one real.
    pub fn real_size(&self) -> usize {
        match self.real {
            Real::F32 => 4,
            Real::F64 => 8,
        }
    }

    /// Appends a 32-bit signed integer.
    pub fn put_i32(&self, out: &mut Vec<u8>, v: i32) {
        match self.order {
            ByteOrder::Big => out.extend_from_slice(&v.to_be_bytes()),
            ByteOrder::Little => out.extend_from_slice(&v.to_le_bytes()),
        }
    }

    /// Appends a 32-bit unsigned integer.
    pub fn put_u32(&self, out: &mut Vec<u8>, v: u32) {
        match self.order {
            ByteOrder::Big => out.extend_from_slice(&v.to_be_bytes()),
            ByteOrder::Little => out.extend_from_slice(&v.to_le_bytes()),
        }
    }

    /// Appends a real.
    pub fn put_real(&self, out: &mut Vec<u8>, v: f64) {
        match (self.real, self.order) {
            (Real::F64, ByteOrder::Big) => out.extend_from_slice(&v.to_be_bytes()),
            (Real::F64, ByteOrder::Little) => out.extend_from_slice(&v.to_le_bytes()),
            (Real::F32, ByteOrder::Big) => out.extend_from_slice(&(v as f32).to_be_bytes()),
            (Real::F32, ByteOrder::Little) => out.extend_from_slice(&(v as f32).to_le_bytes()),
        }
    }

    /// Reads a 32-bit signed integer at `b[at..]`.
    pub fn get_i32(&self, b: &[u8], at: usize) -> i32 {
        let a: [u8; 4] = b[at..at + 4].try_into().expect("4 bytes");
        match self.order {
            ByteOrder::Big => i32::from_be_bytes(a),
            ByteOrder::Little => i32::from_le_bytes(a),
        }
    }

    /// Reads a 32-bit unsigned integer at `b[at..]`.
    pub fn get_u32(&self, b: &[u8], at: usize) -> u32 {
        let a: [u8; 4] = b[at..at + 4].try_into().expect("4 bytes");
        match self.order {
            ByteOrder::Big => u32::from_be_bytes(a),
            ByteOrder::Little => u32::from_le_bytes(a),
        }
    }

    /// Reads a real at `b[at..]`.
    pub fn get_real(&self, b: &[u8], at: usize) -> f64 {
        match self.real {
            Real::F64 => {
                let a: [u8; 8] = b[at..at + 8].try_into().expect("8 bytes");
                match self.order {
                    ByteOrder::Big => f64::from_be_bytes(a),
                    ByteOrder::Little => f64::from_le_bytes(a),
                }
            }
            Real::F32 => {
                let a: [u8; 4] = b[at..at + 4].try_into().expect("4 bytes");
                (match self.order {
                    ByteOrder::Big => f32::from_be_bytes(a),
                    ByteOrder::Little => f32::from_le_bytes(a),
                }) as f64
            }
        }
    }
}

/// Why a frame could not be read.
#[derive(Debug, thiserror::Error)]
pub enum FrameError {
    /// The peer closed the connection.
    #[error("the peer disconnected")]
    Closed,
    /// No (complete) frame within the read timeout.
    #[error("no complete frame within {0:.3} s")]
    Timeout(f64),
    /// The bytes are not a frame of this protocol.
    #[error("malformed frame: {0}")]
    Malformed(String),
    /// Another I/O error.
    #[error("I/O error: {0}")]
    Io(#[from] io::Error),
}

/// Reads exactly `buf.len()` bytes; a timeout or a close in the middle is reported as such.
pub fn read_exact(r: &mut impl Read, buf: &mut [u8], timeout_s: f64) -> Result<(), FrameError> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..]) {
            Ok(0) => {
                return Err(if got == 0 {
                    FrameError::Closed
                } else {
                    FrameError::Malformed(format!(
                        "truncated: {got} of {} bytes before the peer closed",
                        buf.len()
                    ))
                })
            }
            Ok(n) => got += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e)
                if e.kind() == io::ErrorKind::WouldBlock || e.kind() == io::ErrorKind::TimedOut =>
            {
                return Err(if got == 0 {
                    FrameError::Timeout(timeout_s)
                } else {
                    FrameError::Malformed(format!(
                        "truncated: {got} of {} bytes within {timeout_s:.3} s",
                        buf.len()
                    ))
                });
            }
            Err(e) => return Err(e.into()),
        }
    }
    Ok(())
}

/// Writes a whole frame.
pub fn write_frame(w: &mut impl Write, frame: &[u8]) -> Result<(), FrameError> {
    w.write_all(frame)?;
    w.flush()?;
    Ok(())
}
