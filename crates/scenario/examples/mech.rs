use gw_core::mechanics::BaseMotion;
fn main() {
    let sc = gw_scenario::quayside::scenario("13100").unwrap();
    let m = sc.compile().unwrap();
    let mut w = Default::default();
    let (mm, f) = m.mech.mass_and_forces(
        [1.5708, 0.0, 1.2],
        [0.0; 3],
        &BaseMotion::still(9.81),
        &mut w,
    );
    println!("M = {mm}\nF = {f}");
    let acc = m.mech.accelerations(
        [1.5708, 0.0, 1.2],
        [0.0; 3],
        &BaseMotion::still(9.81),
        [false, true, true],
        [0.0; 3],
        &mut w,
    );
    println!("free acc {acc:?}");
    let g = m.mech.geometry.at(0.0);
    println!("arm {} k {}", g.arm, g.k);
}
