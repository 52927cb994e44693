//! The PLC's alarm limits (thesis App. A table 11) with warnings before them, checked every
//! scan on the measured joints; every change of level is an event with its time.

use serde::{Deserialize, Serialize};

/// Alarm limits and warning margins (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SafetyLimits {
    /// Luffing alarm limits [rad] (PTM −18…+18°, CHM −18…+48°).
    pub luff: [f64; 2],
    /// Telescoping alarm limits [m] (1.15…8.85 m).
    pub tls: [f64; 2],
    /// Slewing alarm limits relative to the slew angle at the reference lock [rad] (±18°).
    pub slew: [f64; 2],
    /// Warning margins inside the alarm limits: luffing [rad], telescoping [m], slewing [rad].
    pub warn_margin: [f64; 3],
}

/// Level of an axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Level {
    /// Within the working range.
    #[default]
    Normal,
    /// Within the warning margin of an alarm limit.
    Warning,
    /// Beyond an alarm limit.
    Alarm,
}

/// The supervised joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Axis {
    /// Luffing angle.
    Luffing,
    /// Telescoping stroke.
    Telescoping,
    /// Slewing angle (relative to the reference lock).
    Slewing,
}

impl Axis {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Axis::Luffing => "luffing",
            Axis::Telescoping => "telescoping",
            Axis::Slewing => "slewing",
        }
    }
}

/// One change of level.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Time [s].
    pub time: f64,
    /// Axis.
    pub axis: Axis,
    /// New level.
    pub level: Level,
    /// Measured value at the change (rad or m).
    pub value: f64,
}

/// Most events kept (a run that oscillates about a limit could produce many).
pub const MAX_EVENTS: usize = 1000;

/// Safety memory: the level per axis (luffing, telescoping, slewing) and the event log.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SafetyState {
    /// Current levels.
    pub levels: [Level; 3],
    /// Events, oldest first (at most [`MAX_EVENTS`]).
    pub events: Vec<Event>,
    /// Scans spent at warning and at alarm, per axis.
    pub scans: [[u64; 2]; 3],
}

fn level(v: f64, lim: [f64; 2], margin: f64) -> Level {
    if v < lim[0] || v > lim[1] {
        Level::Alarm
    } else if v < lim[0] + margin || v > lim[1] - margin {
        Level::Warning
    } else {
        Level::Normal
    }
}

impl SafetyLimits {
    /// Checks the measured luffing angle [rad], stroke [m] and slew angle relative to the
    /// reference lock [rad] at time `t` [s]; records level changes.
    pub fn check(&self, st: &mut SafetyState, t: f64, luff: f64, tls: f64, slew_rel: f64) {
        const AXES: [Axis; 3] = [Axis::Luffing, Axis::Telescoping, Axis::Slewing];
        let values = [luff, tls, slew_rel];
        let lims = [self.luff, self.tls, self.slew];
        for k in 0..3 {
            let l = level(values[k], lims[k], self.warn_margin[k]);
            if l != st.levels[k] {
                st.levels[k] = l;
                if st.events.len() < MAX_EVENTS {
                    st.events.push(Event {
                        time: t,
                        axis: AXES[k],
                        level: l,
                        value: values[k],
                    });
                }
            }
            match l {
                Level::Warning => st.scans[k][0] += 1,
                Level::Alarm => st.scans[k][1] += 1,
                Level::Normal => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warning_then_alarm_then_back() {
        let d = std::f64::consts::PI / 180.0;
        let lim = SafetyLimits {
            luff: [-18.0 * d, 18.0 * d],
            tls: [1.15, 8.85],
            slew: [-18.0 * d, 18.0 * d],
            warn_margin: [1.0 * d, 0.25, 1.0 * d],
        };
        let mut st = SafetyState::default();
        for (i, a) in [0.0, 17.5, 18.5, 17.5, 0.0].iter().enumerate() {
            lim.check(&mut st, i as f64, a * d, 5.0, 0.0);
        }
        let levels: Vec<Level> = st.events.iter().map(|e| e.level).collect();
        assert_eq!(
            levels,
            vec![Level::Warning, Level::Alarm, Level::Warning, Level::Normal]
        );
        assert_eq!(st.events[1].time, 2.0);
        assert_eq!(st.scans[0], [2, 1]);
        // telescoping below its lower alarm limit
        lim.check(&mut st, 9.0, 0.0, 1.0, 0.0);
        assert_eq!(st.levels[1], Level::Alarm);
    }
}
