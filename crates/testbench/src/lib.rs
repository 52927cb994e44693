//! # gw-testbench: the real-time test bench
//!
//! * [`appendix_a`]: the thesis's MATLAB ↔ PLC exchange (App. A §2.5) as a TCP protocol — the
//!   MRU driver that feeds a PLC a test's vessel motion, and its reference client;
//! * [`plant`]: the virtual plant — the simulated gangway paced by the wall clock behind the
//!   external controller boundary, for PLC-in-the-loop, with deadline monitoring and a
//!   watchdog — and its reference client (the built-in PLC law over the same frames);
//! * [`telegram`]: MRU telegrams (TSS1, KM Binary, EM Attitude 3000) as real sensors send them;
//! * [`wire`]: byte order, real width, framing.
//!
//! Frames and behaviour are documented in `docs/testbench.md`.
#![deny(missing_docs)]

pub mod appendix_a;
pub mod plant;
pub mod telegram;
pub mod wire;
