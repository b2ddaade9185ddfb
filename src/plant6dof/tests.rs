use super::*;

#[test]
fn print_design() {
    let a = RigidAirframe::AEROSONDE;
    for dt in [0.1, 0.3, 0.5, 0.7, 1.0] { println!("T({dt}) {:?}", dynamics::propeller(&a.propeller, a.air_density, 25.0, dt)); }
    let t = trim::trim_level(&a, 25.0).unwrap();
    println!("{t:?}");
    let tf = TransferFunctions::at(&a, &t);
    println!("{tf:?}");
    println!("{:?}", AutopilotDesign::AEROSONDE.gains(&tf, 25.0));
    println!("fastest {}", trim::fastest_mode(&a, &t));
    println!("stall {} {:?}", trim::stall_speed(&a), trim::max_lift(&a));
    for v in [12.0, 15.0, 20.0, 30.0, 35.0, 40.0, 45.0] {
        println!("{v}: {:?}", trim::trim_level(&a, v).map(|t| (t.alpha, t.surfaces)));
    }
    println!("T(25,1) {:?}", dynamics::propeller(&a.propeller, a.air_density, 25.0, 1.0));
}
