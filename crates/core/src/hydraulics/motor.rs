//! Fixed-displacement hydraulic motor (the telescoping winch motor and the slewing gear motors,
//! thesis §1.2 and fig. 1.7; the thesis replaced both by ideal joint actuators, §6.4 and §9.2).
//!
//! The motor moves fluid from port `a` to port `b` through its displacement chambers:
//! mass flow `ṁ = ρ̄·D·ω` (ρ̄ the mean port density, so the same mass leaves `a` and enters `b`
//! and the circuit's mass balance stays exact), plus laminar internal leakage `a → b`.
//! Its shaft torque is `T = D·(p_a − p_b)` (positive driving ω > 0). Mechanical losses
//! (gear and bearing friction) belong to the drive train, not to the motor
//! (`docs/model.md` §Telescoping and slewing drives).
//!
//! Energy: the fluid gives up `ṁ·(h_a − h_b)` and the shaft receives `T·ω`; the difference,
//! second order in `Δp/β` (< 0.1 % of the motor power), is booked as the motor's loss so the
//! circuit's energy audit stays exact.

use serde::{Deserialize, Serialize};

/// A hydraulic motor (or several identical motors on one shaft train, lumped) between port
/// nodes `a` and `b`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Motor {
    /// Element name.
    pub name: String,
    /// Port A node index (pressurised to turn forward, ω > 0).
    pub a: usize,
    /// Port B node index.
    pub b: usize,
    /// Total displacement of all motors [m³/rad] (`count × displacement per revolution / 2π`).
    pub displacement: f64,
    /// Internal leakage coefficient A→B [m³/(s·Pa)].
    pub leakage: f64,
    /// Index of the shaft speed in `HydInputs::actuator_vel` [rad/s].
    pub actuator: usize,
}

impl Motor {
    /// Shaft torque [N·m] for port pressures `pa`, `pb` [Pa].
    #[inline]
    pub fn torque(&self, pa: f64, pb: f64) -> f64 {
        self.displacement * (pa - pb)
    }

    /// Displacement mass flow a → b [kg/s] at shaft speed `omega` [rad/s] with port
    /// densities `rho_a`, `rho_b` [kg/m³].
    #[inline]
    pub fn mass_flow(&self, omega: f64, rho_a: f64, rho_b: f64) -> f64 {
        0.5 * (rho_a + rho_b) * self.displacement * omega
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_and_flow_are_displacement_times_pressure_and_speed() {
        let m = Motor {
            name: "m".into(),
            a: 0,
            b: 1,
            displacement: 100e-6 / (2.0 * std::f64::consts::PI),
            leakage: 0.0,
            actuator: 0,
        };
        // 100 cm³/rev at 200 bar: 318.3 N·m; at 1000 rpm: 100 l/min
        assert!((m.torque(210e5, 10e5) - 318.31).abs() < 0.01);
        let w = 1000.0 * 2.0 * std::f64::consts::PI / 60.0;
        let q = m.mass_flow(w, 870.0, 870.0) / 870.0 * 60_000.0;
        assert!((q - 100.0).abs() < 1e-9);
    }
}
