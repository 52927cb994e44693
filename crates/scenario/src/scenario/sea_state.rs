//! The `[sea_state]` section of a scenario: a wave spectrum on the vessel's RAOs, synthesised
//! into the vessel motion, with its self-check.

use crate::doc::Doc;
use crate::units::Dim;
use crate::Error;
use gw_core::motion::Excitation;

use super::bounds::*;
use super::SeaCheck;

/// Shortest accepted `sea_state.sample_interval` [s].
pub const SAMPLE_INTERVAL_MIN: f64 = 1e-3;
/// Longest accepted `sea_state.sample_interval` [s]: its Nyquist frequency π rad/s is still
/// above the peak of the shortest accepted sea (Tp 1 s is 6.3 rad/s only with a finer grid).
pub const SAMPLE_INTERVAL_MAX: f64 = 1.0;

/// A sea-state error under the scenario key it concerns: `sea_state.tp`, `sea_state.swell.hs`,
/// `scenario.duration`, `sea_state.sample_interval`; RAO file errors under `sea_state.rao`.
fn sea_error(d: &Doc, e: crate::sea::SeaSpecError) -> Error {
    use crate::sea::SeaSpecError;
    use gw_sea::SeaError;
    let (key, msg) = match &e {
        SeaSpecError::Param {
            key,
            value,
            expected,
        } => (key.clone(), format!("{value}: expected {expected}")),
        SeaSpecError::Sea(SeaError::InvalidParameter {
            name,
            value,
            expected,
        }) => (name.clone(), format!("{value}: expected {expected}")),
        SeaSpecError::Sea(other) => ("rao".into(), other.to_string()),
    };
    let key = match key.as_str() {
        "duration" => "scenario.duration".to_string(),
        "dt" | "sample_interval" | "duration/dt" => "sea_state.sample_interval".to_string(),
        k if k.starts_with("spectrum ") || k.starts_with("jonswap ") => {
            format!("sea_state.{}", k.rsplit(' ').next().unwrap_or(k))
        }
        k => format!("sea_state.{k}"),
    };
    d.err(&key, msg).into()
}

/// Reads `[sea_state]`: the synthesised motion and its self-check (`None` without the section).
pub(super) fn sea_state(d: &Doc, duration: f64) -> Result<Option<(Excitation, SeaCheck)>, Error> {
    use crate::sea::{
        sea_excitation, RaoSource, SeaStateSpec, SpectrumKind, SpreadingSpec, SwellSpec,
    };
    if !d.has("sea_state") {
        return Ok(None);
    }
    let k = "sea_state";
    let spectrum = |key: &str| -> Result<SpectrumKind, Error> {
        Ok(match d.str_opt(key)?.as_deref() {
            None | Some("jonswap") => SpectrumKind::Jonswap,
            Some("pierson-moskowitz") | Some("pm") => SpectrumKind::PiersonMoskowitz,
            Some("torsethaugen") => SpectrumKind::Torsethaugen,
            Some(o) => return Err(d.err(key, format!("expected \"jonswap\", \"pierson-moskowitz\" or \"torsethaugen\", got \"{}\"", crate::doc::shown(o))).into()),
        })
    };
    let spreading = |base: &str| -> Result<SpreadingSpec, Error> {
        let key = format!("{base}.spreading");
        Ok(match d.str_opt(&key)?.as_deref() {
            None | Some("none") => SpreadingSpec::None,
            Some("cos2s") => SpreadingSpec::Cos2s {
                s: d.pos(&format!("{base}.spreading_exponent"), Dim::Dimensionless)?,
            },
            Some("cosn") => SpreadingSpec::CosN {
                n: d.pos(&format!("{base}.spreading_exponent"), Dim::Dimensionless)?,
            },
            Some(o) => {
                return Err(d
                    .err(
                        &key,
                        format!(
                            "expected \"none\", \"cos2s\" or \"cosn\", got \"{}\"",
                            crate::doc::shown(o)
                        ),
                    )
                    .into())
            }
        })
    };
    let gamma = |key: &str| -> Result<Option<f64>, Error> {
        Ok(if d.has(key) {
            Some(d.num_in(key, Dim::Dimensionless, 1.0, 20.0)?)
        } else {
            None
        })
    };
    let rao = match d.str_opt(&format!("{k}.rao"))?.as_deref() {
        None | Some("sample_sov") => RaoSource::SampleSov,
        Some(p) => {
            let path = d.dir.join(p);
            super::input_file(d, &format!("{k}.rao"), &path, "RAO file")?;
            match path.extension().and_then(|e| e.to_str()) {
                Some("csv") => RaoSource::Csv(path),
                Some("nc") => RaoSource::CapytaineNc(path),
                Some("4") => RaoSource::Wamit4 {
                    path,
                    ulen: super::positive_upto(d, &format!("{k}.rao_ulen"), Dim::Length, ULEN_MAX)?,
                },
                _ => {
                    return Err(d
                        .err(
                            &format!("{k}.rao"),
                            "expected a .csv (gw-sea table), .nc (Capytaine) or .4 (WAMIT) file",
                        )
                        .into())
                }
            }
        }
    };
    let swell = if d.has(&format!("{k}.swell")) {
        let b = format!("{k}.swell");
        Some(SwellSpec {
            hs: d.pos(&format!("{b}.hs"), Dim::Length)?,
            tp: d.pos(&format!("{b}.tp"), Dim::Time)?,
            gamma: gamma(&format!("{b}.gamma"))?,
            heading: d.num_in(
                &format!("{b}.heading"),
                Dim::Angle,
                -HEADING_MAX,
                HEADING_MAX,
            )?,
            spreading: spreading(&b)?,
        })
    } else {
        None
    };
    let seed = super::seed(d, &format!("{k}.seed"))?;
    let mut spec = SeaStateSpec {
        hs: d.pos(&format!("{k}.hs"), Dim::Length)?,
        tp: d.pos(&format!("{k}.tp"), Dim::Time)?,
        gamma: gamma(&format!("{k}.gamma"))?,
        spectrum: spectrum(&format!("{k}.spectrum"))?,
        heading: d.num_in(
            &format!("{k}.heading"),
            Dim::Angle,
            -HEADING_MAX,
            HEADING_MAX,
        )?,
        spreading: spreading(k)?,
        swell,
        seed,
        duration: duration + 10.0,
        sample_interval: {
            let key = format!("{k}.sample_interval");
            let v = d.num_or(&key, Dim::Time, 0.05)?;
            if !(SAMPLE_INTERVAL_MIN..=SAMPLE_INTERVAL_MAX).contains(&v) {
                return Err(d
                    .err(
                        &key,
                        format!(
                            "{} s is outside [{SAMPLE_INTERVAL_MIN}, {SAMPLE_INTERVAL_MAX}] s",
                            crate::doc::num(v)
                        ),
                    )
                    .into());
            }
            v
        },
        rao,
        ..SeaStateSpec::default()
    };
    if d.has(&format!("{k}.symmetric")) {
        spec.symmetric = Some(d.bool_or(&format!("{k}.symmetric"), false)?);
    }
    if d.has(&format!("{k}.reference_point")) {
        spec.reference_point = Some(super::point(d, &format!("{k}.reference_point"))?);
    }
    let ex = sea_excitation(&spec).map_err(|e| sea_error(d, e))?;
    let r = &ex.report;
    let worst = r.worst_relative_error();
    let dof_std = std::array::from_fn(|k| (r.dofs[k].record.sqrt(), r.dofs[k].spectral.sqrt()));
    let check = SeaCheck {
        hm0_spectral: r.hm0_spectral,
        hm0_record: r.hm0_record,
        worst_variance_error: worst,
        components: r.n_components,
        dof_std,
        reference_point: ex.reference_point,
        seed: spec.seed,
    };
    Ok(Some((ex.excitation, check)))
}
