//! The `modelDescription.xml` of the FMU, generated from the signal registry
//! (FMI 3.0 standard, §2.4 "FMU Description Schema" and §4.4 "Co-Simulation Schema").
//!
//! * one `<Float64>` per registry signal, `valueReference` = registry id, `name` = key;
//! * causality and variability as the registry has them (FMI 3.0 terms); fixed/tunable
//!   outputs would be calculated parameters (none exist), constant parameters locals;
//! * `start`: inputs and writable parameters their registry start values; fixed parameters
//!   and constants the value of the settled model (they cannot change);
//! * units: the SI unit of each signal with its base-unit exponents (`-` is `1`), and its
//!   display unit with `factor` and `offset` (`display = SI·factor + offset`, FMI 3.0
//!   §2.4.4.1, the registry's `scale` and `offset`);
//! * `<CoSimulation>`: `fixedInternalStepSize` = the model's step, no variable communication
//!   step (it must be a multiple of the PLC scan), FMU state get/set and serialisation;
//! * `<DefaultExperiment>`: the scenario's duration, step size = the PLC scan period;
//! * `<ModelStructure>`: every output, also as initial unknown.

use gw_core::signals::{Causality, Registry, Signal, Variability};
use gw_core::{Data, Model};

/// Base-unit exponents `[kg, m, s, A, K, mol, cd, rad]` of the registry's SI units, `None`
/// for a unit this table does not know (it is then declared without a `<BaseUnit>`).
pub fn base_unit(si: &str) -> Option<[i32; 8]> {
    Some(match si {
        "-" => [0; 8],
        "s" => [0, 0, 1, 0, 0, 0, 0, 0],
        "m" => [0, 1, 0, 0, 0, 0, 0, 0],
        "m/s" => [0, 1, -1, 0, 0, 0, 0, 0],
        "m/s2" => [0, 1, -2, 0, 0, 0, 0, 0],
        "m3" => [0, 3, 0, 0, 0, 0, 0, 0],
        "m3/s" => [0, 3, -1, 0, 0, 0, 0, 0],
        "rad" => [0, 0, 0, 0, 0, 0, 0, 1],
        "rad/s" => [0, 0, -1, 0, 0, 0, 0, 1],
        "rad/s2" => [0, 0, -2, 0, 0, 0, 0, 1],
        "Pa" => [1, -1, -2, 0, 0, 0, 0, 0],
        "N" => [1, 1, -2, 0, 0, 0, 0, 0],
        "N*m" => [1, 2, -2, 0, 0, 0, 0, 0],
        "W" => [1, 2, -3, 0, 0, 0, 0, 0],
        "J" => [1, 2, -2, 0, 0, 0, 0, 0],
        "kg" => [1, 0, 0, 0, 0, 0, 0, 0],
        "kg/s" => [1, 0, -1, 0, 0, 0, 0, 0],
        "K" => [0, 0, 0, 0, 1, 0, 0, 0],
        "1/s" => [0, 0, -1, 0, 0, 0, 0, 0],
        "1/s2" => [0, 0, -2, 0, 0, 0, 0, 0],
        _ => return None,
    })
}

/// The FMI unit name of a registry SI unit (`-`, dimensionless, is `1`).
pub fn unit_name(si: &str) -> &str {
    if si == "-" {
        "1"
    } else {
        si
    }
}

/// XML attribute text.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            '\n' | '\r' | '\t' => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

/// An `xs:double` that reads back to the same bits (shortest round-trip digits).
pub fn number(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else if v.is_infinite() {
        if v > 0.0 { "INF" } else { "-INF" }.into()
    } else if v == 0.0 || (1e-5..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// FMI causality, variability and whether a start value is given, for a registry signal.
pub fn fmi_kind(s: &Signal) -> (&'static str, &'static str, bool) {
    let var = match s.variability {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    };
    match (s.causality, s.variability) {
        (Causality::Independent, _) => ("independent", "continuous", false),
        (Causality::Parameter, Variability::Fixed | Variability::Tunable) => {
            ("parameter", var, true)
        }
        (Causality::Input, Variability::Fixed | Variability::Tunable) => ("parameter", var, true),
        (Causality::Output, Variability::Fixed | Variability::Tunable) => {
            ("calculatedParameter", var, false)
        }
        (_, Variability::Constant) => ("local", "constant", true),
        (Causality::Parameter, _) => ("local", var, false),
        (Causality::Input, _) => ("input", var, true),
        (Causality::Output, _) => ("output", var, false),
        (Causality::Local, _) => ("local", var, false),
    }
}

/// A display unit of an FMI unit: name, factor, offset (`display = SI·factor + offset`).
type DisplayUnit = (&'static str, f64, f64);

/// The model description of model `m` (settled state `d`, for the values of fixed
/// parameters and constants), named `name`.
pub fn model_description(m: &Model, d: &mut Data, name: &str) -> String {
    let reg = Registry::new(m);
    let o = gw_core::signals::outputs(m, d);
    let mut x = String::new();
    x += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x += &format!(
        "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{}\" instantiationToken=\"{}\" \
         description=\"AMC offshore gangway (Kenz EH 16-26/1800 type): hydraulic luffing, telescoping and slewing with the motion-compensating PLC, on a moving vessel\" \
         version=\"{}\" generationTool=\"gangway-sim {}\" license=\"MIT OR Apache-2.0\" variableNamingConvention=\"flat\">\n",
        escape(&format!("gangway: {name}")),
        crate::instantiation_token(m),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION"),
    );
    x += &format!(
        "  <CoSimulation modelIdentifier=\"{}\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" \
         canHandleVariableCommunicationStepSize=\"false\" fixedInternalStepSize=\"{}\" hasEventMode=\"false\" \
         providesIntermediateUpdate=\"false\" mightReturnEarlyFromDoStep=\"false\"/>\n",
        crate::MODEL_IDENTIFIER,
        number(m.opt.dt)
    );
    // units: each SI unit once, with the display units used with it
    let mut units: Vec<(&str, Vec<DisplayUnit>)> = Vec::new();
    for s in reg.signals() {
        let u = s.unit;
        let i = match units.iter().position(|(n, _)| *n == u.si) {
            Some(i) => i,
            None => {
                units.push((u.si, Vec::new()));
                units.len() - 1
            }
        };
        let plain = u.display == u.si && u.scale == 1.0 && u.offset == 0.0;
        if !plain && !units[i].1.iter().any(|(n, _, _)| *n == u.display) {
            units[i].1.push((u.display, u.scale, u.offset));
        }
    }
    x += "  <UnitDefinitions>\n";
    for (si, displays) in &units {
        x += &format!("    <Unit name=\"{}\">\n", escape(unit_name(si)));
        if let Some(e) = base_unit(si) {
            let names = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
            let attrs: String = names
                .iter()
                .zip(e)
                .filter(|(_, k)| *k != 0)
                .map(|(n, k)| format!(" {n}=\"{k}\""))
                .collect();
            x += &format!("      <BaseUnit{attrs}/>\n");
        }
        for (dn, f, off) in displays {
            x += &format!(
                "      <DisplayUnit name=\"{}\" factor=\"{}\" offset=\"{}\"/>\n",
                escape(dn),
                number(*f),
                number(*off)
            );
        }
        x += "    </Unit>\n";
    }
    x += "  </UnitDefinitions>\n";
    x += "  <LogCategories>\n    <Category name=\"logStatusError\" description=\"errors: refused calls and their reasons\"/>\n    <Category name=\"logStatusWarning\" description=\"warnings\"/>\n    <Category name=\"logEvents\" description=\"instantiation, initialisation, state handling\"/>\n  </LogCategories>\n";
    x += &format!(
        "  <DefaultExperiment startTime=\"0\" stopTime=\"{}\" stepSize=\"{}\"/>\n",
        number(m.opt.duration),
        number(m.scan_time())
    );
    x += "  <ModelVariables>\n";
    let (mut outputs, mut initial_unknowns) = (Vec::new(), Vec::new());
    for (id, s) in reg.signals().iter().enumerate() {
        let (c, v, has_start) = fmi_kind(s);
        if c == "output" {
            outputs.push(id);
        }
        if c == "output" || c == "calculatedParameter" {
            initial_unknowns.push(id);
        }
        let mut a = format!(
            "    <Float64 name=\"{}\" valueReference=\"{id}\" description=\"{}\" causality=\"{c}\" variability=\"{v}\"",
            escape(&s.key),
            escape(&format!("{}: {}", s.name, s.description)),
        );
        if c == "calculatedParameter" {
            a += " initial=\"calculated\"";
        }
        a += &format!(" unit=\"{}\"", escape(unit_name(s.unit.si)));
        let plain = s.unit.display == s.unit.si && s.unit.scale == 1.0 && s.unit.offset == 0.0;
        if !plain {
            a += &format!(" displayUnit=\"{}\"", escape(s.unit.display));
        }
        if has_start {
            let start = s
                .start
                .unwrap_or_else(|| reg.read(m, d, &o, gw_core::signals::SignalId(id as u32)));
            a += &format!(" start=\"{}\"", number(start));
        }
        x += &a;
        x += "/>\n";
    }
    x += "  </ModelVariables>\n  <ModelStructure>\n";
    for id in &outputs {
        x += &format!("    <Output valueReference=\"{id}\"/>\n");
    }
    for id in &initial_unknowns {
        x += &format!("    <InitialUnknown valueReference=\"{id}\"/>\n");
    }
    x += "  </ModelStructure>\n</fmiModelDescription>\n";
    x
}

/// The model description of `m`, settling it first for the values of its fixed parameters.
pub fn for_model(m: &Model, name: &str) -> Result<String, gw_run::RunError> {
    let p = gw_run::Prepared::new(m.clone())?;
    let mut d = p.settled().clone();
    Ok(model_description(p.model(), &mut d, name))
}
