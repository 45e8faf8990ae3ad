//! Loads `QuadrotorPlant.fmu` and `QuadPID.fmu` through the third-party `fmi` importer crate and
//! closes the loop plant <-> controller with a fixed-step master.
//!
//! The FMUs are taken from `$QUAD_FMU_DIR`, else `<workspace>/dist`. A missing FMU makes the
//! tests FAIL (never skip): run `cargo run --release -p packaging` first.
//!
//! Run with `cargo test -p fmi-import-test -- --nocapture` to see the measured numbers.

use std::{collections::BTreeSet, path::Path};

use fmi_import_test::{
    Kind, Master, Slave,
    fmi::{
        self,
        fmi2::{import::Fmi2Import, instance::Common, schema::Causality},
        traits::{FmiImport, FmiStatus},
    },
    fmu_errors, load,
};

const PLANT: &str = "QuadrotorPlant";
const CONTROLLER: &str = "QuadPID";

/// Fixed communication step of the master [s].
const H: f64 = 0.01;
/// Hover phase: position_ref = (0, 0, 1) from t = 0 to this time [s].
const T_STEP: f64 = 5.0;
/// End of the run; position_ref x = 1 from T_STEP on [s].
const T_END: f64 = 15.0;

/// Hover phase: max |z - 1| [m].
const TOL_HOVER_Z: f64 = 0.05;
/// Hover phase: max |x|, |y| [m].
const TOL_HOVER_XY: f64 = 0.05;
/// |x - 1| at T_END [m].
const TOL_STEP_X: f64 = 0.1;
/// max |roll|, |pitch|, |yaw| over the whole run [rad].
const TOL_ATTITUDE: f64 = 0.5;

/// Expands `("base", n)` to `base[1] .. base[n]`; `("name", 0)` is the scalar `name`.
fn expand(arrays: &[(&str, usize)]) -> Vec<String> {
    arrays
        .iter()
        .flat_map(|&(base, n)| match n {
            0 => vec![base.to_owned()],
            n => (1..=n).map(|i| format!("{base}[{i}]")).collect(),
        })
        .collect()
}

const PLANT_REAL_INPUTS: &[(&str, usize)] = &[
    ("motor_cmd", 4),
    ("rotor_effectiveness", 4),
    ("gyro_bias", 3),
    ("gyro_drift", 3),
    ("gyro_scale", 3),
    ("force_disturbance", 3),
    ("torque_disturbance", 3),
    ("wind", 3),
];

const PLANT_REAL_OUTPUTS: &[(&str, usize)] = &[
    ("position", 3),
    ("velocity", 3),
    ("attitude", 3),
    ("body_rate", 3),
    ("position_measured", 3),
    ("velocity_measured", 3),
    ("attitude_measured", 3),
    ("gyro", 3),
    ("accelerometer", 3),
    ("rotor_thrust", 4),
    ("touchdown_speed", 0),
];

const CONTROLLER_REAL_INPUTS: &[(&str, usize)] = &[
    ("position_ref", 3),
    ("yaw_ref", 0),
    ("position_measured", 3),
    ("velocity_measured", 3),
    ("attitude_measured", 3),
    ("gyro", 3),
    ("accelerometer", 3),
];

fn instantiate(name: &str, instance_name: &str) -> Slave {
    Slave::instantiate(load(name), instance_name)
        .unwrap_or_else(|e| panic!("fmi2Instantiate of {name} as {instance_name} failed: {e}"))
}

fn assert_declared(slave: &Slave, names: &[String], causality: Causality, kind: Kind) {
    let mut problems = Vec::new();
    for n in names {
        match slave.vars().get(n) {
            None => problems.push(format!("{n}: missing")),
            Some(v) if v.causality != causality || v.kind != kind => problems
                .push(format!("{n}: declared {:?} {:?}, contract says {causality:?} {kind:?}", v.causality, v.kind)),
            Some(_) => {}
        }
    }
    assert!(
        problems.is_empty(),
        "{} modelDescription.xml does not match the interface contract:\n  {}",
        slave.name,
        problems.join("\n  ")
    );
}

#[test]
fn interface_matches_contract() {
    let plant = instantiate(PLANT, "plant_contract");
    let ctrl = instantiate(CONTROLLER, "ctrl_contract");

    assert_declared(&plant, &expand(PLANT_REAL_INPUTS), Causality::Input, Kind::Real);
    assert_declared(&plant, &expand(PLANT_REAL_OUTPUTS), Causality::Output, Kind::Real);
    assert_declared(&plant, &["crashed".to_owned()], Causality::Output, Kind::Boolean);
    assert_declared(
        &plant,
        &[
            "mass".to_owned(),
            "gravity".to_owned(),
            "initial_position[1]".to_owned(),
            "initial_position[2]".to_owned(),
            "initial_position[3]".to_owned(),
        ],
        Causality::Parameter,
        Kind::Real,
    );
    assert_declared(&ctrl, &expand(CONTROLLER_REAL_INPUTS), Causality::Input, Kind::Real);
    assert_declared(&ctrl, &expand(&[("motor_cmd", 4)]), Causality::Output, Kind::Real);

    let mass = plant.var("mass").unwrap().start;
    let init_pos: Vec<Option<f64>> =
        (1..=3).map(|i| plant.var(&format!("initial_position[{i}]")).unwrap().start).collect();
    println!("plant: mass start = {mass:?}, initial_position start = {init_pos:?}");
    assert_eq!(mass, Some(1.776), "plant mass default");
    assert_eq!(init_pos, vec![Some(0.0), Some(0.0), Some(1.0)], "plant initial_position default");

    // Value references must be unique per type within one FMU.
    for slave in [&plant, &ctrl] {
        let mut seen = BTreeSet::new();
        for (name, v) in slave.vars() {
            assert!(
                seen.insert((format!("{:?}", v.kind), v.vr)),
                "{}: value reference {} of {name} ({:?}) is used by another variable of the same type",
                slave.name,
                v.vr,
                v.kind
            );
        }
    }
}

#[test]
fn version_and_types_platform() {
    for name in [PLANT, CONTROLLER] {
        let import = load(name);
        let md = import.model_description();
        assert_eq!(md.fmi_version, "2.0", "{name}: fmiVersion attribute");
        let cs = md.co_simulation.as_ref().unwrap_or_else(|| panic!("{name}: no <CoSimulation> element"));
        println!(
            "{name}: modelName={} modelIdentifier={} guid={} variables={}",
            md.model_name,
            cs.model_identifier,
            md.guid,
            md.num_variables()
        );
        let lib = import.archive_path().join(import.shared_lib_path(&cs.model_identifier).unwrap());
        assert!(lib.is_file(), "{name}: binary {} missing from the FMU", lib.display());

        let mut inst = import
            .instantiate_cs(&format!("{name}_version"), false, false)
            .unwrap_or_else(|e| panic!("{name}: fmi2Instantiate failed: {e}"));
        let version = Common::get_version(&inst).to_owned();
        let platform = Common::get_types_platform(&inst).to_owned();
        println!("{name}: fmi2GetVersion = {version:?}, fmi2GetTypesPlatform = {platform:?}");
        assert_eq!(version, "2.0", "{name}: fmi2GetVersion");
        assert_eq!(platform, "default", "{name}: fmi2GetTypesPlatform");

        // fmi2SetDebugLogging with the declared categories (or none) must succeed.
        let categories: Vec<String> = md
            .log_categories
            .as_ref()
            .map(|c| c.categories.iter().map(|c| c.name.clone()).collect())
            .unwrap_or_default();
        let cats: Vec<&str> = categories.iter().map(String::as_str).collect();
        Common::set_debug_logging(&mut inst, false, &cats)
            .unwrap_or_else(|e| panic!("{name}: fmi2SetDebugLogging(false, {cats:?}) -> {e}"));
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

/// The `fmi` crate always passes the GUID from the parsed model description to
/// `fmi2Instantiate`; it has no override. But `FmiImport::new(dir, xml)` is public, so we build an
/// import from the unpacked FMU with a tampered `guid` attribute in the XML it is handed.
#[test]
fn wrong_guid_is_rejected() {
    const BAD_GUID: &str = "{00000000-0000-0000-0000-000000000000}";
    for name in [PLANT, CONTROLLER] {
        let good = load(name);
        let guid = good.model_description().guid.clone();
        let xml = std::fs::read_to_string(good.archive_path().join("modelDescription.xml")).unwrap();
        let bad_xml = xml.replacen(&format!("guid=\"{guid}\""), &format!("guid=\"{BAD_GUID}\""), 1);
        assert_ne!(bad_xml, xml, "{name}: could not find guid=\"{guid}\" in the XML");

        let dir = tempfile::Builder::new().prefix("fmi-import-badguid").tempdir().unwrap();
        copy_dir(good.archive_path(), dir.path());
        let bad = <Fmi2Import as FmiImport>::new(dir, &bad_xml).unwrap();
        assert_eq!(bad.model_description().guid, BAD_GUID);

        // The genuine GUID still instantiates from the very same files ...
        drop(good.instantiate_cs(&format!("{name}_good_guid"), false, false).unwrap());
        // ... the tampered one must not.
        match bad.instantiate_cs(&format!("{name}_bad_guid"), false, false) {
            Err(fmi::Error::Instantiation) => {
                println!("{name}: fmi2Instantiate with GUID {BAD_GUID} returned NULL (good)");
            }
            Err(e) => panic!("{name}: unexpected error for wrong GUID: {e}"),
            Ok(_) => panic!(
                "{name}: fmi2Instantiate accepted GUID {BAD_GUID} (expected {guid}); it must \
                 return NULL"
            ),
        }
    }
}

/// Two plant instances from one loaded shared library must not share state, and `fmi2Reset`
/// must bring an instance back to its initial state.
#[test]
fn instances_are_independent_and_reset_works() {
    let mut a = instantiate(PLANT, "plant_a");
    let mut b = a.sibling("plant_b").expect("second instance from the same shared library");

    b.set_real_array("initial_position", [5.0, -3.0, 10.0]).unwrap();
    for s in [&mut a, &mut b] {
        s.setup_and_enter_init(0.0, None).unwrap();
        s.set_real_array("motor_cmd", [0.0; 4]).unwrap();
        s.exit_init().unwrap();
    }
    assert_eq!(a.real_array::<3>("position").unwrap(), [0.0, 0.0, 1.0]);
    assert_eq!(b.real_array::<3>("position").unwrap(), [5.0, -3.0, 10.0]);

    // Free fall of b only, for 0.2 s.
    let mut t = 0.0;
    for _ in 0..20 {
        b.do_step(t, H).unwrap();
        t += H;
    }
    let pb = b.real_array::<3>("position").unwrap();
    println!("plant_b after 0.2 s with motors off: position = {pb:?}");
    assert!(pb[2] < 10.0 - 0.1, "plant_b should fall with motors off, z = {}", pb[2]);
    assert_eq!(a.real_array::<3>("position").unwrap(), [0.0, 0.0, 1.0], "stepping plant_b changed plant_a");

    // Reset b and re-initialize with defaults: back to the default initial position.
    Common::reset(b.instance()).expect("fmi2Reset");
    b.setup_and_enter_init(0.0, None).unwrap();
    b.exit_init().unwrap();
    let pb = b.real_array::<3>("position").unwrap();
    println!("plant_b after fmi2Reset: position = {pb:?}");
    assert_eq!(pb, [0.0, 0.0, 1.0], "fmi2Reset must restore default start values");

    for s in [&mut a, &mut b] {
        s.terminate().unwrap();
    }
}

/// The plant declares `canGetAndSetFMUstate` / `canSerializeFMUstate`: exercise
/// fmi2GetFMUstate / fmi2SetFMUstate / fmi2SerializeFMUstate / fmi2DeSerializeFMUstate /
/// fmi2FreeFMUstate through the importer (rewind, and restore into another instance).
#[test]
fn fmu_state_roundtrip() {
    for name in [PLANT, CONTROLLER] {
        let mut a = instantiate(name, &format!("{name}_state_a"));
        let cs = a.import().model_description().co_simulation.as_ref().unwrap();
        let (can_get_set, can_serialize) =
            (cs.can_get_and_set_fmu_state.unwrap_or(false), cs.can_serialize_fmu_state.unwrap_or(false));
        println!("{name}: canGetAndSetFMUstate={can_get_set} canSerializeFMUstate={can_serialize}");
        if !can_get_set {
            println!("{name}: FMU state not supported, nothing to test");
            continue;
        }
        let outputs = a.names(&Causality::Output, Kind::Real);
        let vrs: Vec<u32> = outputs.iter().map(|n| a.vars()[n].vr).collect();
        let read = |s: &mut Slave| {
            let mut v = vec![f64::NAN; vrs.len()];
            s.get_reals_by_vr(&vrs, &mut v).unwrap();
            v
        };
        let run = |s: &mut Slave, from: usize, n: usize| {
            for k in from..from + n {
                s.do_step(k as f64 * H, H).unwrap();
            }
        };

        if name == PLANT {
            a.set_real_array("initial_position", [0.0, 0.0, 10.0]).unwrap();
        }
        a.setup_and_enter_init(0.0, None).unwrap();
        if name == PLANT {
            a.set_real_array("motor_cmd", [0.3, 0.2, 0.3, 0.2]).unwrap();
        } else {
            a.set_real_array("position_ref", [1.0, -1.0, 2.0]).unwrap();
        }
        a.exit_init().unwrap();
        run(&mut a, 0, 10);
        let state = a.instance().get_fmu_state().expect("fmi2GetFMUstate");
        run(&mut a, 10, 10);
        let reference = read(&mut a);

        a.instance().set_fmu_state(&state).ok().expect("fmi2SetFMUstate");
        run(&mut a, 10, 10);
        assert_eq!(read(&mut a), reference, "{name}: rewind via FMU state");

        if !can_serialize {
            continue;
        }
        let bytes = a.instance().serialize_fmu_state(&state).expect("fmi2SerializeFMUstate");
        println!("{name}: serialized FMU state = {} bytes", bytes.len());
        let mut b = a.sibling(&format!("{name}_state_b")).unwrap();
        b.setup_and_enter_init(0.0, None).unwrap();
        b.exit_init().unwrap();
        let restored = b.instance().deserialize_fmu_state(&bytes).expect("fmi2DeSerializeFMUstate");
        b.instance().set_fmu_state(&restored).ok().expect("fmi2SetFMUstate (deserialized)");
        run(&mut b, 10, 10);
        assert_eq!(read(&mut b), reference, "{name}: serialized state restored into another instance");
    }
}

#[test]
fn closed_loop_hover_then_position_step() {
    let wall = std::time::Instant::now();
    let mut master = Master::new(H);
    // Stepping order = insertion order: controller first, then plant (Gauss-Seidel).
    let ctrl = master.add(instantiate(CONTROLLER, "controller"));
    let plant = master.add(instantiate(PLANT, "plant"));

    let into_ctrl: BTreeSet<String> = master.connect_by_name(plant, ctrl).into_iter().collect();
    let into_plant: BTreeSet<String> = master.connect_by_name(ctrl, plant).into_iter().collect();
    let expected_ctrl: BTreeSet<String> = expand(&[
        ("position_measured", 3),
        ("velocity_measured", 3),
        ("attitude_measured", 3),
        ("gyro", 3),
        ("accelerometer", 3),
    ])
    .into_iter()
    .collect();
    let expected_plant: BTreeSet<String> = expand(&[("motor_cmd", 4)]).into_iter().collect();
    assert_eq!(into_ctrl, expected_ctrl, "plant -> controller connections");
    assert_eq!(into_plant, expected_plant, "controller -> plant connections");
    println!("connections: {} plant->controller, {} controller->plant", into_ctrl.len(), into_plant.len());

    // Initialization.
    for s in &mut master.slaves {
        s.setup_and_enter_init(0.0, Some(T_END))
            .unwrap_or_else(|e| panic!("{}: setup/enter initialization: {e}", s.name));
    }
    master.slaves[ctrl].set_real_array("position_ref", [0.0, 0.0, 1.0]).unwrap();
    master.slaves[ctrl].set_real("yaw_ref", 0.0).unwrap();
    for s in &mut master.slaves {
        s.exit_init().unwrap_or_else(|e| panic!("{}: exit initialization: {e}", s.name));
    }
    let p0 = master.slaves[plant].real_array::<3>("position").unwrap();
    println!("initial position = {p0:?}");

    let n_hover = (T_STEP / H).round() as usize;
    let n_total = (T_END / H).round() as usize;

    let mut max_hover_z = 0.0_f64;
    let mut max_hover_xy = 0.0_f64;
    let mut max_att = 0.0_f64;
    let mut t_x_settled: Option<f64> = None;
    let mut cmd_range = (f64::INFINITY, f64::NEG_INFINITY);
    let mut pos = p0;

    for k in 0..n_total {
        if k == n_hover {
            master.slaves[ctrl].set_real_array("position_ref", [1.0, 0.0, 1.0]).unwrap();
        }
        master.step().unwrap_or_else(|e| panic!("step at t = {:.2}: {e}", master.time));
        let t = master.time;

        let p = master.slaves[plant].real_array::<3>("position").unwrap();
        let att = master.slaves[plant].real_array::<3>("attitude").unwrap();
        let cmd = master.slaves[ctrl].real_array::<4>("motor_cmd").unwrap();
        let crashed = master.slaves[plant].boolean("crashed").unwrap();
        for s in &mut master.slaves {
            for (name, v) in s.real_outputs().unwrap() {
                assert!(v.is_finite(), "t = {t:.2}: {}.{name} = {v}", s.name);
            }
        }
        assert!(!crashed, "t = {t:.2}: plant reports crashed, position = {p:?}");

        if k < n_hover {
            max_hover_z = max_hover_z.max((p[2] - 1.0).abs());
            max_hover_xy = max_hover_xy.max(p[0].abs()).max(p[1].abs());
        } else if t_x_settled.is_none() && (p[0] - 1.0).abs() < TOL_STEP_X {
            t_x_settled = Some(t);
        }
        max_att = att.iter().fold(max_att, |m, a| m.max(a.abs()));
        for c in cmd {
            cmd_range = (cmd_range.0.min(c), cmd_range.1.max(c));
        }
        pos = p;
    }

    for s in &mut master.slaves {
        s.terminate().unwrap_or_else(|e| panic!("{}: fmi2Terminate: {e}", s.name));
    }

    let final_x_err = (pos[0] - 1.0).abs();
    println!("communication step {H} s, {n_total} steps, t_end = {:.3} s", master.time);
    println!("hover 0..{T_STEP} s: max |z-1| = {max_hover_z:.3e} m (tol {TOL_HOVER_Z})");
    println!("hover 0..{T_STEP} s: max |x|,|y| = {max_hover_xy:.3e} m (tol {TOL_HOVER_XY})");
    println!(
        "step x 0 -> 1 m at t = {T_STEP} s: final position = [{:.4}, {:.4}, {:.4}], \
         final |x-1| = {final_x_err:.5} m (tol {TOL_STEP_X})",
        pos[0], pos[1], pos[2]
    );
    println!(
        "first time |x-1| < {TOL_STEP_X}: {}",
        t_x_settled.map_or("never".to_owned(), |t| format!("t = {t:.2} s"))
    );
    println!("max |attitude| = {max_att:.4} rad (tol {TOL_ATTITUDE})");
    println!("motor_cmd range = [{:.4}, {:.4}]", cmd_range.0, cmd_range.1);
    println!("wall time {:.2?}", wall.elapsed());

    for inst in ["controller", "plant"] {
        let errs = fmu_errors(inst);
        assert!(errs.is_empty(), "{inst} logged errors: {errs:#?}");
    }
    assert!(max_hover_z < TOL_HOVER_Z, "hover altitude error {max_hover_z} m >= {TOL_HOVER_Z} m");
    assert!(max_hover_xy < TOL_HOVER_XY, "hover horizontal drift {max_hover_xy} m >= {TOL_HOVER_XY} m");
    assert!(final_x_err < TOL_STEP_X, "x at t = {T_END} s is {} (|x-1| = {final_x_err} >= {TOL_STEP_X})", pos[0]);
    assert!(max_att < TOL_ATTITUDE, "attitude reached {max_att} rad >= {TOL_ATTITUDE} rad");
}
