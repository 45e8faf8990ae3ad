//! Plant + controller at a fixed communication step: the Python master's call sequence
//! (`tests/python/cosim.py`, `run_closed_loop`), so the same scenario gives the same bits.
//!
//! Initialization: the plant gets setupExperiment(0, duration), its start values, and in
//! initialization mode `motor_cmd = m g / (4 T_max)` (from the start values) plus the fault
//! values active at t = 0; then the controller gets its start values and, in initialization
//! mode, the plant's outputs and the reference at t = 0.
//!
//! At each communication point t_k:
//!   1. read the plant outputs the controller takes (same names);
//!   2. set them and the reference r(t_k) on the controller (one fmi2SetReal);
//!   3. read the controller's `motor_cmd`;
//!   4. set it and the fault values active at t_k (`t_k ≥ t_event − 1e-9`) on the plant (the
//!      Python master in one fmi2SetReal at every step; this loop sets the fault values only at
//!      the steps where the schedule changes them, in a second call: the plant sees the same
//!      values);
//!   5. score and record;
//!   6. controller.doStep(t_k, h_k), plant.doStep(t_k, h_k) (the scenario's `order`: `jacobi`; with
//!      `gauss_seidel` the controller's output after its step is set on the plant before the
//!      plant's step); t_{k+1} = t_k + h_k,
//!      with h_k = min(step, duration − t_k) and a stop when duration − t_k ≤ 1e-9·max(1, duration).
//!
//! The loop looks nothing up and allocates nothing: value references, buffers and the
//! reference trajectory ([`Scenario::trajectory`]) are resolved before it, and the record
//! (only when asked for, see [`Options::record_all`]) is reserved for the whole run. The
//! metrics are scored as the run flies ([`Scorer`]), from the values the loop read anyway.

#![forbid(unsafe_code)]

use std::time::Instant;

use crate::fmu::{Causality, Fmu, FmuError, Kind, StepOutcome};
use crate::mapping::Mapping;
use crate::metrics::{Metrics, Sample, Scorer};
use crate::scenario::{Reference, Scenario, StartValue};

/// The signals a run records, as in `studies/scenario.py` (bases; arrays are expanded), and
/// what [`crate::Metrics`] reads besides (`detection_time`, a controller output where it exists),
/// so a run with every signal scores as one without.
pub const RECORD: [&str; 10] = [
    "position",
    "velocity",
    "attitude",
    "body_rate",
    "motor_cmd",
    "rotor_thrust",
    "crashed",
    "position_ref",
    "yaw_ref",
    "detection_time",
];

/// The signals [`crate::Metrics`] reads (each FMU's outputs of these bases and the reference):
/// what a run without [`Options::record_all`] reads besides the connection, to score it.
pub const RECORD_FOR_METRICS: [&str; 7] =
    ["position", "attitude", "crashed", "position_ref", "yaw_ref", "motor_cmd", "detection_time"];

/// What a run recorded: `time[k]` and [`Record::column_at`]`(j)[k]` for `names[j]`.
#[derive(Debug, Clone)]
pub struct Record {
    pub controller: String,
    pub names: Vec<String>,
    pub time: Vec<f64>,
    /// Column `j` is `data[j * stride..][..time.len()]` (one buffer for the run, written by
    /// index at each communication point).
    data: Vec<f64>,
    stride: usize,
    /// Why the run ended before `duration` (a discarded step), empty otherwise.
    pub stop_reason: String,
    /// The run's metrics, scored as it flew (`None` when the FMUs lack a signal they need,
    /// [`RECORD_FOR_METRICS`]); the same as [`Metrics::of`] this record when it holds every signal.
    pub metrics: Option<Metrics>,
    /// Wall time of the stepping loop, initialization included, s.
    pub wall_s: f64,
    pub steps: u64,
}

impl Record {
    /// A record of `columns` (each as long as `time`) for `names`, as a CSV file gives it.
    pub fn from_columns(controller: String, names: Vec<String>, time: Vec<f64>, columns: &[Vec<f64>]) -> Self {
        let stride = time.len();
        let mut data = Vec::with_capacity(stride * columns.len());
        for c in columns {
            data.extend(c.iter().copied().chain(std::iter::repeat(f64::NAN)).take(stride));
        }
        Record {
            controller,
            names,
            time,
            data,
            stride,
            stop_reason: String::new(),
            metrics: None,
            wall_s: 0.0,
            steps: 0,
        }
    }

    /// The column of `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|n| n == name).map(|j| self.column_at(j))
    }

    /// The column of `names[j]`.
    pub fn column_at(&self, j: usize) -> &[f64] {
        &self.data[j * self.stride..][..self.time.len()]
    }

    /// Every column, in the order of `names`.
    pub fn columns(&self) -> impl ExactSizeIterator<Item = &[f64]> {
        (0..self.names.len()).map(|j| self.column_at(j))
    }
}

/// The record's buffer while a run fills it: `width` columns of `stride` rows.
struct Columns {
    data: Vec<f64>,
    stride: usize,
    /// The scratch index of every column.
    plan: Vec<usize>,
}

impl Columns {
    fn new(gather: &[usize], stride: usize) -> Self {
        let mut c = Columns { data: Vec::new(), stride: 0, plan: Vec::new() };
        c.resize(gather, stride.max(1));
        c
    }

    /// Room for `stride` rows, what was written kept.
    #[cold]
    fn resize(&mut self, gather: &[usize], stride: usize) {
        let mut data = vec![0.0; stride * gather.len()];
        for j in 0..gather.len() {
            let old = &self.data[j * self.stride..][..self.stride];
            data[j * stride..][..self.stride].copy_from_slice(old);
        }
        self.data = data;
        self.stride = stride;
        self.plan = gather.to_vec();
    }

    /// Row `k` (below `stride`) from `scratch`.
    #[inline]
    fn write(&mut self, k: usize, scratch: &[f64]) {
        // Column by column: `k < stride` once, then each column's slot without a bounds check.
        if k >= self.stride {
            return;
        }
        for (column, &i) in self.data.chunks_exact_mut(self.stride).zip(&self.plan) {
            column[k] = scratch[i];
        }
    }
}

/// Options of a run.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options<'a> {
    /// How the controller connects when its names or conventions are not the project's
    /// ([`Mapping`]); none: by identical name.
    pub mapping: Option<&'a Mapping>,
    /// Draw a progress bar on stderr.
    pub progress: bool,
    /// Record every signal of [`RECORD`] and the scheduled fault inputs at every communication
    /// point (for a CSV); off, the record holds only the times (the metrics are scored either way).
    pub record_all: bool,
}

/// Where the scorer finds each value of a [`Sample`] in the loop's buffer (`usize::MAX`: not
/// read, NaN).
struct ScorePlan {
    position: Group<3>,
    reference: Group<4>,
    attitude: Group<3>,
    crashed: usize,
    motor_cmd: Option<Group<4>>,
    detection_time: Option<usize>,
}

/// `N` values of the buffer: at `slots`, or one run of it from `run` (read with one test).
struct Group<const N: usize> {
    slots: [usize; N],
    run: Option<usize>,
}

impl<const N: usize> Group<N> {
    fn new(slots: [usize; N]) -> Self {
        let run = slots.iter().enumerate().all(|(j, &i)| i == slots[0].wrapping_add(j)).then_some(slots[0]);
        Group { slots, run }
    }

    #[inline]
    fn read(&self, buffer: &[f64]) -> [f64; N] {
        if let Some(values) = self.run.and_then(|i| buffer.get(i..)?.first_chunk::<N>()) {
            return *values;
        }
        self.slots.map(|i| buffer.get(i).copied().unwrap_or(f64::NAN))
    }
}

impl ScorePlan {
    #[inline]
    fn sample(&self, buffer: &[f64]) -> Sample {
        let x = |i: usize| buffer.get(i).copied().unwrap_or(f64::NAN);
        Sample {
            position: self.position.read(buffer),
            reference: self.reference.read(buffer),
            attitude: self.attitude.read(buffer),
            crashed: x(self.crashed) != 0.0,
            motor_cmd: self.motor_cmd.as_ref().map_or([f64::NAN; 4], |c| c.read(buffer)),
            detection_time: self.detection_time.map_or(f64::NAN, x),
        }
    }
}

/// Where a recorded column's values come from at each step.
enum Source {
    PlantReal(usize),
    PlantBoolean(usize),
    ControllerReal(usize),
    Reference(usize),
    Fault(usize),
    /// A plant input from the controller, as set (after a mapping).
    Command(usize),
}

/// Runs one scenario with `plant` and `controller`; `duration` is the scenario's.
pub fn run(s: &Scenario, plant: &Fmu, controller: &Fmu, options: Options<'_>) -> Result<Record, FmuError> {
    let t_end = s.duration;
    let wall = Instant::now();

    // --- connections: by identical name, or through a mapping file --------------------------
    let conn = match options.mapping {
        None => Connections::by_name(plant, controller)?,
        Some(m) => Connections::mapped(plant, controller, m)?,
    };
    let Connections { p2c_from, c_set_vrs, c_set_names, ref_slots, c2p_from, c2p_to, c2p_names, in_affine, out_affine } =
        conn;
    let mapped = options.mapping.is_some();
    let gauss_seidel = s.order == crate::scenario::Order::GaussSeidel;
    let ny = p2c_from.len();

    // --- the fault schedule: sticky events over the union of their inputs ------------------
    let events = s.fault_events();
    let mut fault_names: Vec<String> = events.iter().flat_map(|(_, v)| v.iter().map(|(n, _)| n.clone())).collect();
    fault_names.sort();
    fault_names.dedup();
    for n in &fault_names {
        if !plant.has(n, Causality::Input) {
            return Err(FmuError(format!("scheduled plant variable `{n}` is not an input")));
        }
    }
    let fault_vrs: Vec<u32> = fault_names.iter().map(|n| plant.var(n).map(|v| v.vr)).collect::<Result<_, _>>()?;
    // For each event: (time, [(fault slot, value)]).
    let events: Vec<(f64, Vec<(usize, f64)>)> = events
        .into_iter()
        .map(|(te, vals)| {
            let slots =
                vals.into_iter().map(|(n, x)| (fault_names.binary_search(&n).expect("collected above"), x)).collect();
            (te, slots)
        })
        .collect();
    let mut faults = FaultSchedule::new(events, fault_vrs);
    let reference = s.trajectory();

    // --- what to record ---------------------------------------------------------------------
    let mut names: Vec<String> = Vec::new();
    let mut sources: Vec<Source> = Vec::new();
    let (mut rec_plant_real, mut rec_plant_bool, mut rec_ctrl) = (Vec::new(), Vec::new(), Vec::new());
    // Read at every step: what the record takes, or what the metrics read (a subset of it).
    let record: &[&str] = if options.record_all { &RECORD } else { &RECORD_FOR_METRICS };
    for &base in record {
        for n in plant.array(base) {
            let v = plant.var(&n)?;
            if v.causality != Causality::Output || names.contains(&n) {
                continue;
            }
            match v.kind {
                Kind::Real => {
                    sources.push(Source::PlantReal(rec_plant_real.len()));
                    rec_plant_real.push(v.vr);
                }
                Kind::Boolean => {
                    sources.push(Source::PlantBoolean(rec_plant_bool.len()));
                    rec_plant_bool.push(v.vr);
                }
                _ => continue,
            }
            names.push(n);
        }
        for n in controller.array(base) {
            let v = controller.var(&n)?;
            if v.causality != Causality::Output || v.kind != Kind::Real || names.contains(&n) {
                continue;
            }
            sources.push(Source::ControllerReal(rec_ctrl.len()));
            rec_ctrl.push(v.vr);
            names.push(n);
        }
    }
    if mapped {
        // The reference under the project's names, whatever the controller takes; the commands
        // as the plant gets them.
        for (slot, n) in ["position_ref[1]", "position_ref[2]", "position_ref[3]", "yaw_ref"].iter().enumerate() {
            names.push((*n).to_owned());
            sources.push(Source::Reference(slot));
        }
        if record.contains(&"motor_cmd") {
            for (j, n) in c2p_names.iter().enumerate() {
                if !names.contains(n) {
                    names.push(n.clone());
                    sources.push(Source::Command(j));
                }
            }
        }
    } else {
        for (k, n) in c_set_names[ny..].iter().enumerate() {
            names.push(n.clone());
            sources.push(Source::Reference(ref_slots[k]));
        }
    }
    if options.record_all {
        for (k, n) in fault_names.iter().enumerate() {
            names.push(n.clone());
            sources.push(Source::Fault(k));
        }
    }

    // --- one read per FMU and step: the connection's values and the record's ---------------
    // The plant's fmi2GetReal reads the outputs the controller takes, then the recorded ones it
    // does not take; the controller's reads motor_cmd (to the plant), then the recorded rest. The
    // record reads them at the same communication point, before any step: in co-simulation the
    // outputs change only in doStep (no output of this project's FMUs depends directly on an
    // input), so once is enough for both.
    let mut p_vrs = p2c_from.clone();
    let plant_slot: Vec<usize> = rec_plant_real.iter().map(|&vr| slot_of(&mut p_vrs, vr)).collect();
    let mut c_vrs = c2p_from.clone();
    let ctrl_slot: Vec<usize> = rec_ctrl.iter().map(|&vr| slot_of(&mut c_vrs, vr)).collect();
    let nu = c2p_from.len();
    // Everything a record row takes, in one buffer: [the controller's reference inputs | plant
    // reals | controller reals | plant Booleans (0/1) | reference x, y, z, yaw | fault values |
    // commands as set]. Without a mapping the first two parts, up to the plant reals the
    // controller takes, are its fmi2SetReal values as they are (the references first, see
    // `c_loop_vrs`): the plant's fmi2GetReal writes them in place, nothing is copied.
    let nref = ref_slots.len();
    let (o_q, o_p) = (0, nref);
    let o_c = o_p + p_vrs.len();
    let o_b = o_c + c_vrs.len();
    let o_r = o_b + rec_plant_bool.len();
    let o_f = o_r + 4;
    let o_u = o_f + fault_names.len();
    // (the commands as set only through a mapping: unmapped, they are the controller's outputs)
    let scratch_len = o_u + if mapped { nu } else { 0 };
    let gather: Vec<usize> = sources
        .iter()
        .map(|src| match *src {
            Source::PlantReal(i) => o_p + plant_slot[i],
            Source::PlantBoolean(i) => o_b + i,
            Source::ControllerReal(i) => o_c + ctrl_slot[i],
            // Without a mapping, a recorded reference is one the controller takes, as it takes it.
            Source::Reference(slot) if !mapped => {
                o_q + ref_slots.iter().position(|&k| k == slot).expect("a reference input's slot")
            }
            Source::Reference(slot) => o_r + slot,
            Source::Fault(k) => o_f + k,
            Source::Command(j) => o_u + j,
        })
        .collect();
    let record_faults = options.record_all && !fault_names.is_empty();
    // What the scorer reads of the buffer: where each signal of a [`Sample`] is, if the FMUs have
    // it (a missing one the metrics need: no metrics, as `Metrics::of` a record without it).
    let at = |name: &str| names.iter().position(|n| n == name).map(|j| gather[j]);
    let steps_reference = matches!(s.reference, Reference::Steps { .. });
    let score_plan: Option<ScorePlan> = (|| {
        let need = |name: &str| at(name);
        // yaw and yaw_ref only for a "steps" reference (the step response's axis may be yaw).
        let maybe = |name: &str| if steps_reference { at(name) } else { Some(at(name).unwrap_or(usize::MAX)) };
        let cmd: Vec<usize> = (1..=4).filter_map(|i| at(&format!("motor_cmd[{i}]"))).collect();
        Some(ScorePlan {
            position: Group::new([need("position[1]")?, need("position[2]")?, need("position[3]")?]),
            reference: Group::new([
                need("position_ref[1]")?,
                need("position_ref[2]")?,
                need("position_ref[3]")?,
                maybe("yaw_ref")?,
            ]),
            attitude: Group::new([need("attitude[1]")?, need("attitude[2]")?, maybe("attitude[3]")?]),
            crashed: need("crashed")?,
            motor_cmd: <[usize; 4]>::try_from(cmd.as_slice()).ok().map(Group::new),
            detection_time: at("detection_time"),
        })
    })();
    // Without the record, the buffer is read only by the scorer: no column is kept.
    let (names, gather) = if options.record_all { (names, gather) } else { (Vec::new(), Vec::new()) };

    // --- initialization ----------------------------------------------------------------------
    let plant_start = s.plant_start_values();
    let number = |name: &str| -> Result<f64, FmuError> {
        match plant_start.iter().rev().find(|(n, _)| n == name) {
            Some((_, StartValue::Number(x))) => Ok(x.as_f64().unwrap_or(f64::NAN)),
            _ => plant.start(name)?.ok_or_else(|| FmuError(format!("plant: `{name}` has no start value"))),
        }
    };
    let hover = number("mass")? * number("gravity")? / (4.0 * number("max_rotor_thrust")?);
    let capacity = (t_end / s.step).ceil() as usize + 2;
    let mut time = Vec::with_capacity(capacity);
    let mut columns = Columns::new(&gather, capacity);
    let mut scorer = score_plan
        .as_ref()
        .map(|plan| Scorer::new(s, capacity, plan.motor_cmd.is_some(), plan.detection_time.is_some()));

    let mut p = plant.instantiate("plant")?;
    let mut c = controller.instantiate("controller")?;
    let result = (|| -> Result<(String, u64), FmuError> {
        faults.advance(0.0);
        let mut init_inputs: Vec<(String, StartValue)> = c2p_names
            .iter()
            .filter(|n| n.starts_with("motor_cmd"))
            .map(|n| ((*n).clone(), StartValue::from(hover)))
            .collect();
        for (k, n) in fault_names.iter().enumerate() {
            if let Some(x) = faults.value(k) {
                init_inputs.retain(|(m, _)| m != n);
                init_inputs.push((n.clone(), StartValue::from(x)));
            }
        }
        p.initialize(plant, &plant_start, &init_inputs, 0.0, t_end)?;

        let mut y = vec![0.0; c_set_vrs.len()];
        p.get_reals(&p2c_from, &mut y[..ny])?;
        let r0 = reference.at(0.0);
        for (k, slot) in ref_slots.iter().enumerate() {
            y[ny + k] = r0[*slot];
        }
        if mapped {
            for (v, (a, b)) in y.iter_mut().zip(&in_affine) {
                *v = *a * *v + *b;
            }
        }
        let c_init: Vec<(String, StartValue)> =
            c_set_names.iter().zip(&y).map(|(n, v)| (n.clone(), StartValue::from(*v))).collect();
        let c_start: Vec<(String, StartValue)> =
            s.controller_parameters.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        c.initialize(controller, &c_start, &c_init, 0.0, t_end)?;

        // --- the loop: no allocation from here on ----------------------------------------------
        let mut scratch = vec![0.0; scratch_len];
        let mut c_set_values = vec![0.0; c_set_vrs.len()];
        // The controller's inputs in the order of the record buffer's head (unmapped runs): the
        // references, then the plant outputs. The order of values in one call changes nothing.
        let c_loop_vrs: Vec<u32> = c_set_vrs[ny..].iter().chain(&c_set_vrs[..ny]).copied().collect();
        let mut u_mapped = vec![0.0; nu];
        let mut rec_b = vec![0_i32; rec_plant_bool.len()];
        let mut progress = Progress::new(&controller.model_identifier, t_end, options.progress);
        let mut reference_row = 0_usize;
        // A held reference is the same at every step: looked up once.
        let hold = matches!(s.reference, Reference::Hold { .. }).then(|| reference.at(0.0));
        let in_order = ref_slots == [0, 1, 2, 3];
        let end_tolerance = 1e-9 * t_end.abs().max(1.0);
        // The loop's value references as slices (pointer and length at hand, not behind the Vecs).
        let (p_vrs, c_vrs, c_loop_vrs, c2p_to, rec_plant_bool) =
            (&p_vrs[..], &c_vrs[..], &c_loop_vrs[..], &c2p_to[..], &rec_plant_bool[..]);
        let mut t = 0.0_f64;
        let mut steps = 0_u64;
        loop {
            let (head, rest) = scratch.split_at_mut(o_c);
            let (ctrl_out, rest) = rest.split_at_mut(o_b - o_c);
            let (bools, rest) = rest.split_at_mut(o_r - o_b);
            let (r_out, rest) = rest.split_at_mut(4);
            let (fault_out, u_out) = rest.split_at_mut(o_u - o_f);

            p.get_reals(p_vrs, &mut head[o_p..])?;
            let r = match hold {
                Some(r) => r,
                None => reference.at_forward(t, &mut reference_row),
            };
            if mapped {
                r_out.copy_from_slice(&r);
                c_set_values[..ny].copy_from_slice(&head[o_p..][..ny]);
                for (v, slot) in c_set_values[ny..].iter_mut().zip(&ref_slots) {
                    *v = r[*slot];
                }
                for (v, (a, b)) in c_set_values.iter_mut().zip(&in_affine) {
                    *v = *a * *v + *b;
                }
                c.set_reals(&c_set_vrs, &c_set_values)?;
            } else {
                match <&mut [f64; 4]>::try_from(&mut head[o_q..o_p]) {
                    // The four references in their own order (every controller of this project).
                    Ok(q) if in_order => *q = r,
                    _ => {
                        for (v, slot) in head[o_q..o_p].iter_mut().zip(&ref_slots) {
                            *v = r[*slot];
                        }
                    }
                }
                c.set_reals(c_loop_vrs, &head[o_q..o_p + ny])?;
            }
            c.get_reals(c_vrs, ctrl_out)?;
            let u: &[f64] = if mapped {
                for ((v, x), (a, b)) in u_mapped.iter_mut().zip(&ctrl_out[..nu]).zip(&out_affine) {
                    *v = *a * *x + *b;
                }
                &u_mapped
            } else {
                &ctrl_out[..nu]
            };
            // The commands, as they are; the fault inputs only when the schedule changes them (a
            // co-simulation slave keeps an input's value until it is set again; no command is a
            // fault input, so the order of the two calls changes nothing). The Python master sets
            // both in one call at every step: the same values, the same bits (the 854-case batch
            // compared by md5, 660 of its cases with scheduled faults).
            p.set_reals(c2p_to, u)?;
            let faults_changed = faults.advance(t);
            if faults_changed {
                p.set_reals(&faults.active_vrs, &faults.active_values)?;
            }

            if !rec_plant_bool.is_empty() {
                p.get_booleans(rec_plant_bool, &mut rec_b)?;
                if let ([v], [b]) = (&mut *bools, rec_b.as_slice()) {
                    // One flag (`crashed`, the plant's only Boolean output).
                    *v = f64::from(u8::from(*b != 0));
                } else {
                    for (v, b) in bools.iter_mut().zip(&rec_b) {
                        *v = f64::from(u8::from(*b != 0));
                    }
                }
            }
            if record_faults && (faults_changed || steps == 0) {
                for (k, v) in fault_out.iter_mut().enumerate() {
                    *v = faults.value(k).unwrap_or(f64::NAN);
                }
            }
            if mapped {
                // The commands as set are recorded only through a mapping (`Source::Command`).
                copy_small(u_out, u);
            }
            if !gather.is_empty() {
                let k = time.len();
                if k == columns.stride {
                    columns.resize(&gather, 2 * k);
                }
                columns.write(k, &scratch);
            }
            if let (Some(scorer), Some(plan)) = (&mut scorer, &score_plan) {
                scorer.push(t, &plan.sample(&scratch));
            }
            time.push(t);
            progress.update(t);

            // `scenario::next_step(t, t_end, step)` with its tolerance taken out of the loop.
            let remaining = t_end - t;
            let Some(h) = (if remaining <= end_tolerance { None } else { Some(s.step.min(remaining)) }) else {
                progress.update(t_end);
                return Ok((String::new(), steps));
            };
            if gauss_seidel {
                // The controller first; its new output drives the plant's step.
                if c.do_step(t, h)? == StepOutcome::Discarded {
                    progress.finish();
                    return Ok((format!("{}.doStep discarded at t={t:.6} s", controller.model_identifier), steps));
                }
                let u = &mut u_mapped;
                c.get_reals(&c2p_from, u)?;
                if mapped {
                    for (v, (a, b)) in u.iter_mut().zip(&out_affine) {
                        *v = *a * *v + *b;
                    }
                }
                p.set_reals(c2p_to, u)?;
                if p.do_step(t, h)? == StepOutcome::Discarded {
                    progress.finish();
                    return Ok((format!("{}.doStep discarded at t={t:.6} s", plant.model_identifier), steps));
                }
            } else {
                if c.do_step(t, h)? == StepOutcome::Discarded {
                    progress.finish();
                    return Ok((format!("{}.doStep discarded at t={t:.6} s", controller.model_identifier), steps));
                }
                if p.do_step(t, h)? == StepOutcome::Discarded {
                    progress.finish();
                    return Ok((format!("{}.doStep discarded at t={t:.6} s", plant.model_identifier), steps));
                }
            }
            t += h;
            steps += 1;
        }
    })();
    let _ = c.terminate();
    let _ = p.terminate();
    let (stop_reason, steps) = result?;
    let metrics = scorer.and_then(|scorer| scorer.finish(s, &time, &stop_reason));
    Ok(Record {
        controller: controller.model_identifier.clone(),
        names,
        time,
        data: columns.data,
        stride: columns.stride,
        stop_reason,
        metrics,
        wall_s: wall.elapsed().as_secs_f64(),
        steps,
    })
}

/// `dst.copy_from_slice(src)`, with four values (the motor commands) as two vector moves instead
/// of a call of `memcpy`.
#[inline(always)]
fn copy_small(dst: &mut [f64], src: &[f64]) {
    match (<&mut [f64; 4]>::try_from(&mut *dst), <&[f64; 4]>::try_from(src)) {
        (Ok(d), Ok(s)) => *d = *s,
        _ => dst.copy_from_slice(src),
    }
}

/// The index of `vr` in `vrs`, appended if it is not there yet.
fn slot_of(vrs: &mut Vec<u32>, vr: u32) -> usize {
    vrs.iter().position(|&v| v == vr).unwrap_or_else(|| {
        vrs.push(vr);
        vrs.len() - 1
    })
}

/// The resolved connections of a run: value references, the controller's names (for its
/// initialization) and, with a mapping, the `(scale, offset)` of every value moved.
struct Connections {
    /// Plant outputs the controller takes.
    p2c_from: Vec<u32>,
    /// The controller inputs of one fmi2SetReal: the plant outputs, then the references.
    c_set_vrs: Vec<u32>,
    c_set_names: Vec<String>,
    /// The reference slot (x, y, z, yaw) of each reference input.
    ref_slots: Vec<usize>,
    c2p_from: Vec<u32>,
    c2p_to: Vec<u32>,
    /// The plant input names of `c2p_to`.
    c2p_names: Vec<String>,
    in_affine: Vec<(f64, f64)>,
    out_affine: Vec<(f64, f64)>,
}

const REFERENCES: [&str; 4] = ["position_ref[1]", "position_ref[2]", "position_ref[3]", "yaw_ref"];

impl Connections {
    /// By identical name (Real only; every FMU of this project).
    fn by_name(plant: &Fmu, controller: &Fmu) -> Result<Self, FmuError> {
        check_interface(controller, "controller", CONTROLLER_INPUTS, CONTROLLER_OUTPUTS)?;
        check_interface(plant, "plant", PLANT_INPUTS, PLANT_OUTPUTS)?;
        let plant_out = plant.names(Causality::Output);
        let ctrl_in = controller.names(Causality::Input);
        let ctrl_out = controller.names(Causality::Output);
        let plant_in = plant.names(Causality::Input);
        let p2c: Vec<&String> = plant_out.iter().filter(|n| ctrl_in.contains(n)).collect();
        let c2p: Vec<&String> = ctrl_out.iter().filter(|n| plant_in.contains(n)).collect();
        if p2c.is_empty() || c2p.is_empty() {
            return Err(FmuError(format!(
                "{} and {} share no connectable variables",
                plant.path.display(),
                controller.path.display()
            )));
        }
        for n in p2c.iter().chain(c2p.iter()) {
            if plant.var(n)?.kind != Kind::Real || controller.var(n)?.kind != Kind::Real {
                return Err(FmuError(format!("connection `{n}` is not Real; this runner connects Reals only")));
            }
        }
        let ref_names: Vec<&String> = ctrl_in.iter().filter(|n| !p2c.contains(n)).collect();
        let mut ref_slots = Vec::new();
        for n in &ref_names {
            let slot = REFERENCES.iter().position(|r| r == n).ok_or_else(|| {
                FmuError(format!(
                    "{}: input `{n}` is neither a plant output nor a reference",
                    controller.path.display()
                ))
            })?;
            ref_slots.push(slot);
        }
        let vrs = |fmu: &Fmu, names: &[&String]| -> Result<Vec<u32>, FmuError> {
            names.iter().map(|n| fmu.var(n).map(|v| v.vr)).collect()
        };
        let mut c_set_vrs = vrs(controller, &p2c)?;
        c_set_vrs.extend(vrs(controller, &ref_names)?);
        let c_set_names: Vec<String> = p2c.iter().chain(ref_names.iter()).map(|n| (*n).clone()).collect();
        Ok(Self {
            p2c_from: vrs(plant, &p2c)?,
            in_affine: vec![(1.0, 0.0); c_set_vrs.len()],
            c_set_vrs,
            c_set_names,
            ref_slots,
            c2p_from: vrs(controller, &c2p)?,
            c2p_to: vrs(plant, &c2p)?,
            out_affine: vec![(1.0, 0.0); c2p.len()],
            c2p_names: c2p.iter().map(|n| (*n).clone()).collect(),
        })
    }

    /// Through a mapping file; everything missing in one error.
    fn mapped(plant: &Fmu, controller: &Fmu, m: &Mapping) -> Result<Self, FmuError> {
        check_interface(plant, "plant", PLANT_INPUTS, PLANT_OUTPUTS)?;
        let mut problems = Vec::new();
        let real = |fmu: &Fmu, n: &str, c: Causality| fmu.has(n, c) && fmu.var(n).is_ok_and(|v| v.kind == Kind::Real);
        let (mut p2c, mut refs) = (Vec::new(), Vec::new());
        for (name, link) in &m.inputs {
            if !real(controller, name, Causality::Input) {
                problems.push(format!("the controller has no Real input `{name}`"));
            }
            if let Some(slot) = REFERENCES.iter().position(|r| *r == link.from) {
                refs.push((name, slot, link.affine()));
            } else if real(plant, &link.from, Causality::Output) {
                p2c.push((name, &link.from, link.affine()));
            } else {
                problems.push(format!(
                    "inputs.{name}.from: `{}` is neither a plant output nor a reference ({})",
                    link.from,
                    REFERENCES.join(", ")
                ));
            }
        }
        for r in &REFERENCES[..3] {
            if !m.inputs.values().any(|l| l.from == *r) {
                problems.push(format!(
                    "no input takes `{r}` (add \"<controller input>\": {{\"from\": \"{r}\"}} to inputs)"
                ));
            }
        }
        let mut c2p = Vec::new();
        for (name, link) in &m.outputs {
            if !real(controller, name, Causality::Output) {
                problems.push(format!("the controller has no Real output `{name}`"));
            }
            if !real(plant, &link.to, Causality::Input) {
                problems.push(format!("outputs.{name}.to: `{}` is not a plant input", link.to));
            }
            c2p.push((name, &link.to, link.affine()));
        }
        for i in 1..=4 {
            let n = format!("motor_cmd[{i}]");
            if !m.outputs.values().any(|l| l.to == n) {
                problems.push(format!(
                    "no output drives `{n}` (add \"<controller output>\": {{\"to\": \"{n}\"}} to outputs)"
                ));
            }
        }
        let unfed: Vec<String> = controller
            .names(Causality::Input)
            .into_iter()
            .filter(|n| !m.inputs.contains_key(n) && controller.var(n).is_ok_and(|v| v.kind == Kind::Real))
            .collect();
        if !problems.is_empty() {
            let ins = controller.names(Causality::Input).join(", ");
            let outs = controller.names(Causality::Output).join(", ");
            return Err(FmuError(format!(
                "{} does not fit through the mapping: {}. The controller's inputs: {ins}; its outputs: {outs}{}",
                controller.path.display(),
                problems.join("; "),
                if unfed.is_empty() {
                    String::new()
                } else {
                    format!(" (not fed by the mapping: {})", unfed.join(", "))
                }
            )));
        }
        let vr = |fmu: &Fmu, n: &str| fmu.var(n).map(|v| v.vr);
        let mut c = Self {
            p2c_from: Vec::new(),
            c_set_vrs: Vec::new(),
            c_set_names: Vec::new(),
            ref_slots: Vec::new(),
            c2p_from: Vec::new(),
            c2p_to: Vec::new(),
            c2p_names: Vec::new(),
            in_affine: Vec::new(),
            out_affine: Vec::new(),
        };
        for (name, from, affine) in p2c {
            c.p2c_from.push(vr(plant, from)?);
            c.c_set_vrs.push(vr(controller, name)?);
            c.c_set_names.push(name.clone());
            c.in_affine.push(affine);
        }
        for (name, slot, affine) in refs {
            c.ref_slots.push(slot);
            c.c_set_vrs.push(vr(controller, name)?);
            c.c_set_names.push(name.clone());
            c.in_affine.push(affine);
        }
        // Plant inputs in motor order, so the record reads motor_cmd[1..4].
        c2p.sort_by(|a, b| a.1.cmp(b.1));
        for (name, to, affine) in c2p {
            c.c2p_from.push(vr(controller, name)?);
            c.c2p_to.push(vr(plant, to)?);
            c.c2p_names.push(to.clone());
            c.out_affine.push(affine);
        }
        Ok(c)
    }
}

/// The interface every controller FMU of this project has (README, "Controller interface"),
/// as (base, elements) with 0 for a scalar.
const CONTROLLER_INPUTS: &[(&str, usize)] = &[("position_ref", 3), ("yaw_ref", 0)];
const CONTROLLER_OUTPUTS: &[(&str, usize)] = &[("motor_cmd", 4)];
/// What this runner needs of a plant.
const PLANT_INPUTS: &[(&str, usize)] = &[("motor_cmd", 4)];
const PLANT_OUTPUTS: &[(&str, usize)] = &[("position", 3)];

/// Refuses an FMU that lacks part of the interface of a `role` (controller or plant), naming
/// the file and every missing input and output:
/// `dist/QuadrotorPlant.fmu is not a controller: it has no input position_ref[1..3], yaw_ref and
/// no output motor_cmd[1..4]`.
fn check_interface(fmu: &Fmu, role: &str, inputs: &[(&str, usize)], outputs: &[(&str, usize)]) -> Result<(), FmuError> {
    let missing = |wanted: &[(&str, usize)], causality: Causality| -> Vec<String> {
        let mut out = Vec::new();
        for &(base, n) in wanted {
            if n == 0 {
                if !fmu.has(base, causality) {
                    out.push(base.to_owned());
                }
                continue;
            }
            let absent: Vec<usize> = (1..=n).filter(|i| !fmu.has(&format!("{base}[{i}]"), causality)).collect();
            if absent.len() == n {
                out.push(format!("{base}[1..{n}]"));
            } else {
                out.extend(absent.iter().map(|i| format!("{base}[{i}]")));
            }
        }
        out
    };
    let (no_in, no_out) = (missing(inputs, Causality::Input), missing(outputs, Causality::Output));
    let mut lacks = Vec::new();
    if !no_in.is_empty() {
        lacks.push(format!("no input {}", no_in.join(", ")));
    }
    if !no_out.is_empty() {
        lacks.push(format!("no output {}", no_out.join(", ")));
    }
    if lacks.is_empty() {
        return Ok(());
    }
    let hint = if role == "controller" {
        format!(
            ". A controller with other names or conventions runs through a mapping file (--mapping FILE, see \
             bench/mappings/README.md) that gives, by the controller's own names, an input for each of \
             position_ref[1..3], yaw_ref and the plant outputs it takes ({{\"inputs\": {{\"<name>\": {{\"from\": \
             \"position_ref[1]\"}}, ...}}}}) and an output for each of motor_cmd[1..4] ({{\"outputs\": {{\"<name>\": \
             {{\"to\": \"motor_cmd[1]\", \"scale\": 1}}, ...}}}}); its inputs: {}; its outputs: {}",
            fmu.names(Causality::Input).join(", "),
            fmu.names(Causality::Output).join(", ")
        )
    } else {
        String::new()
    };
    Err(FmuError(format!("{} is not a {role}: it has {}{hint}", fmu.path.display(), lacks.join(" and "))))
}

/// Sticky fault events over the union of their inputs: an event's values hold from
/// `t ≥ t_event − 1e-9` on (the Python master's tolerance, so an event at 12.0 fires at an
/// accumulated 11.99999999), later events overriding earlier ones.
struct FaultSchedule {
    /// `(time, [(slot, value)])`, sorted by time.
    events: Vec<(f64, Vec<(usize, f64)>)>,
    next: usize,
    vrs: Vec<u32>,
    values: Vec<f64>,
    active: Vec<bool>,
    /// The inputs an event has set so far, in slot order, and their values.
    active_vrs: Vec<u32>,
    active_values: Vec<f64>,
}

impl FaultSchedule {
    fn new(events: Vec<(f64, Vec<(usize, f64)>)>, vrs: Vec<u32>) -> Self {
        let n = vrs.len();
        Self {
            events,
            next: 0,
            vrs,
            values: vec![0.0; n],
            active: vec![false; n],
            active_vrs: Vec::with_capacity(n),
            active_values: Vec::with_capacity(n),
        }
    }

    /// Applies the events due at `t` (times never go back); whether any was.
    #[inline]
    fn advance(&mut self, t: f64) -> bool {
        // The common case inline: no event due.
        match self.events.get(self.next) {
            Some(&(te, _)) if t >= te - 1e-9 => self.apply(t),
            _ => false,
        }
    }

    #[inline(never)]
    fn apply(&mut self, t: f64) -> bool {
        let mut changed = false;
        while self.next < self.events.len() && t >= self.events[self.next].0 - 1e-9 {
            for &(slot, x) in &self.events[self.next].1 {
                self.values[slot] = x;
                self.active[slot] = true;
            }
            self.next += 1;
            changed = true;
        }
        if changed {
            self.active_vrs.clear();
            self.active_values.clear();
            for k in 0..self.vrs.len() {
                if self.active[k] {
                    self.active_vrs.push(self.vrs[k]);
                    self.active_values.push(self.values[k]);
                }
            }
        }
        changed
    }

    /// The value of slot `k` if an event has set it.
    fn value(&self, k: usize) -> Option<f64> {
        self.active[k].then(|| self.values[k])
    }
}

/// A progress bar on stderr (only redrawn when the percentage changes).
struct Progress {
    label: String,
    duration: f64,
    shown: i64,
    on: bool,
}

impl Progress {
    fn new(label: &str, duration: f64, on: bool) -> Self {
        Self { label: label.to_owned(), duration, shown: -1, on }
    }

    fn update(&mut self, t: f64) {
        if !self.on {
            return;
        }
        let pct = (100.0 * (t / self.duration).min(1.0)) as i64;
        if pct != self.shown {
            self.shown = pct;
            let bar = &"####################"[..(pct / 5).clamp(0, 20) as usize];
            eprint!("\r{:<28} [{bar:<20}] {pct:3} %", self.label);
            if pct == 100 {
                eprintln!();
            }
        }
    }

    fn finish(&mut self) {
        if self.on && self.shown != 100 {
            eprintln!();
        }
    }
}
