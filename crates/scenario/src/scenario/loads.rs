//! The `[[payload]]` and `[hook]` sections of a scenario: point masses on the gangway and the
//! crane-hook load on its hoist rope.

use crate::doc::Doc;
use crate::units::Dim;
use crate::Error;

use super::bounds::*;
use super::{HookSpec, PayloadSpec};

/// Reads `[[payload]]` and `[hook]`.
pub(super) fn loads(d: &Doc) -> Result<(Vec<PayloadSpec>, Option<HookSpec>), Error> {
    let mut payloads = Vec::new();
    for i in 0..d.len("payload")? {
        let k = format!("payload[{i}]");
        let carrier = match d.str_opt(&format!("{k}.carrier"))?.as_deref() {
            None | Some("telescope") => gw_core::mechanics::Carrier::Telescope,
            Some("boom") => gw_core::mechanics::Carrier::Boom,
            Some(o) => {
                return Err(d
                    .err(
                        &format!("{k}.carrier"),
                        format!(
                            "expected \"telescope\" or \"boom\", got \"{}\"",
                            crate::doc::shown(o)
                        ),
                    )
                    .into())
            }
        };
        let position = if d.has(&format!("{k}.position")) {
            Some(super::point(d, &format!("{k}.position"))?)
        } else {
            None
        };
        if position.is_none() && carrier == gw_core::mechanics::Carrier::Boom {
            return Err(d
                .err(
                    &format!("{k}.position"),
                    "a payload on the boom needs a position (boom coordinates)",
                )
                .into());
        }
        payloads.push(PayloadSpec {
            name: d
                .str_opt(&format!("{k}.name"))?
                .unwrap_or_else(|| format!("payload {i}")),
            mass: super::positive_upto(d, &format!("{k}.mass"), Dim::Mass, LOAD_MASS_MAX)?,
            carrier,
            position,
        });
    }
    let hook = if d.has("hook") {
        Some(HookSpec {
            mass: super::positive_upto(d, "hook.mass", Dim::Mass, LOAD_MASS_MAX)?,
            rope_length: if d.has("hook.rope_length") {
                Some(super::positive_upto(
                    d,
                    "hook.rope_length",
                    Dim::Length,
                    ROPE_LENGTH_MAX,
                )?)
            } else {
                None
            },
        })
    } else {
        None
    };
    Ok((payloads, hook))
}
