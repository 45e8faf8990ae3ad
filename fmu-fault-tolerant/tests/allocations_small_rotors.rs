//! The small-rotor branches (`small_rotor_thrust_priority`, `reflex_collective`; issue 27)
//! allocate nothing per step: a complete loss of rotor 2 at 0.2 s, not told and told, with
//! 8.5 N rotors (plant and controller), the controller stepped 0.6 s and then 1.2 s past the
//! fault, counting only the controller's `step` calls (the harness' exchange by name is not
//! counted): the same number of allocations, zero.

mod common;

use QuadFaultTolerant::QuadFaultTolerant;
use fmi2_testkit::CountingAllocator;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn allocations_in_controller_steps(told: bool, steps: usize) -> usize {
    let plant = [
        ("initial_position[3]", common::ALTITUDE),
        ("fault_rotor", 2.0),
        ("fault_time", 0.2),
        ("fault_effectiveness", 0.0),
        ("max_rotor_thrust", 8.5),
    ];
    let ctrl = [
        ("position_ref[3]", common::ALTITUDE),
        ("max_rotor_thrust", 8.5),
        ("fault_information", if told { 1.0 } else { 0.0 }),
    ];
    let mut l = common::Loop::<QuadFaultTolerant>::new(&plant, &ctrl);
    let h = 0.005;
    let mut counted = 0;
    for _ in 0..steps {
        let u = l.ctrl.get_array::<4>("motor_cmd");
        l.plant.set_array("motor_cmd", &u);
        for s in common::SIGNALS {
            let v = l.plant.get_array::<3>(s);
            l.ctrl.set_array(s, &v);
        }
        let v = l.plant.get_array::<4>("rotor_health");
        l.ctrl.set_array("rotor_health", &v);
        let before = ALLOCATOR.allocations();
        l.ctrl.step(h);
        counted += ALLOCATOR.allocations() - before;
        l.plant.step(h);
    }
    counted
}

#[test]
fn the_small_rotor_law_allocates_nothing_per_step() {
    for told in [false, true] {
        let short = allocations_in_controller_steps(told, 160);
        let long = allocations_in_controller_steps(told, 280);
        assert_eq!((short, long), (0, 0), "told {told}: {short} allocations in 160 steps, {long} in 280");
    }
}
