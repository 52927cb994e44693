//! Errors of the simulation core.

/// Errors of model compilation and stepping.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter has an impossible value.
    #[error("invalid parameter `{key}`: {reason}")]
    InvalidParameter {
        /// Parameter path, e.g. `mechanics.boom.mass`.
        key: String,
        /// What is wrong.
        reason: String,
    },
    /// The integrator failed to converge or a state became NaN/infinite.
    #[error("numerical failure at t = {time:.6} s in `{signal}` ({reason})")]
    Diverged {
        /// Simulation time [s].
        time: f64,
        /// Name of the state that failed.
        signal: String,
        /// What happened.
        reason: String,
    },
    /// A value written from outside is not acceptable.
    #[error("invalid input `{signal}`: {reason}")]
    InvalidInput {
        /// Signal name.
        signal: String,
        /// What is wrong.
        reason: String,
    },
}

/// Result alias of the core.
pub type Result<T> = std::result::Result<T, Error>;
