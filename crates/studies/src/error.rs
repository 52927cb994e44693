//! Errors of the studies: bad input (file, line, key named), a failed simulation (time and
//! signal named), or an output that could not be written.

/// Why a study stopped.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A scenario, parameter or study file is malformed, or a value is impossible.
    #[error(transparent)]
    Input(#[from] gw_scenario::Error),
    /// Bad input found by the studies themselves (the message names the file, key and what
    /// was expected).
    #[error("{0}")]
    Usage(String),
    /// The simulation failed.
    #[error(transparent)]
    Simulation(#[from] gw_run::RunError),
    /// Writing an output failed.
    #[error(transparent)]
    Output(#[from] gw_record::RecordError),
}

impl From<gw_core::Error> for StudyError {
    fn from(e: gw_core::Error) -> Self {
        StudyError::Simulation(gw_run::RunError::Simulation(e))
    }
}

impl From<gw_scenario::FileError> for StudyError {
    fn from(e: gw_scenario::FileError) -> Self {
        StudyError::Input(gw_scenario::Error::File(e))
    }
}

/// Result of a study step.
pub type Result<T> = std::result::Result<T, StudyError>;
