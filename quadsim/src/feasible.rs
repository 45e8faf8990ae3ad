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
    let mut e = [1.0; 4];
    let mut faults: Vec<_> = s.faults.iter().filter(|f| f.input == FaultInput::RotorEffectiveness).collect();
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

/// Grid levels per rotor of the descent bound ([`feasibility::most_steady_lift`]).
pub const DESCENT_LEVELS: usize = 40;

/// `{"effectiveness", "verdict"}` of a scenario; without a steady hover also `"descent"`: the most
/// lift a steady state gives within the limits and the slowest steady sink it leaves (m/s), to hold
/// against the plant's `crash_speed`.
pub fn of(s: &Scenario) -> Result<serde_json::Value, String> {
    let e = effectiveness(s);
    let p = params(s)?;
    let v = feasibility::verdict(&p, e);
    if v.feasible {
        return Ok(serde_json::json!({"effectiveness": e, "verdict": v}));
    }
    let lift = feasibility::most_steady_lift(&p, e, DESCENT_LEVELS);
    let sink = feasibility::steady_sink(&p, lift);
    Ok(serde_json::json!({"effectiveness": e, "verdict": v,
        "descent": {"most_steady_lift_n": lift, "slowest_sink_m_s": sink}}))
}
