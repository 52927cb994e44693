//! One colour per quantity, the same in every panel and figure.

use plotters::style::RGBColor;

/// Okabe & Ito's colour-blind safe palette, then Tol's muted colours for the rest.
pub(crate) const BLUE: RGBColor = RGBColor(0, 114, 178);
pub(crate) const VERMILLION: RGBColor = RGBColor(213, 94, 0);
pub(crate) const GREEN: RGBColor = RGBColor(0, 158, 115);
pub(crate) const PURPLE: RGBColor = RGBColor(204, 121, 167);
pub(crate) const ORANGE: RGBColor = RGBColor(230, 159, 0);
pub(crate) const SKY: RGBColor = RGBColor(86, 180, 233);
pub(crate) const BLACK: RGBColor = RGBColor(0, 0, 0);
pub(crate) const WINE: RGBColor = RGBColor(136, 34, 85);
pub(crate) const OLIVE: RGBColor = RGBColor(153, 153, 51);
pub(crate) const INDIGO: RGBColor = RGBColor(51, 34, 136);
pub(crate) const TEAL: RGBColor = RGBColor(68, 170, 153);
pub(crate) const GREY: RGBColor = RGBColor(120, 120, 120);

/// Alarm (red) and warning (amber) levels of limit lines and strips.
pub(crate) const ALARM: RGBColor = RGBColor(200, 20, 30);
pub(crate) const WARNING: RGBColor = RGBColor(240, 150, 0);
/// Supervisor mode changes and automatic responses.
pub(crate) const EVENT: RGBColor = RGBColor(90, 40, 160);

/// The palette used for channels without a fixed colour and for compared runs, and by the
/// campaign and study reports (`gw_report::PALETTE`).
pub const PALETTE: [RGBColor; 12] = [
    BLUE, VERMILLION, GREEN, PURPLE, ORANGE, SKY, BLACK, WINE, OLIVE, INDIGO, TEAL, GREY,
];

/// The fixed colour of a channel, by name: components along x / y / z of any vector (tip
/// error, velocity, acceleration, hook and vessel translations) are blue / vermillion /
/// green; norms, totals and PLC-measured quantities have their own. `None` for channels
/// without one (they take the first palette colour not yet used in the panel).
pub(crate) fn fixed_color(channel: &str) -> Option<RGBColor> {
    let c = channel;
    let exact = match c {
        "Luff angle" | "Luff cyl length" | "LF L cyl up press" | "Tls stroke" | "Slew angle"
        | "Flow pump" | "Power pump" | "LF pump press" | "TLS pump press" | "SL pump press"
        | "Drum speed" | "Slew rate" | "Luff rate" => Some(BLUE),
        "BA comp req"
        | "TL comp req"
        | "SA comp req"
        | "Tls length"
        | "LF L cyl dwn press"
        | "Accumulator pressure"
        | "Flow accumulator"
        | "Power accumulator"
        | "TLS out press"
        | "SL CCW press"
        | "Tls speed" => Some(VERMILLION),
        "Roll" | "True roll" | "Valve P press" | "Flow valve PA" | "Power telescoping"
        | "TLS in press" | "SL CW press" => Some(GREEN),
        "Pitch" | "True pitch" | "Flow valve AT" | "Power slewing" => Some(PURPLE),
        "Heading" | "True heading" => Some(SKY),
        "Tip error norm" | "Power total" | "Hoist rope tension" | "Supervisor mode" => Some(BLACK),
        "Hook swing angle" | "Accumulator gas volume" => Some(WINE),
        _ => None,
    };
    if exact.is_some() {
        return exact;
    }
    if c.ends_with(" tot sp") {
        return Some(BLACK);
    }
    if c.ends_with(" ffwd sp") {
        return Some(BLUE);
    }
    if c.ends_with(" fbck sp") {
        return Some(VERMILLION);
    }
    let lower = c.to_ascii_lowercase();
    if c == "TLS err" || c == "ERRx" || lower.ends_with(" x") || lower.contains("surge") {
        return Some(BLUE);
    }
    if c == "SL err" || c == "ERRy" || lower.ends_with(" y") || lower.contains("sway") {
        return Some(VERMILLION);
    }
    if c == "LF err" || c == "ERRz" || lower.ends_with(" z") || lower.contains("heave") {
        return Some(GREEN);
    }
    None
}

/// Colours for the channels of one panel: each its fixed colour, unless an earlier channel of
/// the panel already has it; those and channels without a fixed colour take the first
/// palette colour not used yet.
pub(crate) fn panel_colors(channels: &[&str]) -> Vec<RGBColor> {
    let mut used: Vec<RGBColor> = Vec::new();
    let mut out = Vec::with_capacity(channels.len());
    let fixed: Vec<Option<RGBColor>> = channels.iter().map(|c| fixed_color(c)).collect();
    for (i, f) in fixed.iter().enumerate() {
        let taken = |c: &RGBColor| used.contains(c) || fixed[i + 1..].contains(&Some(*c));
        let color = match f {
            Some(c) if !used.contains(c) => *c,
            _ => PALETTE
                .iter()
                .copied()
                .find(|c| !taken(c))
                .unwrap_or(PALETTE[i % PALETTE.len()]),
        };
        used.push(color);
        out.push(color);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_are_stable_and_distinct() {
        assert_eq!(fixed_color("Luff angle"), Some(BLUE));
        assert_eq!(fixed_color("Tip error walkway z"), Some(GREEN));
        assert_eq!(fixed_color("LF err"), Some(GREEN));
        let c = panel_colors(&["Luff angle", "BA comp req", "Roll", "Roll"]);
        assert_eq!(&c[..3], &[BLUE, VERMILLION, GREEN]);
        assert!(!c[..3].contains(&c[3]));
        let c = panel_colors(&["a", "b"]);
        assert_ne!(c[0], c[1]);
    }
}
