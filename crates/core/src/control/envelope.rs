//! Working-envelope shaping of the set points, per axis (luffing, telescoping, slewing), after
//! the PID/feed-forward total:
//!
//! 1. set-point limit: |u| ≤ `max_setpoint`;
//! 2. low-speed zone before each working limit (thesis §1.2 and fig. 1.10: "before reaching the
//!    working limits the PLC reduces the speed for a smooth stop"): moving toward a limit at
//!    distance d inside a zone of width w, |u| ≤ c + (1 − c)·d/w, falling linearly from 1 at
//!    the zone entry to the creep fraction c at the limit; moving away is never capped;
//! 3. rate limit: |u_k − u_{k−1}| ≤ `max_rate`·Δt_scan;
//! 4. 1 and 2 again for the direction the rate-limited set point has: the envelope overrides
//!    the rate limit, and the set point is zero at or beyond the working limit in the
//!    direction of motion (a hard stop that no rate limit delays).
//!
//! The result carries the sign of what was clipped, for the PID anti-windup.

use serde::{Deserialize, Serialize};

/// `v` limited to [lo, hi] without `f64::clamp`'s panic on lo > hi or NaN bounds (a NaN
/// bound leaves that side open; lo > hi returns hi).
fn bound(v: f64, lo: f64, hi: f64) -> f64 {
    v.max(lo).min(hi)
}

/// Envelope parameters of one axis (units of the axis position: rad or m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AxisEnvelope {
    /// Working limits [rad or m]: no set point drives beyond them.
    pub limits: [f64; 2],
    /// Width of the low-speed zone before each working limit [rad or m] (0 = none).
    pub zone: f64,
    /// Set-point magnitude allowed at the working limit itself, as a fraction of full scale
    /// [-] (the creep speed that completes the smooth stop).
    pub creep_fraction: f64,
    /// Largest set-point magnitude [-] (1 = 100 %).
    pub max_setpoint: f64,
    /// Largest set-point rate [1/s] (fraction of full scale per second).
    pub max_rate: f64,
}

/// Result of shaping one set point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shaped {
    /// Set point sent out [-].
    pub u: f64,
    /// Sign (−1, 0, +1) of what was clipped (demand − output): 0 if the demand passed
    /// unchanged. Same sign convention as the set point (for `PidGains::update`).
    pub clipped: f64,
}

impl AxisEnvelope {
    /// Largest set-point magnitude [-] allowed at position `pos` when moving in the direction
    /// of `u` (before the set-point limit): 1 outside the low-speed zones and when moving away
    /// from the nearer limit, c + (1 − c)·d/w inside a zone at distance d from the limit, and 0
    /// at or beyond the limit.
    pub fn zone_cap(&self, pos: f64, u: f64) -> f64 {
        let d = if u > 0.0 {
            self.limits[1] - pos
        } else if u < 0.0 {
            pos - self.limits[0]
        } else {
            return 1.0;
        };
        if d <= 0.0 {
            0.0
        } else if d >= self.zone {
            1.0
        } else {
            self.creep_fraction + (1.0 - self.creep_fraction) * d / self.zone
        }
    }

    /// Shapes the demand `u` [-] at position `pos` [rad or m], given the last output `u_prev`
    /// [-] and the scan period `dt` [s].
    /// A demand that is not a finite number stops the axis (output 0).
    pub fn shape(&self, u: f64, pos: f64, u_prev: f64, dt: f64) -> Shaped {
        if !u.is_finite() {
            return Shaped {
                u: 0.0,
                clipped: 0.0,
            };
        }
        let cap = self.max_setpoint.min(self.zone_cap(pos, u));
        let mut v = bound(u, -cap, cap);
        let step = self.max_rate * dt;
        v = bound(v, u_prev - step, u_prev + step);
        // the envelope again in the direction the rate limit left: it overrides the rate
        // limit, and is zero at or beyond the working limit (hard stop)
        let cap = self.max_setpoint.min(self.zone_cap(pos, v));
        v = bound(v, -cap, cap);
        let clipped = if v == u { 0.0 } else { (u - v).signum() };
        Shaped { u: v, clipped }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tls() -> AxisEnvelope {
        AxisEnvelope {
            limits: [0.05, 9.95],
            zone: 1.0,
            creep_fraction: 0.05,
            max_setpoint: 1.0,
            max_rate: 20.0,
        }
    }

    #[test]
    fn zone_cap_against_distance() {
        let e = tls();
        // upper limit 9.95: zone entry at 8.95
        assert_eq!(e.zone_cap(8.0, 1.0), 1.0);
        assert_eq!(e.zone_cap(8.95, 1.0), 1.0);
        // linear inside: half way = c + (1 − c)/2
        assert!((e.zone_cap(9.45, 1.0) - (0.05 + 0.95 * 0.5)).abs() < 1e-12);
        // continuous at the entry and tends to creep at the limit
        assert!((e.zone_cap(8.95 + 1e-9, 1.0) - 1.0).abs() < 1e-8);
        assert!((e.zone_cap(9.95 - 1e-9, 1.0) - 0.05).abs() < 1e-8);
        // zero at and beyond
        assert_eq!(e.zone_cap(9.95, 1.0), 0.0);
        assert_eq!(e.zone_cap(10.2, 0.3), 0.0);
        // moving away is never capped, at either end
        assert_eq!(e.zone_cap(9.9, -1.0), 1.0);
        assert_eq!(e.zone_cap(10.2, -1.0), 1.0);
        assert_eq!(e.zone_cap(0.1, 1.0), 1.0);
        // lower end, moving toward it
        assert!((e.zone_cap(0.30, -1.0) - (0.05 + 0.95 * 0.25)).abs() < 1e-12);
        // monotone in distance
        let mut last = 0.0;
        for i in 0..=200 {
            let pos = 9.95 - 1.2 * i as f64 / 200.0;
            let c = e.zone_cap(pos, 0.5);
            assert!(c >= last);
            last = c;
        }
    }

    #[test]
    fn shape_caps_set_point_in_zone_only_toward_the_limit() {
        let e = tls();
        let dt = 0.023;
        // 0.25 m before the upper limit: cap 0.05 + 0.95·0.25 = 0.2875
        let s = e.shape(0.6, 9.70, 0.3, dt);
        assert!((s.u - 0.2875).abs() < 1e-12);
        assert_eq!(s.clipped, 1.0);
        // away from the limit: passes
        let s = e.shape(-0.6, 9.70, -0.3, dt);
        assert_eq!(
            s,
            Shaped {
                u: -0.6,
                clipped: 0.0
            }
        );
        // beyond: zero toward, free away
        assert_eq!(e.shape(0.01, 9.96, 0.0, dt).u, 0.0);
        assert_eq!(e.shape(-0.2, 9.96, -0.2, dt).u, -0.2);
        // set-point limit
        let lim = AxisEnvelope {
            max_setpoint: 0.7,
            ..e
        };
        let s = lim.shape(-1.3, 5.0, -0.7, dt);
        assert_eq!((s.u, s.clipped), (-0.7, -1.0));
    }

    #[test]
    fn bad_numbers_do_not_panic() {
        let e = tls();
        assert_eq!(e.shape(f64::NAN, 5.0, f64::NAN, 0.023).u, 0.0);
        assert_eq!(e.shape(f64::INFINITY, 5.0, 0.0, 0.023).u, 0.0);
        let s = e.shape(0.5, 5.0, f64::NAN, 0.023);
        assert_eq!(s.u, 0.5);
        let neg = AxisEnvelope {
            max_setpoint: -1.0,
            ..e
        };
        assert!(neg.shape(0.5, 5.0, 0.0, 0.023).u.is_finite());
    }

    #[test]
    fn rate_limit_exact_per_scan() {
        let e = tls();
        let dt = 0.023;
        let step = 20.0 * dt; // 0.46 per scan
        let mut u = 0.0;
        let mut outs = Vec::new();
        for _ in 0..4 {
            let s = e.shape(1.0, 5.0, u, dt);
            u = s.u;
            outs.push((u, s.clipped));
        }
        assert!((outs[0].0 - step).abs() < 1e-12 && outs[0].1 == 1.0);
        assert!((outs[1].0 - 2.0 * step).abs() < 1e-12 && outs[1].1 == 1.0);
        assert_eq!(outs[2], (1.0, 0.0));
        // downward step limited the same way, clipping sign −
        let s = e.shape(-1.0, 5.0, 1.0, dt);
        assert!((s.u - (1.0 - step)).abs() < 1e-12);
        assert_eq!(s.clipped, -1.0);
    }

    #[test]
    fn anti_windup_sees_envelope_clipping() {
        use crate::control::pid::{PidGains, PidState};
        // integral-only PID on a constant error 1: output −ki·∫e = −0.1 per scan, pushing
        // negative
        let g = PidGains {
            kp: 0.0,
            ki: 10.0,
            kd: 0.0,
            tf: 0.05,
            tf_in: 0.0,
        };
        let dt = 0.01;
        let run = |env: AxisEnvelope, pos: f64| {
            let mut s = PidState::default();
            let (mut u, mut sat) = (0.0, 0.0);
            for _ in 0..8 {
                let demand = g.update(&mut s, 1.0, dt, sat);
                let sh = env.shape(demand, pos, u, dt);
                u = sh.u;
                sat = sh.clipped;
            }
            (s.integral, u)
        };
        let free = AxisEnvelope {
            max_rate: 1e3,
            ..tls()
        };
        // unclipped: ∫e = 8·0.01, output −0.8
        let (i, u) = run(free, 5.0);
        assert!(
            (i - 0.08).abs() < 1e-12 && (u + 0.8).abs() < 1e-12,
            "{i} {u}"
        );
        // set-point limit 0.5: clipped from the 6th scan on (demand −0.6 < −0.5); the
        // integral stops at 0.06 (the scan that saw the first clip still integrated)
        let (i, u) = run(
            AxisEnvelope {
                max_setpoint: 0.5,
                ..free
            },
            5.0,
        );
        assert!((i - 0.06).abs() < 1e-12, "{i}");
        assert_eq!(u, -0.5);
        // low-speed zone: 0.1 m above the lower limit 0.05 the cap is 0.05 + 0.95·0.05, below
        // the first demand −0.1: the integrator holds after the first scan
        let cap = 0.05 + 0.95 * 0.05;
        let (i, u) = run(free, 0.1);
        assert!((u + cap).abs() < 1e-12);
        assert!((i - 0.01).abs() < 1e-12, "integral {i} kept winding up");
        // at the limit: zero output, the integrator holds after the first scan
        let (i, u) = run(free, 0.05);
        assert_eq!(u, 0.0);
        assert!((i - 0.01).abs() < 1e-12);
        // rate limit 5/s = 0.05 per scan against demands stepping by 0.1: every other scan
        // is clipped and skips its integration, so ∫e reaches half of the unclipped 0.08
        let (i, u) = run(
            AxisEnvelope {
                max_rate: 5.0,
                ..free
            },
            5.0,
        );
        assert!((i - 0.04).abs() < 1e-12, "{i}");
        assert!((u + 0.4).abs() < 1e-12, "{u}");
    }
}
