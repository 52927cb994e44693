//! RAO importers. Each records the source convention in [`crate::RaoSource`] and converts to
//! the internal one (`docs/sea.md`).

pub mod capytaine;
pub mod table;
pub mod wamit;

use crate::error::Result;
use crate::rao::{Rao, ValidationOptions};

/// Runs the physical checks and keeps their notes on the RAO.
pub(crate) fn finish(mut rao: Rao, validation: &ValidationOptions) -> Result<Rao> {
    let notes = rao.validate(validation)?;
    rao.push_notes(notes);
    Ok(rao)
}
