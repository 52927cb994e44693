//! The standard figures of a run, after the result figures of the thesis (chapter 9).

use crate::{Panel, Trace, View};

fn traces(channels: &[&str]) -> Vec<Trace> {
    channels.iter().map(|c| Trace::new(*c)).collect()
}

fn setpoints(file_stem: &str, motion: &str, prefix: &str) -> View {
    let panel = |part: &str, what: &str| {
        Panel::new(
            format!("{motion} valve set point: {what}"),
            "set point [{unit}]",
            vec![Trace::new(format!("{prefix} {part} sp"))],
        )
    };
    View::new(
        file_stem,
        format!("{motion} set points: total = feed-forward + feedback"),
        vec![
            panel("tot", "total"),
            panel("ffwd", "feed-forward"),
            panel("fbck", "feedback"),
        ],
    )
}

/// The standard views of a run, mirroring the result figures 9.5–9.12 of the thesis (its
/// figures did not survive; these are the panels it describes). File stems, in order:
///
/// 1. `luffing`: luffing angle, the angle the PLC requires (`BA comp req`) and the imposed
///    roll, also inverted (a positive roll about the hinge is compensated by a negative luff);
///    luffing cylinder length.
/// 2. `tip_error`: tip error in walkway components (LF, TLS, SL), in global components
///    (ERRx/y/z) and its norm.
/// 3. `setpoints_luffing`, 4. `setpoints_telescoping`, 5. `setpoints_slewing`: total,
///    feed-forward and feedback valve set points (total on top, as the thesis's fig. 9.8).
/// 6. `pressures`: luffing cylinder cap side (A) and rod side (B); pump, accumulator and
///    valve P-port pressures.
/// 7. `strokes`: telescoping stroke as the PLC measures it (drum) and true; luffing cylinder
///    length.
/// 8. `power`: hydraulic power by consumer; accumulator gas volume.
/// 9. `flows`: pump, accumulator and luffing valve flows.
///
/// Y-axis labels use `{unit}`, filled in with the unit logged for the panel's first trace.
pub fn standard_views() -> Vec<View> {
    vec![
        View::new(
            "luffing",
            "Luffing angle vs imposed motion",
            vec![
                Panel::new(
                    "Luffing angle, PLC-required angle and imposed roll",
                    "angle [{unit}]",
                    vec![
                        Trace::new("Luff angle"),
                        Trace::new("BA comp req").with_label("BA comp req (PLC) [{unit}]"),
                        Trace::new("Roll"),
                        Trace::scaled("Roll", -1.0).with_label("\u{2212}Roll (imposed)"),
                    ],
                ),
                Panel::new(
                    "Luffing cylinder length",
                    "length [{unit}]",
                    traces(&["Luff cyl length"]),
                ),
            ],
        ),
        View::new(
            "tip_error",
            "Tip error",
            vec![
                Panel::new(
                    "Walkway frame (LF along z_W, TLS along x_W, SL along y_W)",
                    "error [{unit}]",
                    traces(&["LF err", "TLS err", "SL err"]),
                ),
                Panel::new(
                    "Global frame",
                    "error [{unit}]",
                    traces(&["ERRx", "ERRy", "ERRz"]),
                ),
                Panel::new("Norm", "error [{unit}]", traces(&["Tip error norm"])),
            ],
        ),
        setpoints("setpoints_luffing", "Luffing", "Luff"),
        setpoints("setpoints_telescoping", "Telescoping", "Tele"),
        setpoints("setpoints_slewing", "Slewing", "Slew"),
        View::new(
            "pressures",
            "Hydraulic pressures",
            vec![
                Panel::new(
                    "Luffing cylinder",
                    "pressure [{unit}]",
                    vec![
                        Trace::new("LF L cyl up press")
                            .with_label("LF L cyl up press (cap side A) [{unit}]"),
                        Trace::new("LF L cyl dwn press")
                            .with_label("LF L cyl dwn press (rod side B) [{unit}]"),
                    ],
                ),
                Panel::new(
                    "Supply",
                    "pressure [{unit}]",
                    traces(&["LF pump press", "Accumulator pressure", "Valve P press"]),
                ),
            ],
        ),
        View::new(
            "strokes",
            "Strokes",
            vec![
                Panel::new(
                    "Telescoping stroke",
                    "stroke [{unit}]",
                    vec![
                        Trace::new("Tls length").with_label("Tls length (PLC, drum) [{unit}]"),
                        Trace::new("Tls stroke").with_label("Tls stroke (true) [{unit}]"),
                    ],
                ),
                Panel::new(
                    "Luffing cylinder length",
                    "length [{unit}]",
                    traces(&["Luff cyl length"]),
                ),
                Panel::new(
                    "Slewing angle",
                    "angle [{unit}]",
                    vec![
                        Trace::new("Slew angle"),
                        Trace::new("SA comp req").with_label("SA comp req (PLC) [{unit}]"),
                    ],
                ),
            ],
        ),
        View::new(
            "drives",
            "Telescoping and slewing drives",
            vec![
                Panel::new(
                    "Telescoping winch motor",
                    "pressure [{unit}]",
                    traces(&["TLS pump press", "TLS out press", "TLS in press"]),
                ),
                Panel::new(
                    "Slewing gear motors",
                    "pressure [{unit}]",
                    traces(&["SL pump press", "SL CCW press", "SL CW press"]),
                ),
                Panel::new(
                    "Telescoping: drum payout and telescope speed",
                    "speed [{unit}]",
                    traces(&["Drum speed", "Tls speed"]),
                ),
                Panel::new("Slewing rate", "rate [{unit}]", traces(&["Slew rate"])),
            ],
        ),
        View::new(
            "power",
            "Hydraulic power per drive",
            vec![
                Panel::new(
                    "Power",
                    "power [{unit}]",
                    vec![
                        Trace::new("Power total"),
                        Trace::new("Power pump").with_label("Luffing pump [{unit}]"),
                        Trace::new("Power accumulator").with_label("Luffing accumulators [{unit}]"),
                        Trace::new("Power telescoping").with_label("Telescoping drive [{unit}]"),
                        Trace::new("Power slewing").with_label("Slewing drive [{unit}]"),
                    ],
                ),
                Panel::new(
                    "Accumulator gas volume",
                    "volume [{unit}]",
                    traces(&["Accumulator gas volume"]),
                ),
            ],
        ),
        View::new(
            "flows",
            "Hydraulic flows",
            vec![Panel::new(
                "Flows",
                "flow [{unit}]",
                traces(&[
                    "Flow pump",
                    "Flow accumulator",
                    "Flow valve PA",
                    "Flow valve AT",
                ]),
            )],
        ),
    ]
}
