use bikestab_model::nonlinear::turns::TurnTarget;
use bikestab_model::nonlinear::{NonlinearWhipple, SpeedMode};
use bikestab_model::whipple::WhippleBicycle;
fn main() {
    let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
    for j in (0..36).rev() {
        let lean = (j as f64 * 2.0 + 1.0).to_radians();
        let mut line = format!("{:5.1} ", lean.to_degrees());
        for i in 0..60 {
            let v = 0.5 + 14.5 * (i as f64 + 0.5) / 60.0;
            let c = match nl.steady_turn(v, TurnTarget::Lean(lean)) {
                Ok(t) => match nl.turn_stability(&t, SpeedMode::FreeRolling) { Ok(s) if s.is_stable() => '#', Ok(_) => '.', Err(_) => 'e' },
                Err(_) => 'x',
            };
            line.push(c);
        }
        println!("{line}");
    }
}
