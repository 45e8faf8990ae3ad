//! The feasibility verdict of a scenario (`quadsim feasible`): the oracle (`crates/feasibility`)
//! on the airframe the plant flies (the scenario's preset and plant parameters) with the rotor
//! effectiveness left once every scheduled rotor fault has happened.

#![forbid(unsafe_code)]

use airframe::{Layout, Params};

use crate::scenario::{FaultInput, FaultValue, Scenario};

/// The airframe of a scenario: its preset (`airframe` 1 = paper 002, 2 = paper 001) with the
/// plant parameters it sets by name (`mass`, `inertia[2]`, `max_rotor_thrust`, ...); other
/// names (sensor faults, noise) do not change it.
pub fn params(s: &Scenario) -> Result<Params, String> {
    let mut p = if s.airframe == 2 { Params::paper_001() } else { Params::paper_002() };
    for (name, v) in &s.plant_parameters {
        let Some(x) = v.as_f64() else { continue };
        let (base, index) = match name.split_once('[') {
            Some((b, rest)) => (b, rest.strip_suffix(']').and_then(|k| k.parse::<usize>().ok())),
            None => (name.as_str(), None),
        };
        let element = |a: &mut [f64; 3]| -> Result<(), String> {
            match index {
                Some(k @ 1..=3) => a[k - 1] = x,
                None => *a = [x; 3],
                Some(k) => return Err(format!("plant_parameters.{name}: index {k} is not in 1..3")),
            }
            Ok(())
        };
        match base {
            "mass" => p.mass = x,
            "gravity" => p.gravity = x,
            "inertia" => element(&mut p.inertia)?,
            "arm_length" => p.arm_length = x,
            "max_rotor_thrust" => p.max_rotor_thrust = x,
            "rotor_time_constant" => p.rotor_time_constant = x,
            "thrust_curve_quadratic" => p.thrust_curve_quadratic = x,
            "yaw_moment_coefficient" => p.yaw_moment_coefficient = x,
            "translational_drag" => element(&mut p.translational_drag)?,
            "rotational_damping" => element(&mut p.rotational_damping)?,
            "rotor_inertia" => p.rotor_inertia = x,
            "max_rotor_speed" => p.max_rotor_speed = x,
            "rotor_layout" => {
                p.layout =
                    Layout::from_code(x as i32).ok_or_else(|| format!("plant_parameters.{name}: {x} is not 1 or 2"))?;
            }
            _ => {}
        }
    }
    Ok(p)
}

/// The rotor effectiveness once every scheduled `rotor_effectiveness` fault has happened
/// (later events overriding earlier ones, as the runner applies them).
pub fn effectiveness(s: &Scenario) -> [f64; 4] {
    effectiveness_until(s, f64::INFINITY)
}

/// [`effectiveness`] with only the faults at times `≤ until` (s).
fn effectiveness_until(s: &Scenario, until: f64) -> [f64; 4] {
    let mut e = [1.0; 4];
    let mut faults: Vec<_> =
        s.faults.iter().filter(|f| f.input == FaultInput::RotorEffectiveness && f.time <= until).collect();
    faults.sort_by(|a, b| a.time.total_cmp(&b.time));
    for f in faults {
        match (&f.value, f.index) {
            (Some(FaultValue::One(x)), Some(i @ 1..=4)) => e[i as usize - 1] = *x,
            (Some(FaultValue::One(x)), None) => e = [*x; 4],
            (Some(FaultValue::All(v)), _) => {
                for (k, x) in v.iter().take(4).enumerate() {
                    e[k] = *x;
                }
            }
            _ => {}
        }
    }
    e
}

/// The two rotor faults of a scenario with exactly two times of `rotor_effectiveness` events:
/// `(effectiveness after the first, time between them)`; `None` otherwise.
pub fn first_of_two_faults(s: &Scenario) -> Option<([f64; 4], f64)> {
    let mut times: Vec<f64> =
        s.faults.iter().filter(|f| f.input == FaultInput::RotorEffectiveness).map(|f| f.time).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    if times.len() != 2 {
        return None;
    }
    Some((effectiveness_until(s, times[0]), times[1] - times[0]))
}

/// The altitude band of the `transient` answer (m): a case stays within it if the transient bound
/// loses no more.
pub const TRANSIENT_BAND: f64 = 1.0;

/// The `transient` object of a two-fault scenario: [`feasibility::double_fault_transient`] from the
/// first fault's effectiveness to the final one, the gap between them (the bound's loss in m,
/// `within_band` if it is at most [`TRANSIENT_BAND`] and the bound recovers, the spin and thrusts
/// it started from; `slowest_start`: the same bound from the start whose spin is nearest 0, which
/// is not a bound on every law but on one that holds the yaw as still as the first fault's steady
/// states allow). `None` for another scenario or a non-symmetric airframe.
pub fn transient(s: &Scenario, p: &Params, e: [f64; 4]) -> Option<serde_json::Value> {
    let (e1, gap) = first_of_two_faults(s)?;
    let d = feasibility::double_fault_transient(p, e1, e, Some(gap), &feasibility::DoubleFaultOptions::default())?;
    let b = d.bound;
    Some(serde_json::json!({
        "loss_m": b.loss,
        "recovered": b.recovered,
        "band_m": TRANSIENT_BAND,
        "within_band": b.recovered && b.loss <= TRANSIENT_BAND,
        "effectiveness_before": e1,
        "gap_s": gap,
        "start": d.start,
        "spin_before_rad_s": d.spin_before,
        "spin_range_before_rad_s": d.spin_range_before,
        "thrusts_before_n": d.thrusts_before,
        "steady_spins_before_rad_s": d.steady_spins,
        "steady_states_before": d.steady_states,
        "steady_states_in_reach": d.steady_states_in_reach,
        "reachable_spins_rad_s": d.reachable_spins,
        "time_of_lowest_s": b.time_of_lowest,
        "sink_speed_m_s": b.sink_speed,
        "weight_carried_at_s": b.weight_carried_at,
        "slowest_start": {"loss_m": d.slowest.loss, "recovered": d.slowest.recovered,
            "spin_before_rad_s": d.slowest_spin_before},
    }))
}

/// Grid levels per rotor of the descent bound ([`feasibility::most_steady_lift`]).
pub const DESCENT_LEVELS: usize = 40;

/// `{"effectiveness", "verdict"}` of a scenario; without a steady hover also `"descent"`: the most
/// lift a steady state gives within the limits and the slowest steady sink it leaves (m/s), to hold
/// against the plant's `crash_speed`; with two rotor faults at two times also `"transient"`
/// ([`transient`]): the altitude any law loses while the spin builds after the second.
pub fn of(s: &Scenario) -> Result<serde_json::Value, String> {
    let e = effectiveness(s);
    let p = params(s)?;
    let v = feasibility::verdict(&p, e);
    let mut out = if v.feasible {
        serde_json::json!({"effectiveness": e, "verdict": v})
    } else {
        let lift = feasibility::most_steady_lift(&p, e, DESCENT_LEVELS);
        let sink = feasibility::steady_sink(&p, lift);
        serde_json::json!({"effectiveness": e, "verdict": v,
            "descent": {"most_steady_lift_n": lift, "slowest_sink_m_s": sink}})
    };
    if let Some(t) = transient(s, &p, e) {
        out["transient"] = t;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(faults: &str) -> Scenario {
        let text = format!(
            r#"{{"name": "t", "duration": 8, "step": 0.01, "reference": {{"kind": "hold"}}, "faults": [{faults}]}}"#
        );
        Scenario::from_slice(text.as_bytes(), "test", std::path::Path::new(".")).unwrap()
    }

    /// Rotor 1 lost at 2 s, rotor 2 at 65 % at 3 s (PAPER_002): steady-feasible, and the
    /// `transient` from the first fault's effectiveness 1 s later: no steady state of the single
    /// loss within reach by then, so the start is any spin within reach, and the bound loses
    /// 0.646 m (`feasibility::double_fault_transient`, crates/feasibility/tests/transient.rs);
    /// 4 s apart, a steady spin of the single loss is within reach and nothing need be lost. The
    /// existing fields are unchanged.
    #[test]
    fn two_rotor_faults_give_the_transient_bound() {
        let two = |t2: f64| {
            scenario(&format!(
                r#"{{"time": 2, "input": "rotor_effectiveness", "index": 1, "value": 0}},
                   {{"time": {t2}, "input": "rotor_effectiveness", "index": 2, "value": 0.65}}"#
            ))
        };
        let s = two(3.0);
        assert_eq!(first_of_two_faults(&s), Some(([0.0, 1.0, 1.0, 1.0], 1.0)));
        let v = of(&s).unwrap();
        assert_eq!(v["effectiveness"], serde_json::json!([0.0, 0.65, 1.0, 1.0]));
        assert_eq!(
            v["verdict"],
            serde_json::to_value(feasibility::verdict(&params(&s).unwrap(), [0.0, 0.65, 1.0, 1.0])).unwrap()
        );
        assert_eq!(v["verdict"]["feasible"], true);
        let t = &v["transient"];
        assert_eq!(t["effectiveness_before"], serde_json::json!([0.0, 1.0, 1.0, 1.0]));
        assert_eq!((t["gap_s"].as_f64(), t["band_m"].as_f64()), (Some(1.0), Some(TRANSIENT_BAND)));
        assert_eq!(t["start"], "Reachable");
        let loss = t["loss_m"].as_f64().unwrap();
        assert!((loss - 0.646).abs() < 0.005 && t["within_band"] == true && t["recovered"] == true, "{t}");
        let r0 = t["spin_before_rad_s"].as_f64().unwrap();
        let reach = t["reachable_spins_rad_s"].as_array().unwrap();
        assert!(r0 >= reach[0].as_f64().unwrap() && r0 <= reach[1].as_f64().unwrap(), "{t}");
        let later = of(&two(6.0)).unwrap();
        assert_eq!(
            (later["transient"]["start"].as_str(), later["transient"]["loss_m"].as_f64()),
            (Some("Steady"), Some(0.0))
        );
        // One fault, or both at one time: no `transient`.
        let one = scenario(r#"{"time": 2, "input": "rotor_effectiveness", "index": 1, "value": 0}"#);
        assert!(of(&one).unwrap().get("transient").is_none());
        let together = scenario(
            r#"{"time": 2, "input": "rotor_effectiveness", "index": 1, "value": 0.6},
               {"time": 2, "input": "rotor_effectiveness", "index": 2, "value": 0}"#,
        );
        assert!(of(&together).unwrap().get("transient").is_none());
    }
}
