use gw_studies::*;
fn main() {
    let src = point::Source::Quayside("13100".into());
    let sc = src.scenario().unwrap();
    let op = point::operating_point(&sc, "x", None).unwrap();
    let t = &ringing::standard_tests(&op.model, &op.data)[1];
    let r = ringing::run(&op.model, &op.data, t).unwrap();
    for (i, (t, v)) in r.record.iter().enumerate() { if i % 20 == 0 { println!("{t:.3} {:.4e}", v); } }
    println!("{:?}", r.dominant);
}
