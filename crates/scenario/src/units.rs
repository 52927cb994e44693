//! Units accepted in parameter and scenario files, converted to SI at load time (the only
//! place where non-SI units exist, `docs/conventions.md`).

pub use gw_core::dim::Dim;

const TAU: f64 = 2.0 * std::f64::consts::PI;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// (unit, dimension, factor, offset): SI = value·factor + offset.
const UNITS: &[(&str, Dim, f64, f64)] = &[
    ("m", Dim::Length, 1.0, 0.0),
    ("mm", Dim::Length, 1e-3, 0.0),
    ("cm", Dim::Length, 1e-2, 0.0),
    ("kg", Dim::Mass, 1.0, 0.0),
    ("t", Dim::Mass, 1e3, 0.0),
    ("s", Dim::Time, 1.0, 0.0),
    ("ms", Dim::Time, 1e-3, 0.0),
    ("min", Dim::Time, 60.0, 0.0),
    ("h", Dim::Time, 3600.0, 0.0),
    ("rad", Dim::Angle, 1.0, 0.0),
    ("deg", Dim::Angle, DEG, 0.0),
    ("rad/s", Dim::AngularSpeed, 1.0, 0.0),
    ("deg/s", Dim::AngularSpeed, DEG, 0.0),
    ("rpm", Dim::AngularSpeed, TAU / 60.0, 0.0),
    ("m/s", Dim::Speed, 1.0, 0.0),
    ("m/min", Dim::Speed, 1.0 / 60.0, 0.0),
    ("mm/s", Dim::Speed, 1e-3, 0.0),
    ("Pa", Dim::Pressure, 1.0, 0.0),
    ("kPa", Dim::Pressure, 1e3, 0.0),
    ("MPa", Dim::Pressure, 1e6, 0.0),
    ("GPa", Dim::Pressure, 1e9, 0.0),
    ("bar", Dim::Pressure, 1e5, 0.0),
    ("m3", Dim::Volume, 1.0, 0.0),
    ("l", Dim::Volume, 1e-3, 0.0),
    ("L", Dim::Volume, 1e-3, 0.0),
    ("cm3", Dim::Volume, 1e-6, 0.0),
    ("m3/s", Dim::Flow, 1.0, 0.0),
    ("l/min", Dim::Flow, 1e-3 / 60.0, 0.0),
    ("L/min", Dim::Flow, 1e-3 / 60.0, 0.0),
    ("m3/min", Dim::Flow, 1.0 / 60.0, 0.0),
    ("m2", Dim::Area, 1.0, 0.0),
    ("cm2", Dim::Area, 1e-4, 0.0),
    ("mm2", Dim::Area, 1e-6, 0.0),
    ("N", Dim::Force, 1.0, 0.0),
    ("kN", Dim::Force, 1e3, 0.0),
    ("N/m", Dim::Stiffness, 1.0, 0.0),
    ("kN/m", Dim::Stiffness, 1e3, 0.0),
    ("N*s/m", Dim::Damping, 1.0, 0.0),
    ("kN*s/m", Dim::Damping, 1e3, 0.0),
    ("kg*m2", Dim::Inertia, 1.0, 0.0),
    ("t*m2", Dim::Inertia, 1e3, 0.0),
    ("kg/m3", Dim::Density, 1.0, 0.0),
    ("m2/s", Dim::Viscosity, 1.0, 0.0),
    ("cSt", Dim::Viscosity, 1e-6, 0.0),
    ("mm2/s", Dim::Viscosity, 1e-6, 0.0),
    ("m3/rad", Dim::Displacement, 1.0, 0.0),
    ("m3/rev", Dim::Displacement, 1.0 / TAU, 0.0),
    ("cm3/rev", Dim::Displacement, 1e-6 / TAU, 0.0),
    ("rad/s", Dim::Frequency, 1.0, 0.0),
    ("Hz", Dim::Frequency, TAU, 0.0),
    ("1/s", Dim::PerSecond, 1.0, 0.0),
    ("1/s2", Dim::PerSecond2, 1.0, 0.0),
    ("-", Dim::Dimensionless, 1.0, 0.0),
    ("%", Dim::Dimensionless, 0.01, 0.0),
    ("K", Dim::Temperature, 1.0, 0.0),
    ("degC", Dim::Temperature, 1.0, 273.15),
    ("m3/(s*Pa)", Dim::Leakage, 1.0, 0.0),
    ("l/(min*bar)", Dim::Leakage, 1e-3 / 60.0 / 1e5, 0.0),
    ("m/s2", Dim::Acceleration, 1.0, 0.0),
    ("N*m", Dim::Torque, 1.0, 0.0),
    ("kN*m", Dim::Torque, 1e3, 0.0),
    ("N*m/rad", Dim::RotStiffness, 1.0, 0.0),
    ("kN*m/rad", Dim::RotStiffness, 1e3, 0.0),
    ("N*m/deg", Dim::RotStiffness, 1.0 / DEG, 0.0),
    ("N*m*s/rad", Dim::RotDamping, 1.0, 0.0),
    ("kN*m*s/rad", Dim::RotDamping, 1e3, 0.0),
];

/// Converts `value` in `unit` to SI for dimension `dim`; `Err` lists the accepted units.
pub fn to_si(value: f64, unit: &str, dim: Dim) -> Result<f64, String> {
    let unit = unit.trim();
    for &(u, d, f, o) in UNITS {
        if u == unit && d == dim {
            return Ok(value * f + o);
        }
    }
    Err(format!(
        "unit `{unit}` is not a unit of {}; use one of: {}",
        dim.si(),
        accepted(dim).join(", ")
    ))
}

/// Largest magnitude |value| accepted for a number of dimension `dim`, in SI: the guard every
/// number of a scenario or parameter file passes before any key-specific check, generous for
/// a gangway on a vessel (several orders of magnitude above every value of the built-in file)
/// and far below floating-point overflow, so sums and squares of accepted values stay finite.
/// The table is in `docs/parameters.md` §Bounds.
pub fn max_magnitude(dim: Dim) -> f64 {
    use Dim::*;
    match dim {
        Length => 1e4,         // 10 km: coordinates on any vessel, any rope
        Mass => 1e7,           // 10 000 t
        Time => 1e7,           // 116 days
        Angle => 4.0 * TAU,    // four turns
        AngularSpeed => 1e4,   // 95 000 rpm
        Speed => 1e3,          // 1 km/s
        Pressure => 1e12,      // 1 TPa (bulk moduli: oil 1-2 GPa, diamond 0.44 TPa)
        Volume => 1e3,         // 1000 m³
        Flow => 1e2,           // 100 m³/s
        Area => 1e3,           // 1000 m²
        Force => 1e10,         // 10 GN
        Stiffness => 1e13,     // N/m
        Damping => 1e12,       // N·s/m
        Inertia => 1e11,       // kg·m²
        Density => 1e5,        // kg/m³ (the densest element is 22 600 kg/m³)
        Viscosity => 1.0,      // m²/s (a million cSt)
        Displacement => 1.0,   // m³/rad
        Frequency => 1e6,      // rad/s
        PerSecond => 1e9,      // 1/s
        PerSecond2 => 1e12,    // 1/s²
        Dimensionless => 1e16, // above 2⁵³, the largest seed
        Temperature => 1e4,    // K
        Leakage => 1.0,        // m³/(s·Pa)
        Acceleration => 1e5,   // m/s²
        Torque => 1e10,        // N·m
        RotStiffness => 1e13,  // N·m/rad
        RotDamping => 1e12,    // N·m·s/rad
    }
}

/// Units accepted for a dimension.
pub fn accepted(dim: Dim) -> Vec<&'static str> {
    UNITS.iter().filter(|u| u.1 == dim).map(|u| u.0).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions() {
        assert_eq!(to_si(300.0, "bar", Dim::Pressure).unwrap(), 300e5);
        assert!((to_si(905.0, "l/min", Dim::Flow).unwrap() - 0.015083).abs() < 1e-6);
        assert!((to_si(1785.0, "rpm", Dim::AngularSpeed).unwrap() - 186.925).abs() < 1e-3);
        assert!((to_si(40.0, "degC", Dim::Temperature).unwrap() - 313.15).abs() < 1e-12);
        let e = to_si(1.0, "bar", Dim::Length).unwrap_err();
        assert!(e.contains("mm"), "{e}");
    }
}
