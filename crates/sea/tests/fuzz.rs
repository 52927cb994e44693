//! Fuzzing the RAO readers (gw-sea CSV, WAMIT `.4`, Capytaine NetCDF) with proptest: inputs
//! are the corpus files in `tests/corpus/` mutated byte by byte and token by token
//! (`mutate.rs`). The property: a reader never panics; it returns an RAO or an error. The
//! number of cases per target is `GW_FUZZ_CASES` (default 64; CI runs more), the number of
//! inputs tried is printed.

#[path = "fuzz/mutate.rs"]
mod mutate;
use mutate::*;

#[test]
fn fuzz_rao_csv() {
    run("rao csv", mutated_text("box_barge_rao.csv"), |t| {
        let _ = gw_sea::parse_rao_csv(&t, "fuzz.csv", &Default::default());
    });
}

#[test]
fn fuzz_wamit() {
    run("wamit .4", mutated_text("box_barge.4"), |t| {
        let _ = gw_sea::parse_wamit_4(&t, "fuzz.4", &gw_sea::WamitOptions::new(1.0));
    });
}

#[test]
fn fuzz_netcdf() {
    run("capytaine netcdf", mutated_bytes("box_barge.nc"), |b| {
        let opts = gw_sea::CapytaineOptions {
            allow_mesh_coordinates: true,
            ..Default::default()
        };
        let _ = gw_sea::parse_capytaine_nc(&b, "fuzz.nc", &opts);
    });
}
