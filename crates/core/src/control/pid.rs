//! Discrete PID block of the PLC, one per axis (thesis §7.1 recommends PID; the thesis itself
//! used P, Kenz's PLC PD). Input: a tip error component [m]; output: a corrective tip velocity
//! [m/s] = −(Kp·e + Ki·∫e + Kd·ė_f). The derivative acts on the error through a first-order
//! filter; the integrator stops (conditional integration anti-windup) while the actuator set
//! point is saturated in the direction the integral would push it further.

use serde::{Deserialize, Serialize};

/// PID gains of one axis, in tip-velocity units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PidGains {
    /// Proportional gain [1/s] (corrective velocity per error).
    pub kp: f64,
    /// Integral gain [1/s²].
    pub ki: f64,
    /// Derivative gain [-].
    pub kd: f64,
    /// Derivative filter time constant [s].
    pub tf: f64,
    /// Time constant of the first-order low-pass filter on the error input [s] (0 = none):
    /// keeps the feedback away from the boom's oil-column resonance (≈2.5 Hz).
    pub tf_in: f64,
}

/// PID memory.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PidState {
    /// Integral of the error [m·s].
    pub integral: f64,
    /// Filtered error derivative [m/s].
    pub deriv: f64,
    /// Previous (filtered) error [m].
    pub prev: f64,
    /// Filtered error [m].
    pub filtered: f64,
    /// Whether `prev` holds a value.
    pub primed: bool,
}

impl PidGains {
    /// Corrective velocity [m/s] for error `e` [m] after a scan of `dt` [s]; `saturated` is the
    /// sign (−1, 0, +1) of the actuator saturation at the last scan, with the same sign
    /// convention as the output.
    pub fn update(&self, st: &mut PidState, e_raw: f64, dt: f64, saturated: f64) -> f64 {
        st.filtered = if st.primed && self.tf_in > 0.0 {
            st.filtered + dt / (self.tf_in + dt) * (e_raw - st.filtered)
        } else {
            e_raw
        };
        let e = st.filtered;
        if st.primed && self.kd != 0.0 {
            let raw = (e - st.prev) / dt;
            let a = dt / (self.tf + dt);
            st.deriv += a * (raw - st.deriv);
        }
        st.prev = e;
        st.primed = true;
        let push = -self.ki * e;
        if saturated == 0.0 || push * saturated < 0.0 {
            st.integral += e * dt;
        }
        -(self.kp * e + self.ki * st.integral + self.kd * st.deriv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p_only_is_proportional() {
        let g = PidGains {
            kp: 2.0,
            ki: 0.0,
            kd: 0.0,
            tf: 0.05,
            tf_in: 0.0,
        };
        let mut s = PidState::default();
        assert_eq!(g.update(&mut s, 0.1, 0.023, 0.0), -0.2);
    }

    #[test]
    fn integrator_holds_while_saturated() {
        let g = PidGains {
            kp: 0.0,
            ki: 1.0,
            kd: 0.0,
            tf: 0.05,
            tf_in: 0.0,
        };
        let mut s = PidState::default();
        g.update(&mut s, 1.0, 0.1, 0.0);
        assert!((s.integral - 0.1).abs() < 1e-12);
        // output is negative (pushes −); saturated at −1: no further integration
        g.update(&mut s, 1.0, 0.1, -1.0);
        assert!((s.integral - 0.1).abs() < 1e-12);
        // saturated the other way: integrate (unwinds)
        g.update(&mut s, 1.0, 0.1, 1.0);
        assert!((s.integral - 0.2).abs() < 1e-12);
    }

    #[test]
    fn closes_loop_on_integrator_plant() {
        // plant: ė = v (tip error integrates the corrective velocity)
        let g = PidGains {
            kp: 1.5,
            ki: 0.4,
            kd: 0.1,
            tf: 0.05,
            tf_in: 0.02,
        };
        let mut s = PidState::default();
        let mut e = 1.0;
        let dt = 0.023;
        for _ in 0..2000 {
            let v = g.update(&mut s, e, dt, 0.0);
            e += v * dt;
        }
        assert!(e.abs() < 1e-6);
    }
}
