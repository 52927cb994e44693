//! Automatic responses of the PLC to alarms (`control::safety`). Each trigger has a configured
//! [`Action`]:
//!
//! * `warn`: the response is logged, nothing else;
//! * `stop`: AMC off, latched. The set points ramp linearly from their last value to zero over
//!   `stop_time` (a smooth stop), then stay zero; the reference point stays locked and the PID
//!   memories are reset;
//! * `retract`: stop, then retract the telescope at `retract_setpoint` until the stroke reaches
//!   `retract_stroke`, then hold (the working envelope, with its low-speed zone, still applies).
//!
//! Triggers: an alarm of a joint position (luffing, telescoping, slewing; App. A table 11), of
//! the supply pressure, of the MRU status (invalid longer than the timeout) or of a tip
//! acceleration component (App. A table 10, reported by the plant side).

use super::safety::{Action, SafetyState, Signal};
use serde::{Deserialize, Serialize};

/// The response configured per trigger.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Responses {
    /// Response to a joint position alarm (luffing, telescoping, slewing).
    pub position: Action,
    /// Response to a supply pressure alarm.
    pub supply: Action,
    /// Response to an MRU status alarm (signal lost longer than the timeout).
    pub mru: Action,
    /// Response to a tip acceleration alarm (any walkway axis).
    pub tip_acceleration: Action,
}

impl Responses {
    /// The response to an alarm of `s`.
    pub fn for_signal(&self, s: Signal) -> Action {
        match s {
            Signal::Luffing | Signal::Telescoping | Signal::Slewing => self.position,
            Signal::SupplyPressure => self.supply,
            Signal::Mru => self.mru,
            Signal::TipAccelerationX | Signal::TipAccelerationY | Signal::TipAccelerationZ => {
                self.tip_acceleration
            }
        }
    }
}

/// Supervisor parameters (SI).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SupervisorParams {
    /// Response per trigger.
    pub responses: Responses,
    /// Time over which the set points ramp to zero in a stop [s] (0 = at once).
    pub stop_time: f64,
    /// Telescoping set point while retracting [-] (negative = retracting; e.g. −0.2 = 20 %).
    pub retract_setpoint: f64,
    /// Stroke at which the retraction ends [m] (the storage position).
    pub retract_stroke: f64,
}

/// Supervisor mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// AMC as configured.
    #[default]
    Normal,
    /// Set points ramping to zero.
    Stopping,
    /// Stopped: set points zero.
    Stopped,
    /// Retracting the telescope.
    Retracting,
    /// Retracted: set points zero.
    Retracted,
}

impl Mode {
    /// Number for logs: 0 normal, 1 stopping, 2 stopped, 3 retracting, 4 retracted.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Normal => "normal",
            Mode::Stopping => "stopping",
            Mode::Stopped => "stopped",
            Mode::Retracting => "retracting",
            Mode::Retracted => "retracted",
        }
    }
}

/// Supervisor memory.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SupervisorState {
    /// Current mode.
    pub mode: Mode,
    /// Time the stop started [s].
    pub stop_start: f64,
    /// Set points (luff, tls, slew) [-] when the stop started.
    pub stop_from: [f64; 3],
    /// Whether the stop continues with a retraction.
    pub retract: bool,
}

impl SupervisorParams {
    /// Responds at time `t` [s] to the signals `new_alarms` that entered their alarm level
    /// since the last scan: logs one response event per signal in `log` and, for `stop` and
    /// `retract`, latches the stop from the last set points `u_last` [-] (luff, tls, slew).
    /// Returns true when a stop starts at this call (the caller resets the PID memories).
    pub fn respond(
        &self,
        st: &mut SupervisorState,
        log: &mut SafetyState,
        t: f64,
        new_alarms: &[Signal],
        u_last: [f64; 3],
    ) -> bool {
        let mut started = false;
        for &s in new_alarms {
            let a = self.responses.for_signal(s);
            // `warn` is the alarm event itself: only actions are logged as responses (a
            // chattering warn-only signal would otherwise flood the response log)
            if a == Action::Warn {
                continue;
            }
            log.log_response(t, a, s);
            if st.mode == Mode::Normal {
                st.mode = Mode::Stopping;
                st.stop_start = t;
                st.stop_from = u_last;
                started = true;
            }
            if a == Action::Retract {
                st.retract = true;
                if st.mode == Mode::Stopped {
                    st.mode = Mode::Retracting;
                }
            }
        }
        started
    }

    /// The set points (luff, tls, slew) [-] the supervisor imposes at time `t` [s] with the
    /// measured stroke `tls` [m], advancing the mode; `None` in [`Mode::Normal`] (AMC decides).
    pub fn setpoints(&self, st: &mut SupervisorState, t: f64, tls: f64) -> Option<[f64; 3]> {
        if st.mode == Mode::Stopping {
            let elapsed = t - st.stop_start;
            if elapsed < self.stop_time - super::TIME_EPS {
                let f = 1.0 - elapsed / self.stop_time;
                return Some(st.stop_from.map(|u| u * f));
            }
            st.mode = if st.retract {
                Mode::Retracting
            } else {
                Mode::Stopped
            };
        }
        if st.mode == Mode::Retracting && tls <= self.retract_stroke {
            st.mode = Mode::Retracted;
        }
        match st.mode {
            Mode::Normal => None,
            Mode::Retracting => Some([0.0, self.retract_setpoint, 0.0]),
            _ => Some([0.0; 3]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::envelope::AxisEnvelope;
    use super::*;

    fn params() -> SupervisorParams {
        SupervisorParams {
            responses: Responses {
                position: Action::Stop,
                supply: Action::Retract,
                mru: Action::Stop,
                tip_acceleration: Action::Warn,
            },
            stop_time: 1.0,
            retract_setpoint: -0.2,
            retract_stroke: 0.2,
        }
    }

    #[test]
    fn warn_does_not_act() {
        let p = params();
        let mut st = SupervisorState::default();
        let mut log = SafetyState::default();
        let started = p.respond(
            &mut st,
            &mut log,
            3.0,
            &[Signal::TipAccelerationZ],
            [0.5; 3],
        );
        assert!(!started);
        assert_eq!(st.mode, Mode::Normal);
        assert_eq!(p.setpoints(&mut st, 3.0, 5.0), None);
        assert!(log.responses.is_empty());
    }

    #[test]
    fn stop_ramps_linearly_to_zero_over_stop_time() {
        let p = params();
        let mut st = SupervisorState::default();
        let mut log = SafetyState::default();
        let u0 = [0.6, -0.4, 0.1];
        let t0 = 10.0;
        assert!(p.respond(&mut st, &mut log, t0, &[Signal::Telescoping], u0));
        assert_eq!(st.mode, Mode::Stopping);
        let dt = 0.023;
        for k in 0..100 {
            let t = t0 + k as f64 * dt;
            let u = p.setpoints(&mut st, t, 5.0).unwrap();
            let f = (1.0 - (t - t0) / p.stop_time).max(0.0);
            for i in 0..3 {
                assert!((u[i] - u0[i] * f).abs() < 1e-9, "scan {k}: {u:?}");
            }
            if t - t0 >= p.stop_time {
                assert_eq!(st.mode, Mode::Stopped);
                assert_eq!(u, [0.0; 3]);
            } else {
                assert_eq!(st.mode, Mode::Stopping);
            }
        }
        // latched: a later alarm neither restarts the ramp nor logs anything but a response
        assert!(!p.respond(&mut st, &mut log, 20.0, &[Signal::Mru], [0.0; 3]));
        assert_eq!(p.setpoints(&mut st, 20.0, 5.0), Some([0.0; 3]));
        let actions: Vec<(Action, Signal)> =
            log.responses.iter().map(|r| (r.action, r.cause)).collect();
        assert_eq!(
            actions,
            vec![
                (Action::Stop, Signal::Telescoping),
                (Action::Stop, Signal::Mru)
            ]
        );
    }

    #[test]
    fn retract_reaches_the_target_and_holds() {
        let p = params();
        let env = AxisEnvelope {
            limits: [0.05, 9.95],
            zone: 1.0,
            creep_fraction: 0.05,
            max_setpoint: 1.0,
            max_rate: 20.0,
        };
        let v_max = 1.0; // telescoping speed at 100 % [m/s]
        let dt = 0.023;
        let mut st = SupervisorState::default();
        let mut log = SafetyState::default();
        let mut s = 3.0; // stroke [m]
        let mut u = 0.3; // last set point
        assert!(p.respond(
            &mut st,
            &mut log,
            0.0,
            &[Signal::SupplyPressure],
            [0.0, u, 0.0]
        ));
        let mut t_retracted = None;
        for k in 0..2000 {
            let t = k as f64 * dt;
            let d = p.setpoints(&mut st, t, s).unwrap();
            u = env.shape(d[1], s, u, dt).u;
            s += u * v_max * dt;
            if st.mode == Mode::Retracted && t_retracted.is_none() {
                t_retracted = Some(t);
            }
            if t < p.stop_time - 1e-9 {
                assert_eq!(st.mode, Mode::Stopping);
            }
        }
        assert!(t_retracted.is_some(), "never retracted: stroke {s}");
        assert_eq!(st.mode, Mode::Retracted);
        // reached the storage stroke within one scan of motion at the retract speed, and holds
        assert!(
            s <= p.retract_stroke && s > p.retract_stroke - 0.2 * v_max * dt,
            "{s}"
        );
        assert_eq!(u, 0.0);
        // (the stroke then stays: u = 0 every scan since)
        assert_eq!(log.responses[0].action, Action::Retract);
    }

    #[test]
    fn retract_after_a_stop_escalates() {
        let p = params();
        let mut st = SupervisorState::default();
        let mut log = SafetyState::default();
        p.respond(&mut st, &mut log, 0.0, &[Signal::Luffing], [0.0; 3]);
        assert_eq!(p.setpoints(&mut st, 2.0, 5.0), Some([0.0; 3]));
        assert_eq!(st.mode, Mode::Stopped);
        p.respond(&mut st, &mut log, 3.0, &[Signal::SupplyPressure], [0.0; 3]);
        assert_eq!(p.setpoints(&mut st, 3.0, 5.0), Some([0.0, -0.2, 0.0]));
        assert_eq!(st.mode, Mode::Retracting);
    }
}
