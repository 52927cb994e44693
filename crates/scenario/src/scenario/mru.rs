//! The `[mru]` section of a scenario: the motion reference unit model.

use crate::doc::Doc;
use crate::units::Dim;
use crate::Error;

use super::bounds::*;
use super::MruSpec;

/// Reads `[mru]` (`None` without the section: an ideal MRU).
pub(super) fn mru_spec(d: &Doc) -> Result<Option<MruSpec>, Error> {
    if !d.has("mru") {
        return Ok(None);
    }
    let model = d.str_opt("mru.model")?;
    let kongsberg = match model.as_deref() {
        None | Some("kongsberg_mru5") => true,
        Some("ideal") => false,
        Some(o) => {
            return Err(d
                .err(
                    "mru.model",
                    format!(
                        "expected \"kongsberg_mru5\" or \"ideal\", got \"{}\"",
                        crate::doc::shown(o)
                    ),
                )
                .into())
        }
    };
    let seed = super::seed(d, "mru.seed")?;
    let mut dropouts = Vec::new();
    for i in 0..d.len("mru.dropouts")? {
        let v = d.vec(&format!("mru.dropouts[{i}]"), Dim::Time, 2)?;
        if v.iter().any(|t| !(0.0..=DURATION_MAX).contains(t)) {
            return Err(d
                .err(
                    &format!("mru.dropouts[{i}]"),
                    format!("dropout times must lie in 0 … {DURATION_MAX} s"),
                )
                .into());
        }
        if v[1] <= v[0] {
            return Err(d
                .err(
                    &format!("mru.dropouts[{i}]"),
                    "a dropout window needs start < end",
                )
                .into());
        }
        dropouts.push((v[0], v[1]));
    }
    let opt = |key: &str, dim, max| -> Result<Option<f64>, Error> {
        Ok(if d.has(key) {
            Some(d.num_in(key, dim, 0.0, max)?)
        } else {
            None
        })
    };
    Ok(Some(MruSpec {
        kongsberg_mru5: kongsberg,
        output_interval: {
            let v = d.num_in_or(
                "mru.output_interval",
                Dim::Time,
                0.01,
                0.0,
                MRU_INTERVAL_MAX,
            )?;
            if v <= 0.0 {
                return Err(d.err("mru.output_interval", "must be positive").into());
            }
            v
        },
        latency: d.num_in_or("mru.latency", Dim::Time, 0.0, 0.0, MRU_INTERVAL_MAX)?,
        seed,
        dropouts,
        roll_pitch_noise: opt("mru.roll_pitch_noise", Dim::Angle, MRU_ANGLE_NOISE_MAX)?,
        heave_noise: opt("mru.heave_noise", Dim::Length, MRU_HEAVE_NOISE_MAX)?,
    }))
}
