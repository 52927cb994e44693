//! Pressure relief valve: the poppet of `check_valve.rs` set to the relief pressure
//! (thesis §5.2.7): flow from `from` to `to` once `p_from − p_to` exceeds the setting, fully
//! open over the regulation range.
//!
//! Parameters: `from`, `to` (nodes), `setting`, `regulation_range`, `nominal_flow` at
//! `nominal_pressure_drop`, optional `leak_area` (default 0: leak-free when seated).

super::check_valve::poppet_component!(
    /// A relief valve.
    ReliefValve,
    "relief",
    "setting",
    "regulation_range"
);
