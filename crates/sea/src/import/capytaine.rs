//! Capytaine datasets written as NetCDF (`cpt.export_dataset(path, ds, format="netcdf")`, or
//! xarray `to_netcdf` after `cpt.io.xarray.separate_complex_values`).
//!
//! Source convention: x(t) = Re{X·e^{−iωt}} (phase lag), `wave_direction` = propagation
//! direction [rad] from +x counter-clockwise, axes x forward / y port / z up, RAO in m/m and
//! rad/m at the rotation centre, phase relative to the incident wave at the mesh origin.
//! Conversion: X_int = conj(X)·e^{+ik(x_c cos β + y_c sin β)}, which moves the phase reference
//! to the rotation centre (x_c, y_c). Complex arrays are stored with an extra `complex`
//! dimension (coordinate `["re", "im"]`).
//!
//! The `RAO` variable is used when present; otherwise the RAO is solved from the dataset's
//! coefficients as Capytaine's `post_pro.rao` does:
//! [−ω²(M + A(ω)) − iωB(ω) + C]·X = F_exc (no additional damping).

use std::path::Path;

use netcdf_reader::{NcAttrValue, NcFile};
use num_complex::Complex64;

use crate::error::{Result, SeaError};
use crate::rao::{Dof, Rao, RaoConvention, RaoFormat, RaoSource, RaoTable, ValidationOptions};
use crate::wave::{omega_from_wavenumber, wavenumber, G};

/// Options of [`read_capytaine_nc_with`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CapytaineOptions {
    /// Vessel coordinates [m] of the mesh origin (x from AP, y from CL, z from BL). `None`:
    /// the file's `gw_sea_mesh_origin_in_vessel` attribute; a file without it is refused
    /// unless [`CapytaineOptions::allow_mesh_coordinates`].
    pub mesh_origin_in_vessel: Option<[f64; 3]>,
    /// Accept a file without `gw_sea_mesh_origin_in_vessel` (and no `mesh_origin_in_vessel`
    /// option): the reference point then stays in mesh coordinates (noted in the source
    /// notes), for a caller that sets the reference point itself
    /// ([`crate::Rao::set_reference_point`]).
    pub allow_mesh_coordinates: bool,
    /// Port/starboard symmetric hull. `None`: the file's `gw_sea_symmetric` attribute if
    /// present, else false.
    pub symmetric: Option<bool>,
    /// Physical checks run after the import.
    pub validation: ValidationOptions,
}

/// Reads the RAOs of a Capytaine NetCDF dataset with the default options.
pub fn read_capytaine_nc(path: impl AsRef<Path>) -> Result<Rao> {
    read_capytaine_nc_with(path, &CapytaineOptions::default())
}

/// A variable read as f64 with its dimension names and sizes (row-major data).
struct NcArray {
    name: String,
    dims: Vec<(String, usize)>,
    data: Vec<f64>,
}

impl NcArray {
    fn has_dim(&self, d: &str) -> bool {
        self.dims.iter().any(|(n, _)| n == d)
    }

    /// Flat index for named indices; dimensions not named must have size 1.
    fn index(&self, file: &str, idx: &[(&str, usize)]) -> Result<usize> {
        let mut flat = 0usize;
        for (name, size) in &self.dims {
            let i = match idx.iter().find(|(n, _)| n == name) {
                Some((_, i)) => *i,
                None if *size == 1 => 0,
                None => {
                    return Err(SeaError::NetCdf {
                        file: file.into(),
                        message: format!(
                            "variable `{}` has dimension `{name}` of size {size}; only one value is supported (select it before export)",
                            self.name
                        ),
                    })
                }
            };
            if i >= *size {
                return Err(SeaError::NetCdf {
                    file: file.into(),
                    message: format!(
                        "variable `{}`: index {i} out of range for dimension `{name}` of size {size} (coordinate and dimension lengths disagree)",
                        self.name
                    ),
                });
            }
            flat = flat * size + i;
        }
        Ok(flat)
    }

    fn get(&self, file: &str, idx: &[(&str, usize)]) -> Result<f64> {
        Ok(self.data[self.index(file, idx)?])
    }
}

fn nc_err(file: &str, what: &str, e: impl std::fmt::Display) -> SeaError {
    SeaError::NetCdf {
        file: file.into(),
        message: format!("{what}: {e}"),
    }
}

fn read_array(nc: &NcFile, file: &str, name: &str) -> Result<NcArray> {
    let var = nc
        .variable(name)
        .map_err(|e| nc_err(file, &format!("variable `{name}`"), e))?;
    let dims: Vec<(String, usize)> = var
        .dimensions()
        .iter()
        .map(|d| (d.name.clone(), d.size as usize))
        .collect();
    let arr = nc
        .read_variable_as_f64(name)
        .map_err(|e| nc_err(file, &format!("reading `{name}`"), e))?;
    let data: Vec<f64> = arr.iter().cloned().collect();
    let n: usize = dims.iter().map(|d| d.1).product();
    if data.len() != n {
        return Err(SeaError::NetCdf {
            file: file.into(),
            message: format!(
                "variable `{name}`: {} values for dimensions {dims:?}",
                data.len()
            ),
        });
    }
    Ok(NcArray {
        name: name.into(),
        dims,
        data,
    })
}

fn has_var(nc: &NcFile, name: &str) -> bool {
    nc.variable(name).is_ok()
}

fn attr_string(v: &NcAttrValue) -> Option<String> {
    v.as_string()
}

fn attr_doubles(v: &NcAttrValue) -> Option<Vec<f64>> {
    match v {
        NcAttrValue::Doubles(d) => Some(d.clone()),
        NcAttrValue::Floats(d) => Some(d.iter().map(|&x| f64::from(x)).collect()),
        NcAttrValue::Ints(d) => Some(d.iter().map(|&x| f64::from(x)).collect()),
        NcAttrValue::Int64s(d) => Some(d.iter().map(|&x| x as f64).collect()),
        _ => None,
    }
}

fn global_attr(nc: &NcFile, name: &str) -> Option<NcAttrValue> {
    nc.global_attribute(name).ok().map(|a| a.value.clone())
}

fn scalar(nc: &NcFile, file: &str, name: &str) -> Result<Option<f64>> {
    if !has_var(nc, name) {
        return Ok(None);
    }
    let a = read_array(nc, file, name)?;
    Ok(a.data.first().copied())
}

/// Complex value of a variable with a `complex` dimension (re/im positions given).
fn complex_at(
    a: &NcArray,
    file: &str,
    idx: &[(&str, usize)],
    re_im: (usize, usize),
) -> Result<Complex64> {
    let mut ir: Vec<(&str, usize)> = idx.to_vec();
    ir.push(("complex", re_im.0));
    let re = a.get(file, &ir)?;
    let last = ir.len() - 1;
    ir[last] = ("complex", re_im.1);
    let im = a.get(file, &ir)?;
    Ok(Complex64::new(re, im))
}

/// Solves a 6×6 complex linear system by Gaussian elimination with partial pivoting.
fn solve6(mut a: [[Complex64; 6]; 6], mut b: [Complex64; 6]) -> Option<[Complex64; 6]> {
    for col in 0..6 {
        let p = (col..6).max_by(|&i, &j| a[i][col].norm().total_cmp(&a[j][col].norm()))?;
        if a[p][col].norm() == 0.0 {
            return None;
        }
        a.swap(col, p);
        b.swap(col, p);
        let pivot = a[col];
        for r in col + 1..6 {
            let f = a[r][col] / pivot[col];
            for (c, v) in pivot.iter().enumerate().skip(col) {
                a[r][c] -= f * v;
            }
            let v = b[col];
            b[r] -= f * v;
        }
    }
    let mut x = [Complex64::new(0.0, 0.0); 6];
    for r in (0..6).rev() {
        let mut s = b[r];
        for c in r + 1..6 {
            s -= a[r][c] * x[c];
        }
        x[r] = s / a[r][r];
    }
    if x.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        Some(x)
    } else {
        None
    }
}

/// Reads the RAOs of a Capytaine NetCDF dataset.
pub fn read_capytaine_nc_with(path: impl AsRef<Path>, opts: &CapytaineOptions) -> Result<Rao> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let bytes = crate::input::read_capped(path, crate::input::MAX_RAO_BYTES, "an RAO file")
        .map_err(|e| crate::input::sea_error(&file, e))?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    parse_nc(&bytes, &file, &stem, opts)
}

/// Parses a Capytaine NetCDF dataset held in memory; `file` names it in errors and is the RAO
/// name when the file has no description.
pub fn parse_capytaine_nc(bytes: &[u8], file: &str, opts: &CapytaineOptions) -> Result<Rao> {
    parse_nc(bytes, file, file, opts)
}

fn parse_nc(bytes: &[u8], file: &str, stem: &str, opts: &CapytaineOptions) -> Result<Rao> {
    let nc = NcFile::from_bytes(bytes).map_err(|e| nc_err(file, "cannot open", e))?;
    let f = file;
    let mut notes = Vec::new();

    let g = scalar(&nc, f, "g")?
        .filter(|v| v.is_finite() && *v > 0.0)
        .unwrap_or(G);
    let depth = scalar(&nc, f, "water_depth")?.filter(|h| h.is_finite() && *h > 0.0);
    if let Some(fs) = scalar(&nc, f, "forward_speed")? {
        if fs != 0.0 {
            return Err(SeaError::NetCdf {
                file: f.into(),
                message: format!("forward_speed = {fs} m/s; only zero-speed RAOs are supported"),
            });
        }
    }

    let have_rao = has_var(&nc, "RAO");
    let main = if have_rao {
        read_array(&nc, f, "RAO")?
    } else {
        notes.push(
            "no `RAO` variable: RAO solved from added_mass, radiation_damping, excitation_force, inertia_matrix and hydrostatic_stiffness (no additional damping)".into(),
        );
        read_array(&nc, f, "excitation_force")?
    };
    let dof_dim = if have_rao {
        "radiating_dof"
    } else {
        "influenced_dof"
    };
    // Frequency axis.
    let freq_dims = ["omega", "freq", "period", "wavenumber", "wavelength"];
    let Some(fdim) = freq_dims.iter().copied().find(|d| main.has_dim(d)) else {
        return Err(SeaError::NetCdf {
            file: f.into(),
            message: format!(
                "variable `{}` has no frequency dimension (one of {freq_dims:?}); dimensions: {:?}",
                main.name, main.dims
            ),
        });
    };
    for d in ["wave_direction", dof_dim, "complex"] {
        if !main.has_dim(d) {
            let hint = if d == "complex" {
                " (complex values must be split: write with cpt.export_dataset(path, ds, format=\"netcdf\") or xarray after cpt.io.xarray.separate_complex_values)"
            } else {
                ""
            };
            return Err(SeaError::NetCdf {
                file: f.into(),
                message: format!(
                    "variable `{}` lacks dimension `{d}`{hint}; dimensions: {:?}",
                    main.name, main.dims
                ),
            });
        }
    }
    let fvals = read_array(&nc, f, fdim)?.data;
    let omega: Vec<f64> = fvals
        .iter()
        .map(|&v| match fdim {
            "omega" => v,
            "freq" => 2.0 * std::f64::consts::PI * v,
            "period" => 2.0 * std::f64::consts::PI / v,
            "wavenumber" => omega_from_wavenumber(v, depth) * (g / G).sqrt(),
            _ => omega_from_wavenumber(2.0 * std::f64::consts::PI / v, depth) * (g / G).sqrt(),
        })
        .collect();
    // Wave numbers for the phase shift.
    let kvals: Vec<f64> = if has_var(&nc, "wavenumber") {
        let k = read_array(&nc, f, "wavenumber")?;
        if k.dims.len() == 1 && k.dims[0].0 == fdim && k.data.len() == omega.len() {
            // the stored wave numbers must obey the dispersion relation of the stored
            // frequencies (a corrupt value would silently turn the phases)
            for (&kk, &w) in k.data.iter().zip(&omega) {
                let expect = wavenumber(w, depth) * G / g;
                if !(kk.is_finite() && (kk - expect).abs() <= 1e-6 * expect.abs().max(1e-12)) {
                    return Err(SeaError::NetCdf {
                        file: f.into(),
                        message: format!(
                            "wavenumber {kk:e} rad/m at ω = {w} rad/s does not satisfy the dispersion relation ω² = g·k·tanh(k·h) (expected {expect:e} rad/m): is the file corrupt?"
                        ),
                    });
                }
            }
            k.data
        } else {
            omega
                .iter()
                .map(|&w| wavenumber(w, depth) * G / g)
                .collect()
        }
    } else {
        omega
            .iter()
            .map(|&w| wavenumber(w, depth) * G / g)
            .collect()
    };
    // Headings.
    let wd = read_array(&nc, f, "wave_direction")?;
    let deg = nc
        .variable("wave_direction")
        .ok()
        .and_then(|v| {
            v.attributes
                .iter()
                .find(|a| a.name == "units")
                .and_then(|a| attr_string(&a.value))
        })
        .map(|u| u.to_ascii_lowercase().starts_with("deg"))
        .unwrap_or(false);
    let headings: Vec<f64> = wd
        .data
        .iter()
        .map(|&b| if deg { b.to_radians() } else { b })
        .collect();
    // DOF names.
    let names = nc
        .read_variable_as_strings(dof_dim)
        .map_err(|e| nc_err(f, &format!("reading `{dof_dim}`"), e))?;
    let mut dof_idx = [usize::MAX; 6];
    for (i, n) in names.iter().enumerate() {
        match Dof::from_name(n) {
            Some(d) => dof_idx[d.index()] = i,
            None => notes.push(format!("DOF `{n}` is not a rigid-body DOF: ignored")),
        }
    }
    if let Some(d) = Dof::ALL.iter().find(|d| dof_idx[d.index()] == usize::MAX) {
        return Err(SeaError::NetCdf {
            file: f.into(),
            message: format!(
                "`{dof_dim}` lacks {} (found {names:?}; expected Surge, Sway, Heave, Roll, Pitch, Yaw)",
                d.name()
            ),
        });
    }
    // re/im positions.
    let re_im = match nc.read_variable_as_strings("complex") {
        Ok(c) => {
            let re = c.iter().position(|s| s == "re");
            let im = c.iter().position(|s| s == "im");
            match (re, im) {
                (Some(r), Some(i)) => (r, i),
                _ => {
                    return Err(SeaError::NetCdf {
                        file: f.into(),
                        message: format!(
                            "coordinate `complex` is {c:?}, expected [\"re\", \"im\"]"
                        ),
                    })
                }
            }
        }
        Err(_) => (0, 1),
    };
    // Rotation centre (RAO reference point in mesh coordinates).
    let rc = if has_var(&nc, "rotation_center") {
        let a = read_array(&nc, f, "rotation_center")?;
        if a.data.len() != 3 {
            return Err(SeaError::NetCdf {
                file: f.into(),
                message: format!("rotation_center has {} values, expected 3", a.data.len()),
            });
        }
        [a.data[0], a.data[1], a.data[2]]
    } else {
        notes.push("no `rotation_center` variable: RAOs assumed about the mesh origin".into());
        [0.0; 3]
    };
    let origin = match opts.mesh_origin_in_vessel {
        Some(o) => o,
        None => {
            match global_attr(&nc, "gw_sea_mesh_origin_in_vessel").and_then(|v| attr_doubles(&v)) {
                Some(v) if v.len() == 3 => [v[0], v[1], v[2]],
                _ if opts.allow_mesh_coordinates => {
                    notes.push(
                    "mesh origin in vessel coordinates unknown: reference point given in mesh coordinates".into(),
                );
                    [0.0; 3]
                }
                _ => {
                    return Err(SeaError::NetCdf {
                        file: f.into(),
                        message: format!(
                            "no global attribute `gw_sea_mesh_origin_in_vessel` (the vessel coordinates of the mesh origin): the RAO reference point (rotation centre {rc:?} m) is known only in mesh coordinates; add the attribute or give the reference point in vessel coordinates"
                        ),
                    })
                }
            }
        }
    };
    let symmetric = match opts.symmetric {
        Some(s) => s,
        None => global_attr(&nc, "gw_sea_symmetric")
            .and_then(|v| attr_string(&v))
            .map(|s| s.trim().eq_ignore_ascii_case("true"))
            .unwrap_or(false),
    };
    let name = global_attr(&nc, "gw_sea_description")
        .and_then(|v| attr_string(&v))
        .or_else(|| nc.read_variable_as_string("body").ok())
        .unwrap_or_else(|| stem.to_string());

    // Coefficients for the fallback.
    let coeffs = if have_rao {
        None
    } else {
        let m = read_array(&nc, f, "inertia_matrix")?;
        let c = read_array(&nc, f, "hydrostatic_stiffness")?;
        let a = read_array(&nc, f, "added_mass")?;
        let b = read_array(&nc, f, "radiation_damping")?;
        let rnames = nc
            .read_variable_as_strings("radiating_dof")
            .map_err(|e| nc_err(f, "reading `radiating_dof`", e))?;
        let mut ridx = [usize::MAX; 6];
        for (i, n) in rnames.iter().enumerate() {
            if let Some(d) = Dof::from_name(n) {
                ridx[d.index()] = i;
            }
        }
        if ridx.contains(&usize::MAX) {
            return Err(SeaError::NetCdf {
                file: f.into(),
                message: format!("`radiating_dof` lacks a rigid-body DOF (found {rnames:?})"),
            });
        }
        Some((m, c, a, b, ridx))
    };

    let conv = RaoConvention::CAPYTAINE;
    let nw = omega.len();
    let nb = headings.len();
    let mut values = Vec::with_capacity(nw * nb);
    for iw in 0..nw {
        for (ib, &beta) in headings.iter().enumerate() {
            let mut x = [Complex64::new(0.0, 0.0); 6];
            match &coeffs {
                None => {
                    for d in Dof::ALL {
                        x[d.index()] = complex_at(
                            &main,
                            f,
                            &[
                                (fdim, iw),
                                ("wave_direction", ib),
                                (dof_dim, dof_idx[d.index()]),
                            ],
                            re_im,
                        )?;
                    }
                }
                Some((m, c, a, b, ridx)) => {
                    let w = omega[iw];
                    let mut mat = [[Complex64::new(0.0, 0.0); 6]; 6];
                    let mut rhs = [Complex64::new(0.0, 0.0); 6];
                    for di in Dof::ALL {
                        let ii = dof_idx[di.index()];
                        rhs[di.index()] = complex_at(
                            &main,
                            f,
                            &[(fdim, iw), ("wave_direction", ib), (dof_dim, ii)],
                            re_im,
                        )?;
                        for dj in Dof::ALL {
                            let jj = ridx[dj.index()];
                            let mm = m.get(f, &[("influenced_dof", ii), ("radiating_dof", jj)])?;
                            let cc = c.get(f, &[("influenced_dof", ii), ("radiating_dof", jj)])?;
                            let aa = a.get(
                                f,
                                &[(fdim, iw), ("influenced_dof", ii), ("radiating_dof", jj)],
                            )?;
                            let bb = b.get(
                                f,
                                &[(fdim, iw), ("influenced_dof", ii), ("radiating_dof", jj)],
                            )?;
                            mat[di.index()][dj.index()] =
                                Complex64::new(-w * w * (mm + aa) + cc, -w * bb);
                        }
                    }
                    x = solve6(mat, rhs).ok_or_else(|| SeaError::NetCdf {
                        file: f.into(),
                        message: format!(
                            "singular motion equations at ω = {w} rad/s, β = {:.2}°",
                            beta.to_degrees()
                        ),
                    })?;
                }
            }
            let k = kvals[iw];
            let shift = Complex64::from_polar(1.0, k * (rc[0] * beta.cos() + rc[1] * beta.sin()));
            let mut v = [Complex64::new(0.0, 0.0); 6];
            for d in Dof::ALL {
                v[d.index()] = conv.value_to_internal(d, x[d.index()], k) * shift;
            }
            values.push(v);
        }
    }
    let source = RaoSource {
        file: f.into(),
        format: RaoFormat::CapytaineNetcdf,
        convention: conv,
        notes,
    };
    let rao = Rao::from_table(
        RaoTable {
            name,
            omega,
            headings,
            values,
            reference_point: [rc[0] + origin[0], rc[1] + origin[1], rc[2] + origin[2]],
            water_depth: depth,
            symmetric,
        },
        source,
    )?;
    crate::import::finish(rao, &opts.validation)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve6_identity_and_general() {
        let mut a = [[Complex64::new(0.0, 0.0); 6]; 6];
        for (i, row) in a.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = Complex64::new(
                    if i == j {
                        4.0
                    } else {
                        0.3 * (i + 2 * j) as f64
                    },
                    0.1 * i as f64 - 0.2 * j as f64,
                );
            }
        }
        let x: [Complex64; 6] = std::array::from_fn(|i| Complex64::new(i as f64, 1.0 - i as f64));
        let mut b = [Complex64::new(0.0, 0.0); 6];
        for i in 0..6 {
            for j in 0..6 {
                b[i] += a[i][j] * x[j];
            }
        }
        let y = solve6(a, b).unwrap();
        for i in 0..6 {
            assert!((y[i] - x[i]).norm() < 1e-12);
        }
    }
}
