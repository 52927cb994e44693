//! The drives of a parameter file (`[drives.*]` with their circuits `[hydraulics.*]`): the
//! hydraulic telescoping winch and slewing gear, or their ideal velocity drives.

use super::hydraulics::drive_circuit;
use crate::doc::{Doc, FileError};
use crate::units::Dim;
use gw_core::hydraulics::{Circuit, CircuitRole};
use gw_core::mechanics::Friction;
use gw_core::model::{Brake, HydraulicDrive};

/// Reads the hydraulic drive `drives.<name>` with its circuit `hydraulics.<name>`; `None` when
/// `drives.<name>.model = "velocity"` (the ideal velocity source; the hydraulic keys are still
/// checked). The drive's `circuit` index is `circuit_index`, the place its circuit will take in
/// the model's list.
pub fn hydraulic_drive(
    d: &Doc,
    name: &str,
    kind: CircuitRole,
    circuit_index: usize,
) -> Result<Option<(Circuit, HydraulicDrive)>, FileError> {
    let k = format!("drives.{name}");
    let model = d.str(&format!("{k}.model"))?;
    let hydraulic = match model.as_str() {
        "velocity" => false,
        "hydraulic" => true,
        other => {
            return Err(d.err(
                &format!("{k}.model"),
                format!(
                    "expected \"hydraulic\" or \"velocity\", got \"{}\"",
                    crate::doc::shown(other)
                ),
            ))
        }
    };
    // the hydraulic drive's keys and circuit are read (and checked) either way, so a file
    // switches between the two models by this one key
    let (circuit, roles) = drive_circuit(d, &format!("hydraulics.{name}"), kind)?;
    let rot = kind == CircuitRole::Slewing;
    // slewing: output = slew angle; telescoping: output = drum payout [m] through the drum radius
    let (f_dim, c_dim, s_dim, k_dim, d_dim) = if rot {
        (
            Dim::Torque,
            Dim::RotDamping,
            Dim::AngularSpeed,
            Dim::RotStiffness,
            Dim::RotDamping,
        )
    } else {
        (
            Dim::Force,
            Dim::Damping,
            Dim::Speed,
            Dim::Stiffness,
            Dim::Damping,
        )
    };
    let gear = d.pos(&format!("{k}.gear_ratio"), Dim::Dimensionless)?;
    let (ratio, drum_j) = if rot {
        (gear, 0.0)
    } else {
        let r = d.pos(&format!("{k}.drum_radius"), Dim::Length)?;
        (
            gear / r,
            d.nonneg(&format!("{k}.drum_inertia"), Dim::Inertia)? / (r * r),
        )
    };
    let j_motor = d.nonneg(&format!("{k}.motor_inertia"), Dim::Inertia)?;
    let drive = HydraulicDrive {
        circuit: circuit_index,
        roles,
        ratio,
        efficiency: d.pos(&format!("{k}.efficiency"), Dim::Dimensionless)?,
        inertia: j_motor * ratio * ratio + drum_j,
        friction: Friction {
            coulomb: d.nonneg(&format!("{k}.friction_coulomb"), f_dim)?,
            viscous: d.nonneg(&format!("{k}.friction_viscous"), c_dim)?,
            v_smooth: d.pos(&format!("{k}.friction_smoothing"), s_dim)?,
        },
        brake: Brake {
            holding: d.pos(&format!("{k}.brake_holding"), f_dim)?,
            stiffness: d.pos(&format!("{k}.brake_stiffness"), k_dim)?,
            damping: d.nonneg(&format!("{k}.brake_damping"), d_dim)?,
            apply_delay: d.nonneg(&format!("{k}.brake_apply_delay"), Dim::Time)?,
            release_fraction: d.pos(&format!("{k}.brake_release_fraction"), Dim::Dimensionless)?,
            pretorque: d.pos(&format!("{k}.brake_pretorque"), Dim::Dimensionless)?,
            release_timeout: d.nonneg(&format!("{k}.brake_release_timeout"), Dim::Time)?,
        },
    };
    Ok(hydraulic.then_some((circuit, drive)))
}
