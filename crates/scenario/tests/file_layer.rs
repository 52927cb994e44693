//! Tests of the file layer: units, spans and line numbers, unknown keys, overrides, the
//! built-in parameter file and the example scenarios.

use gw_core::hydraulics::Element;
use gw_core::Model;
use gw_scenario::doc::{Doc, FileError};
use gw_scenario::scenario::{self, BUILTIN_NAME};
use gw_scenario::units::{accepted, to_si, Dim};
use gw_scenario::{quayside, Error, BUILTIN_PARAMS};
use std::path::Path;

const ALL_DIMS: [Dim; 27] = [
    Dim::Length,
    Dim::Mass,
    Dim::Time,
    Dim::Angle,
    Dim::AngularSpeed,
    Dim::Speed,
    Dim::Pressure,
    Dim::Volume,
    Dim::Flow,
    Dim::Area,
    Dim::Force,
    Dim::Stiffness,
    Dim::Damping,
    Dim::Inertia,
    Dim::Density,
    Dim::Viscosity,
    Dim::Displacement,
    Dim::Frequency,
    Dim::PerSecond,
    Dim::PerSecond2,
    Dim::Dimensionless,
    Dim::Temperature,
    Dim::Leakage,
    Dim::Acceleration,
    Dim::Torque,
    Dim::RotStiffness,
    Dim::RotDamping,
];

fn doc(text: &str) -> Doc {
    Doc::parse(text, "t.toml", Path::new(".")).expect("test document parses")
}

fn file_err(e: Error) -> FileError {
    match e {
        Error::File(f) => f,
        other => panic!("expected a file error, got {other:?}"),
    }
}

fn builtin() -> Doc {
    Doc::parse(BUILTIN_PARAMS, BUILTIN_NAME, Path::new(".")).unwrap()
}

/// A scenario parsed from `text` (relative paths against the workspace's scenarios/).
fn scenario_of(text: &str) -> Result<gw_scenario::Scenario, Error> {
    let d = Doc::parse(text, "s.toml", &workspace().join("scenarios"))?;
    scenario::from_doc(&d)
}

fn workspace() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn accumulator(m: &Model) -> &gw_core::hydraulics::Accumulator {
    m.luffing()
        .elements
        .iter()
        .find_map(|e| match e {
            Element::Accumulator(a) => Some(a),
            _ => None,
        })
        .expect("an accumulator")
}

const SHORT: &str = "[scenario]\nname = \"t\"\nduration = 1\n";

// ---------------------------------------------------------------------------------------------
// Units
// ---------------------------------------------------------------------------------------------

#[test]
fn every_dimension_accepts_its_si_unit_unchanged() {
    for dim in ALL_DIMS {
        let units = accepted(dim);
        assert!(units.contains(&dim.si()), "{dim:?}: {units:?}");
        assert_eq!(to_si(2.5, dim.si(), dim).unwrap(), 2.5, "{dim:?}");
        for u in units {
            let v = to_si(1.0, u, dim).unwrap();
            assert!(v.is_finite() && v != 0.0, "{dim:?} {u}: {v}");
        }
    }
}

#[test]
fn unit_errors_list_the_accepted_units() {
    for dim in ALL_DIMS {
        let e = to_si(1.0, "furlong", dim).unwrap_err();
        assert!(e.contains("furlong"), "{e}");
        assert!(e.contains(dim.si()), "{e}");
        for u in accepted(dim) {
            assert!(e.contains(u), "{dim:?}: `{u}` missing from: {e}");
        }
    }
    // a unit of another dimension is refused, not converted
    let e = to_si(3.0, "bar", Dim::Length).unwrap_err();
    assert!(e.contains("m, mm, cm"), "{e}");
    assert!(to_si(3.0, "m", Dim::Pressure).is_err());
    assert!(to_si(3.0, "deg", Dim::AngularSpeed).is_err());
    // surrounding blanks are tolerated, case is not ("Bar" is not a unit)
    assert_eq!(to_si(1.0, " bar ", Dim::Pressure).unwrap(), 1e5);
    assert!(to_si(1.0, "Bar", Dim::Pressure).is_err());
}

#[test]
fn unit_definitions() {
    use std::f64::consts::PI;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    let cases: &[(f64, &str, Dim, f64)] = &[
        (1.0, "bar", Dim::Pressure, 1e5),
        (1.0, "MPa", Dim::Pressure, 1e6),
        (1.0, "mm", Dim::Length, 1e-3),
        (1.0, "t", Dim::Mass, 1e3),
        (1.0, "min", Dim::Time, 60.0),
        (180.0, "deg", Dim::Angle, PI),
        (60.0, "rpm", Dim::AngularSpeed, 2.0 * PI),
        (60.0, "m/min", Dim::Speed, 1.0),
        (60_000.0, "l/min", Dim::Flow, 1e-3 * 1000.0),
        (1000.0, "l", Dim::Volume, 1.0),
        (1.0, "Hz", Dim::Frequency, 2.0 * PI),
        (1.0, "cSt", Dim::Viscosity, 1e-6),
        (2.0 * PI, "m3/rev", Dim::Displacement, 1.0),
        (0.0, "degC", Dim::Temperature, 273.15),
        (100.0, "%", Dim::Dimensionless, 1.0),
        (1.0, "kN", Dim::Force, 1e3),
        (1.0, "l/(min*bar)", Dim::Leakage, 1e-3 / 60.0 / 1e5),
    ];
    for &(v, u, dim, si) in cases {
        let got = to_si(v, u, dim).unwrap();
        assert!(close(got, si), "{v} {u} = {got}, want {si}");
    }
}

#[test]
fn unit_error_in_a_file_names_line_and_key() {
    let d = doc("[a]\nx = 1\n\n[b]\nlength = { value = 3, unit = \"bar\", source = \"s\" }\n");
    let e = d.num("b.length", Dim::Length).unwrap_err();
    assert_eq!(
        (e.file.as_str(), e.line, e.key.as_str()),
        ("t.toml", 5, "b.length")
    );
    assert!(e.message.contains("bar") && e.message.contains("mm"), "{e}");
    assert!(e.to_string().starts_with("t.toml:5: b.length: "), "{e}");
    // plain numbers are in SI, { value } without unit too
    let d = doc("a = 3\nb = { value = 4 }\nc = { value = 5, unit = \"mm\" }\n");
    assert_eq!(d.num("a", Dim::Length).unwrap(), 3.0);
    assert_eq!(d.num("b", Dim::Length).unwrap(), 4.0);
    assert_eq!(d.num("c", Dim::Length).unwrap(), 5e-3);
    // vectors share one unit
    let d = doc("v = { value = [1, 2, 3], unit = \"cm\" }\nw = [1, 2]\n");
    assert_eq!(d.vec("v", Dim::Length, 3).unwrap(), vec![0.01, 0.02, 0.03]);
    let e = d.vec("w", Dim::Length, 3).unwrap_err();
    assert!(e.message.contains("expected 3 numbers, got 2"), "{e}");
    assert_eq!(e.line, 2);
}

#[test]
fn value_errors_name_the_key() {
    let d = doc("[p]\nn = \"heavy\"\nm = { value = \"3\", unit = \"kg\" }\nk = { value = 3, unit = \"kg\", colour = \"red\" }\nneg = -2\nnan = nan\n");
    for (key, word, line) in [
        ("p.n", "number", 2),
        ("p.m", "`value` must be a number", 3),
        ("p.k", "colour", 4),
        ("p.nan", "finite", 6),
    ] {
        let e = d.num(key, Dim::Mass).unwrap_err();
        assert_eq!((e.key.as_str(), e.line), (key, line), "{e}");
        assert!(e.message.contains(word), "{e}");
    }
    let e = d.pos("p.neg", Dim::Mass).unwrap_err();
    assert!(e.message.contains("positive") && e.line == 5, "{e}");
    let e = d.nonneg("p.neg", Dim::Mass).unwrap_err();
    assert!(e.message.contains("negative"), "{e}");
}

#[test]
fn missing_keys_point_at_the_enclosing_table() {
    let d = doc("top = 1\n\n[a]\nx = 1\n\n[a.b]\ny = 2\n");
    let e = d.num("a.b.z", Dim::Length).unwrap_err();
    assert_eq!((e.line, e.key.as_str()), (6, "a.b.z"), "{e}");
    assert!(e.message.contains("missing"), "{e}");
    let e = d.num("a.q.z", Dim::Length).unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    let e = d.str("nowhere").unwrap_err();
    assert_eq!(e.line, 1, "{e}");
}

#[test]
fn syntax_errors_name_line_and_key() {
    let e = Doc::parse("[a]\nx = 1\ny = 2 m\n", "s.toml", Path::new(".")).unwrap_err();
    assert_eq!(
        (e.file.as_str(), e.line, e.key.as_str()),
        ("s.toml", 3, "a.y"),
        "{e}"
    );
    assert!(e.message.contains("syntax"), "{e}");
    let e = Doc::parse("x = 1\n[a\n", "s.toml", Path::new(".")).unwrap_err();
    assert_eq!((e.line, e.key.as_str()), (2, "a"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// Unknown keys
// ---------------------------------------------------------------------------------------------

#[test]
fn check_unused_reports_the_first_unknown_key_with_its_line() {
    let text = "[a]\nx = 1\nzeta = 2\n\n[b]\ny = { value = 1, unit = \"m\" }\nalpha = { value = 1, unit = \"m\" }\n";
    let d = doc(text);
    d.num("a.x", Dim::Length).unwrap();
    d.num("b.y", Dim::Length).unwrap();
    let e = d.check_unused().unwrap_err();
    // zeta comes first in the file although alpha sorts first
    assert_eq!((e.key.as_str(), e.line), ("a.zeta", 3), "{e}");
    assert!(e.message.contains("unknown key"), "{e}");
    d.num("a.zeta", Dim::Length).unwrap();
    let e = d.check_unused().unwrap_err();
    // a { value, unit } parameter is one key, not `b.alpha.unit`
    assert_eq!((e.key.as_str(), e.line), ("b.alpha", 7), "{e}");
    d.num("b.alpha", Dim::Length).unwrap();
    d.check_unused().unwrap();
}

#[test]
fn check_unused_covers_arrays_of_tables_and_touched_subtrees() {
    let d = doc("[[e]]\nname = \"a\"\n[[e]]\nname = \"b\"\nnmae = \"c\"\n\n[free]\nanything = 1\n");
    d.str("e[0].name").unwrap();
    d.str("e[1].name").unwrap();
    d.touch("free");
    let e = d.check_unused().unwrap_err();
    assert_eq!((e.key.as_str(), e.line), ("e[1].nmae", 5), "{e}");
}

#[test]
fn unknown_scenario_key_is_refused() {
    let e = file_err(scenario_of(&format!("{SHORT}\n[start]\nstrok = 3\n")).unwrap_err());
    assert_eq!(
        (e.key.as_str(), e.line, e.file.as_str()),
        ("start.strok", 6, "s.toml")
    );
    let e = file_err(scenario_of(&format!("{SHORT}\n[outptu]\nplots = false\n")).unwrap_err());
    assert_eq!((e.key.as_str(), e.line), ("outptu.plots", 6));
}

/// A misspelt key inside an element of an array of tables (`[[motion.sine]]`, `[[payload]]`)
/// is refused like any other, naming the element; the same sections without it are accepted.
#[test]
fn unknown_key_inside_an_array_of_tables_is_refused() {
    let sine = "[[motion.sine]]\ndof = \"roll\"\namplitude = { value = 1, unit = \"deg\" }\nperiod = { value = 8, unit = \"s\" }\n";
    let payload = "[[payload]]\nmass = { value = 50, unit = \"kg\" }\n";
    scenario_of(&format!("{SHORT}\n{sine}\n{payload}")).unwrap();
    let e = file_err(scenario_of(&format!("{SHORT}\n{sine}phse = 1\n")).unwrap_err());
    assert_eq!((e.key.as_str(), e.line), ("motion.sine[0].phse", 9), "{e}");
    assert!(e.message.contains("unknown key"), "{e}");
    let e = file_err(scenario_of(&format!("{SHORT}\n{sine}\n{payload}mas = 3\n")).unwrap_err());
    assert_eq!((e.key.as_str(), e.line), ("payload[0].mas", 12), "{e}");
}

// ---------------------------------------------------------------------------------------------
// Scenarios
// ---------------------------------------------------------------------------------------------

#[test]
fn scenario_defaults() {
    let sc = scenario_of(SHORT).unwrap();
    assert_eq!(sc.name, "t");
    assert_eq!(sc.duration, 1.0);
    assert_eq!(sc.dt, 1e-3);
    assert_eq!(sc.settle_time, 2.0);
    assert_eq!(sc.start.slew, std::f64::consts::FRAC_PI_2);
    assert_eq!((sc.start.luff, sc.start.stroke), (0.0, 5.0));
    assert!(sc.amc && sc.amc_on_time.is_none() && sc.motion_point.is_none());
    assert_eq!(sc.output.log_interval, 0.02);
    assert!(!sc.output.parquet && sc.output.plots);
    assert_eq!(sc.gangway_mode, 1);
    assert!(sc.overrides.is_empty());
    assert!(matches!(sc.excitation, gw_core::motion::Excitation::Still));
    assert_eq!(sc.params, scenario::ParamsSource::Builtin);
    sc.compile().unwrap();
}

#[test]
fn impossible_scenario_values_are_refused() {
    for (table, line, key, word) in [
        (
            "[simulation]",
            "settle_time = -1",
            "simulation.settle_time",
            "out of range",
        ),
        (
            "[simulation]",
            "step = { value = 20, unit = \"ms\" }",
            "simulation.step",
            "0.01 s",
        ),
        (
            "[scenario]",
            "mode = \"harbour\"",
            "scenario.mode",
            "offshore",
        ),
        (
            "[scenario]",
            "gangway_mode = \"ptx\"",
            "scenario.gangway_mode",
            "chm",
        ),
        ("[output]", "format = \"xlsx\"", "output.format", "parquet"),
        (
            "[output]",
            "plots = \"yes\"",
            "output.plots",
            "true or false",
        ),
        (
            "[controller]",
            "amc_on_time = -2",
            "controller.amc_on_time",
            "out of range",
        ),
        ("[motion.ramp]", "b = 1", "motion.ramp.a", "missing"),
        (
            "[[motion.sine]]",
            "dof = \"roll\"\nperiod = 0\namplitude = 0.1",
            "motion.sine[0].period",
            "out of range",
        ),
    ] {
        let text = format!(
            "[scenario]\nname = \"t\"\nduration = 1\n{}\n{line}\n",
            if table == "[scenario]" { "" } else { table }
        );
        let e = file_err(scenario_of(&text).unwrap_err());
        assert_eq!(e.key, key, "{e}");
        assert!(e.message.contains(word), "{e}");
        assert!(e.line >= 4, "{e}");
    }
}

#[test]
fn log_interval_must_be_a_multiple_of_the_step() {
    let e = file_err(
        scenario_of(&format!("{SHORT}[output]\nlog_interval = {{ value = 25, unit = \"ms\" }}\n[simulation]\nstep = {{ value = 2, unit = \"ms\" }}\n"))
            .unwrap_err(),
    );
    assert_eq!((e.key.as_str(), e.line), ("output.log_interval", 5), "{e}");
    assert!(e.message.contains("multiple"), "{e}");
    // 24 ms on a 2 ms step is fine (the scan time is not: 23 ms)
    let sc = scenario_of(&format!("{SHORT}[output]\nlog_interval = {{ value = 24, unit = \"ms\" }}\n[simulation]\nstep = {{ value = 2, unit = \"ms\" }}\n")).unwrap();
    // the step the scenario chose is blamed, at its line, naming the scan time it must divide
    let e = file_err(sc.compile().unwrap_err());
    assert_eq!((e.key.as_str(), e.line), ("simulation.step", 7), "{e}");
    assert!(e.message.contains("scan time 0.023 s"), "{e}");
    assert_eq!(e.file, "s.toml");
}

#[test]
fn core_errors_about_scenario_keys_name_the_scenario_line() {
    let sc = scenario_of(&format!(
        "{SHORT}\n[start]\nstroke = {{ value = 11, unit = \"m\" }}\n"
    ))
    .unwrap();
    let e = file_err(sc.compile().unwrap_err());
    assert_eq!(
        (e.file.as_str(), e.line, e.key.as_str()),
        ("s.toml", 6, "start.stroke"),
        "{e}"
    );
}

// ---------------------------------------------------------------------------------------------
// Overrides
// ---------------------------------------------------------------------------------------------

/// One key switches a drive between the hydraulic model and the thesis's ideal velocity drive;
/// the hydraulic keys stay checked either way.
#[test]
fn drive_model_switch_by_override() {
    let full = scenario_of(SHORT).unwrap().compile().unwrap();
    assert!(full.tls_hyd.is_some() && full.slew_hyd.is_some() && full.active[0]);
    let m = scenario_of(&format!(
        "{SHORT}[overrides]\n\"drives.slewing.model\" = \"velocity\"\n\"drives.telescoping.model\" = \"velocity\"\n"
    ))
    .unwrap()
    .compile()
    .unwrap();
    assert!(m.tls_hyd.is_none() && m.slew_hyd.is_none() && !m.active[0]);
    assert!(m.n_states < full.n_states);
    let e = scenario_of(&format!(
        "{SHORT}[overrides]\n\"drives.slewing.model\" = \"electric\"\n"
    ))
    .unwrap()
    .compile()
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("drives.slewing.model") && msg.contains("velocity"),
        "{msg}"
    );
}

#[test]
fn overrides_replace_values_in_si() {
    let base = scenario_of(SHORT).unwrap().compile().unwrap();
    let builtin = builtin();
    let pre_builtin = builtin
        .num("hydraulics.luffing.elements[2].precharge", Dim::Pressure)
        .unwrap();
    assert_eq!(accumulator(&base).precharge, pre_builtin);
    assert_ne!(
        pre_builtin, 120e5,
        "pick an override that changes something"
    );
    for key in [
        "\"hydraulics.luffing.elements[2].precharge\"",
        "\"hydraulics.luffing.elements[accumulator].precharge\"",
    ] {
        let sc = scenario_of(&format!(
            "{SHORT}[overrides]\n{key} = {{ value = 120, unit = \"bar\" }}\n"
        ))
        .unwrap();
        assert_eq!(sc.overrides.len(), 1);
        assert_eq!(sc.overrides[0].line, 5);
        let m = sc.compile().unwrap();
        assert_eq!(accumulator(&m).precharge, 120e5, "{key}");
        // nothing else changed
        let mut m2 = m.clone();
        if let Some(Element::Accumulator(a)) = m2.circuits[0]
            .elements
            .iter_mut()
            .find(|e| matches!(e, Element::Accumulator(_)))
        {
            a.precharge = pre_builtin;
            a.fluid_density = accumulator(&base).fluid_density;
        }
        assert_eq!(
            m2, base,
            "{key}: the override changed more than the precharge"
        );
    }
}

#[test]
fn nested_and_quoted_override_keys_are_the_same() {
    let skydrol_density = builtin()
        .num("fluids.skydrol5.density", Dim::Density)
        .unwrap();
    let nested = scenario_of(&format!(
        "{SHORT}[overrides]\nhydraulics.luffing.fluid = \"skydrol5\"\nmechanics.boom.mass = {{ value = 10, unit = \"t\" }}\n"
    ))
    .unwrap();
    let quoted = scenario_of(&format!(
        "{SHORT}[overrides]\n\"hydraulics.luffing.fluid\" = \"skydrol5\"\n\"mechanics.boom.mass\" = {{ value = 10000, unit = \"kg\" }}\n"
    ))
    .unwrap();
    let (a, b) = (nested.compile().unwrap(), quoted.compile().unwrap());
    assert_eq!(a, b);
    assert_eq!(a.circuits[0].fluid.name, "skydrol5");
    assert_eq!(a.circuits[0].fluid.density, skydrol_density);
    assert_eq!(a.mech.boom.mass, 1e4);
}

#[test]
fn controller_keys_override_the_parameter_file() {
    let sc = scenario_of(&format!(
        "{SHORT}[controller]\namc = false\nluffing_kp = {{ value = 3.5, unit = \"1/s\" }}\n"
    ))
    .unwrap();
    assert!(!sc.amc);
    let m = sc.compile().unwrap();
    assert_eq!(m.plc.luff.kp, 3.5);
    assert!(!m.plc.amc_enabled);
}

#[test]
fn envelope_and_response_keys_from_the_controller_table() {
    use gw_core::control::safety::Action;
    // defaults of the parameter file
    let m = scenario_of(SHORT).unwrap().compile().unwrap();
    let r = m.plc.supervisor.responses;
    assert_eq!(
        (r.position, r.supply, r.mru, r.tip_acceleration),
        (Action::Stop, Action::Stop, Action::Stop, Action::Warn)
    );
    assert_eq!(m.plc.safety.supply_alarm, 155e5);
    assert!((m.plc.zone[0] - 2.5f64.to_radians()).abs() < 1e-15);
    assert_eq!(m.plc.zone[1], 1.0);
    assert_eq!(m.plc.safety.tip_acceleration, [0.359, 1.105, 1.284]);
    // scenario overrides reach the new keys
    let sc = scenario_of(&format!(
        "{SHORT}[controller]\nposition_response = \"retract\"\nsupply_alarm = {{ value = 140, unit = \"bar\" }}\ntelescoping_max_rate = 5\n"
    ))
    .unwrap();
    let m = sc.compile().unwrap();
    assert_eq!(m.plc.supervisor.responses.position, Action::Retract);
    assert_eq!(m.plc.safety.supply_alarm, 140e5);
    assert_eq!(m.plc.max_rate[1], 5.0);
    // an unknown response names the key and the choices
    let sc = scenario_of(&format!("{SHORT}[controller]\nmru_response = \"halt\"\n")).unwrap();
    let e = file_err(sc.compile().unwrap_err());
    assert_eq!(e.key, "controller.mru_response", "{e}");
    assert!(e.message.contains("\"stop\""), "{e}");
    // alarm above warning is refused
    let sc = scenario_of(&format!(
        "{SHORT}[controller]\nsupply_alarm = {{ value = 200, unit = \"bar\" }}\n"
    ))
    .unwrap();
    let e = file_err(sc.compile().unwrap_err());
    assert_eq!(e.key, "controller.supply_alarm", "{e}");
}

#[test]
fn override_errors_name_the_scenario_file_and_line() {
    // a key the parameter file does not have
    let sc = scenario_of(&format!(
        "{SHORT}[overrides]\n\"mechanics.boom.mas\" = 9000\n"
    ))
    .unwrap();
    let e = file_err(sc.compile().unwrap_err());
    assert_eq!(
        (e.file.as_str(), e.line, e.key.as_str()),
        ("s.toml", 5, "mechanics.boom.mas"),
        "{e}"
    );
    // an element name that does not exist
    let sc = scenario_of(&format!(
        "{SHORT}[overrides]\n\n\"hydraulics.luffing.elements[acc].precharge\" = 1e7\n"
    ))
    .unwrap();
    let e = file_err(sc.compile().unwrap_err());
    assert_eq!((e.file.as_str(), e.line), ("s.toml", 6), "{e}");
    assert!(e.message.contains("accumulator"), "lists the names: {e}");
    // a bad value in an override: the scenario's line, not the parameter file's
    let sc = scenario_of(&format!(
        "{SHORT}[overrides]\n\"mechanics.boom.mass\" = {{ value = 3, unit = \"bar\" }}\n"
    ))
    .unwrap();
    let e = file_err(sc.compile().unwrap_err());
    assert_eq!(
        (e.file.as_str(), e.line, e.key.as_str()),
        ("s.toml", 5, "mechanics.boom.mass"),
        "{e}"
    );
    assert!(e.message.contains("kg"), "{e}");
    let sc = scenario_of(&format!("{SHORT}[controller]\nscan_time = -1\n")).unwrap();
    let e = file_err(sc.compile().unwrap_err());
    assert_eq!(
        (e.file.as_str(), e.line, e.key.as_str()),
        ("s.toml", 5, "controller.scan_time"),
        "{e}"
    );
    // an override table with an unknown field
    let sc = scenario_of(&format!(
        "{SHORT}[overrides]\n\"mechanics.boom.mass\" = {{ value = 3, unti = \"t\" }}\n"
    ))
    .unwrap();
    let e = file_err(sc.compile().unwrap_err());
    assert_eq!((e.file.as_str(), e.line), ("s.toml", 5), "{e}");
}

#[test]
fn doc_set_refuses_keys_that_do_not_exist() {
    let mut d = doc("[a]\nx = 1\n");
    let v = doc("v = 2\n").find("v").unwrap().clone();
    d.set("a.x", v.clone()).unwrap();
    assert_eq!(d.num("a.x", Dim::Length).unwrap(), 2.0);
    assert!(d.set("a.y", v.clone()).unwrap_err().contains("a.y"));
    assert!(d.set("b.x", v).unwrap_err().contains("`b`"));
    let d = doc("[[e]]\nname = \"p\"\n[[e]]\nname = \"q\"\n");
    assert_eq!(d.canonical("e[q].name").unwrap(), "e[1].name");
    assert_eq!(d.canonical("e[0].name").unwrap(), "e[0].name");
    assert!(d.canonical("e[r].name").unwrap_err().contains("p, q"));
}

// ---------------------------------------------------------------------------------------------
// The built-in parameter file
// ---------------------------------------------------------------------------------------------

fn walk(path: &str, v: &toml::Value, f: &mut impl FnMut(&str, &toml::Table)) {
    match v {
        toml::Value::Table(t) => {
            f(path, t);
            for (k, c) in t {
                walk(&format!("{path}.{k}"), c, f);
            }
        }
        toml::Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                walk(&format!("{path}[{i}]"), c, f);
            }
        }
        _ => {}
    }
}

#[test]
fn every_builtin_parameter_has_a_unit_and_a_source() {
    let root = toml::Value::Table(toml::from_str::<toml::Table>(BUILTIN_PARAMS).unwrap());
    let mut n = 0;
    let mut bad = Vec::new();
    walk("", &root, &mut |path, t| {
        if t.contains_key("value") {
            n += 1;
            match t.get("source").and_then(|s| s.as_str()) {
                Some(s) if !s.trim().is_empty() => {}
                _ => bad.push(format!("{path}: no source")),
            }
            match t.get("unit").and_then(|s| s.as_str()) {
                Some(u) if !u.trim().is_empty() => {}
                _ => bad.push(format!("{path}: no unit")),
            }
        }
    });
    assert!(n > 100, "only {n} parameters found");
    assert!(bad.is_empty(), "{bad:#?}");
}

#[test]
fn builtin_parameter_file_is_read_completely() {
    let d = builtin();
    let gw = gw_scenario::params::gangway(&d).unwrap();
    d.check_unused().unwrap();
    assert_eq!(gw.name, "Kenz EH 16-26/1800 O.S. GW");
    // the file is what `params/` holds
    let on_disk = std::fs::read_to_string(workspace().join("params/kenz_eh16_26.toml")).unwrap();
    assert_eq!(on_disk, BUILTIN_PARAMS);
}

// ---------------------------------------------------------------------------------------------
// Example scenarios and the quayside catalogue
// ---------------------------------------------------------------------------------------------

#[test]
fn example_scenarios_compile() {
    let dir = workspace().join("scenarios");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let sc = scenario::read(&p).unwrap_or_else(|e| panic!("{e}"));
            sc.compile().unwrap_or_else(|e| panic!("{e}"));
            assert!(sc.duration <= 60.0, "{}: keep examples short", p.display());
            n += 1;
        }
    }
    assert!(n >= 3);
}

#[test]
fn example_13100_is_the_catalogue_test() {
    let file = scenario::read(&workspace().join("scenarios/quayside_13100.toml")).unwrap();
    let cat = quayside::scenario("13100").unwrap();
    assert_eq!(file.compile().unwrap(), cat.compile().unwrap());
}

#[test]
fn example_with_overrides_changes_fluid_and_accumulators() {
    let sc = scenario::read(&workspace().join("scenarios/skydrol_large_accumulator.toml")).unwrap();
    let m = sc.compile().unwrap();
    let b = builtin();
    assert_eq!(m.luffing().fluid.name, "skydrol5");
    assert_eq!(
        m.luffing().fluid.density,
        b.num("fluids.skydrol5.density", Dim::Density).unwrap()
    );
    // 2 accumulators of 80 l at 140 bar (the file's values)
    let a = accumulator(&m);
    assert!((a.volume - 2.0 * 80e-3).abs() < 1e-15, "{}", a.volume);
    assert_eq!(a.precharge, 140e5);
    assert_eq!(m.plc.luff.kp, 2.5);
}

#[test]
fn catalogue_ids() {
    let ids = quayside::all_2d_ids();
    assert_eq!(ids.len(), 12);
    for id in &ids {
        let t = quayside::spec(&id.to_string()).unwrap();
        assert!(t.actuator == 1 || t.actuator == 3);
        let sc = quayside::scenario(&id.to_string()).unwrap();
        assert_eq!(sc.duration, t.duration);
        sc.compile().unwrap();
    }
    for id in quayside::slewing_ids() {
        quayside::scenario(&id.to_string())
            .unwrap()
            .compile()
            .unwrap();
    }
    // loads: CHM tests carry the 1000 kg hook, heave tests 500 kg, PTM tests none
    for (id, load) in [
        ("21100", 1000.0),
        ("14050", 500.0),
        ("11100", 0.0),
        ("13100", 0.0),
    ] {
        let m = quayside::scenario(id).unwrap().compile().unwrap();
        assert_eq!(m.hook.as_ref().map_or(0.0, |h| h.mass), load, "{id}");
        assert!(m.mech.payloads.is_empty());
    }
    let heave = quayside::scenario("14100").unwrap().compile().unwrap();
    assert!((heave.initial.luff.to_degrees() - 10.0).abs() < 1e-12);
    assert_eq!(quayside::all_ids().len(), 20);
    for bad in [
        "13101", "33100", "23100", "22100", "24100", "15100", "abc", "1310", "131000", "03100",
    ] {
        match quayside::scenario(bad) {
            Err(Error::Test(m)) => assert!(m.contains(quayside::ID_HELP), "{bad}: {m}"),
            other => panic!("{bad}: {other:?}"),
        }
    }
}
