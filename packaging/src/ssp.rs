//! `dist/QuadrotorClosedLoop.ssp`: plant + QuadPID wired by name (SSP 1.0),
//! for masters that read SSP (fmpy.ssp, OMSimulator, libcosim). The
//! connections are derived from the two variable tables: every controller
//! input that is a plant output gets that output, every controller output that
//! is a plant input drives it.
//!
//! The `DefaultExperiment` carries the Open Simulation Platform annotation
//! that libcosim takes its fixed step from. Without it the algorithm of a
//! libcosim execution created from the SSP with no explicit step size stays
//! null (src/cosim/ssp/ssp_loader.cpp copies it from the parser) and the
//! process dies with a segmentation fault. The form is the one libcosim
//! reads: open-simulation-platform/libcosim, src/cosim/ssp/ssp_parser.cpp
//! (`ssd:DefaultExperiment` / `ssd:Annotations` / `ssc:Annotation
//! type="com.opensimulationplatform"` / `osp:Algorithm` /
//! `osp:FixedStepAlgorithm baseStepSize` in seconds, optional
//! `numWorkerThreads`), as used in its tests/data/ssp/demo/SystemStructure.ssd;
//! namespace from tests/data/ssp/OSPAnnotations.xsd. That parser matches the
//! literal prefixes `ssd:`, `ssc:` and `osp:` (not namespace URIs), and any
//! other element inside `osp:Algorithm` is an "Unknown algorithm" error, so
//! keep those prefixes and nothing else in there. The SSP 1.0 schema allows
//! `ssd:Annotations` in `ssd:DefaultExperiment` and any (lax) content in
//! `ssc:Annotation`, so fmpy's validating reader accepts it.

use std::fmt::Write as _;

use fmi2_cs::Model as _;
use fmi2_cs::vars::{Causality, VarType, Variable};
use fmi2_cs::xml::escape;

/// The OSP annotations' namespace (libcosim tests/data/ssp/OSPAnnotations.xsd).
const OSP_NAMESPACE: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// libcosim's base step (s): the FMUs' own default experiment step, 10 ms
/// (the unit test checks the controller agrees).
const BASE_STEP_SIZE: f64 = QuadrotorPlant::QuadrotorPlant::DEFAULT_EXPERIMENT.step_size;

/// The plant's airframe presets as SSP parameter sets (`resources/<file>`): (file, set name,
/// value of the plant's `airframe` parameter, description). The first is the default.
pub const AIRFRAME_SETS: [(&str, &str, i32, &str); 2] = [
    ("airframe_paper002.ssv", "paper002", 1, "Paper 002's airframe: 1.776 kg (the plant's default)"),
    ("airframe_paper001.ssv", "paper001", 2, "Paper 001's airframe: 1.2 kg"),
];

/// One airframe parameter set (SSP 1.0 SystemStructureParameterValues): the plant's `airframe`
/// parameter, named relative to the component the set is bound to.
pub fn airframe_parameter_set(name: &str, airframe: i32, description: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="{name}" description="{description}">
  <ssv:Parameters>
    <ssv:Parameter name="airframe">
      <ssv:Integer value="{airframe}"/>
    </ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#,
        name = escape(name),
        description = escape(description),
    )
}

/// The SSD files of one closed loop: `SystemStructure.ssd` binds the default airframe set, and
/// `SystemStructure_<set>.ssd` each other set (SSP 1.0 lets an .ssp carry several SSDs; masters
/// open `SystemStructure.ssd` unless told otherwise, libcosim takes any one by path). One set
/// per SSD, because SSP applies every binding of a component in turn (the last would win).
pub fn system_structures(
    plant: (&str, &[Variable]),
    controller: (&str, &[Variable]),
) -> (Vec<(String, String)>, usize) {
    let (ssd, n) = system_structure(plant, controller);
    let mut out = Vec::new();
    for (k, (file, set, _, _)) in AIRFRAME_SETS.iter().enumerate() {
        let binding = format!(
            "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding source=\"resources/{file}\"/>\n        </ssd:ParameterBindings>\n"
        );
        let (connectors_end, rest) = PLANT_BINDINGS_AT.split_at(PLANT_CONNECTORS_END.len());
        let bound = ssd.replacen(PLANT_BINDINGS_AT, &format!("{connectors_end}{binding}{rest}"), 1);
        assert_ne!(bound, ssd, "the plant component's end is where system_structure writes it");
        let name = if k == 0 { "SystemStructure.ssd".to_owned() } else { format!("SystemStructure_{set}.ssd") };
        out.push((name, bound));
    }
    (out, n)
}

/// Where the plant component's parameter bindings go: right after its connectors (the SSD
/// schema's order: Connectors, ElementGeometry, ParameterBindings).
const PLANT_BINDINGS_AT: &str =
    "        </ssd:Connectors>\n      </ssd:Component>\n      <ssd:Component name=\"controller\"";
const PLANT_CONNECTORS_END: &str = "        </ssd:Connectors>\n";

/// Scalar names with their type, for one causality.
fn scalars(table: &[Variable], causality: Causality) -> Vec<(String, VarType)> {
    table
        .iter()
        .filter(|v| v.causality == causality)
        .flat_map(|v| (0..v.len).map(move |k| (v.element_name(k), v.ty)))
        .collect()
}

fn connector(out: &mut String, name: &str, kind: &str, ty: VarType) {
    let ty = fmi2_cs::xml::type_tag(ty);
    let _ =
        writeln!(out, r#"          <ssd:Connector name="{}" kind="{kind}"><ssc:{ty}/></ssd:Connector>"#, escape(name));
}

/// `QuadrotorClosedLoop_<controller>.ssp`: the file of one closed loop.
pub fn file_name(controller: &str) -> String {
    format!("QuadrotorClosedLoop_{controller}.ssp")
}

/// The SystemStructure.ssd text and the number of connections in it.
pub fn system_structure(plant: (&str, &[Variable]), controller: (&str, &[Variable])) -> (String, usize) {
    let (plant_id, plant_vars) = plant;
    let (ctrl_id, ctrl_vars) = controller;
    let plant_in = scalars(plant_vars, Causality::Input);
    let plant_out = scalars(plant_vars, Causality::Output);
    let ctrl_in = scalars(ctrl_vars, Causality::Input);
    let ctrl_out = scalars(ctrl_vars, Causality::Output);

    let to_controller: Vec<&String> =
        ctrl_in.iter().filter(|(n, _)| plant_out.iter().any(|(m, _)| m == n)).map(|(n, _)| n).collect();
    let to_plant: Vec<&String> =
        ctrl_out.iter().filter(|(n, _)| plant_in.iter().any(|(m, _)| m == n)).map(|(n, _)| n).collect();

    let mut plant_connectors = String::new();
    for (n, ty) in plant_in.iter().filter(|(n, _)| to_plant.contains(&n)) {
        connector(&mut plant_connectors, n, "input", *ty);
    }
    // Every plant output is a connector, so the master records it.
    for (n, ty) in &plant_out {
        connector(&mut plant_connectors, n, "output", *ty);
    }
    let mut ctrl_connectors = String::new();
    for (n, ty) in ctrl_in.iter().filter(|(n, _)| to_controller.contains(&n)) {
        connector(&mut ctrl_connectors, n, "input", *ty);
    }
    for (n, ty) in &ctrl_out {
        connector(&mut ctrl_connectors, n, "output", *ty);
    }
    let mut connections = String::new();
    for n in &to_controller {
        let n = escape(n);
        let _ = writeln!(
            connections,
            r#"      <ssd:Connection startElement="plant" startConnector="{n}" endElement="controller" endConnector="{n}"/>"#
        );
    }
    for n in &to_plant {
        let n = escape(n);
        let _ = writeln!(
            connections,
            r#"      <ssd:Connection startElement="controller" startConnector="{n}" endElement="plant" endConnector="{n}"/>"#
        );
    }
    let ssd = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:osp="{OSP_NAMESPACE}" version="1.0" name="QuadrotorClosedLoop">
  <ssd:System name="closed_loop" description="{plant_id} and {ctrl_id} connected by name; swap resources/{ctrl_id}.fmu for another controller FMU of the project">
    <ssd:Elements>
      <ssd:Component name="plant" type="application/x-fmu-sharedlibrary" source="resources/{plant_id}.fmu">
        <ssd:Connectors>
{plant_connectors}        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="controller" type="application/x-fmu-sharedlibrary" source="resources/{ctrl_id}.fmu">
        <ssd:Connectors>
{ctrl_connectors}        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
{connections}    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="20">
    <ssd:Annotations>
      <ssc:Annotation type="com.opensimulationplatform">
        <osp:Algorithm>
          <osp:FixedStepAlgorithm baseStepSize="{BASE_STEP_SIZE}"/>
        </osp:Algorithm>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#
    );
    (ssd, to_controller.len() + to_plant.len())
}

#[cfg(test)]
mod tests {
    use fmi2_cs::Model;

    #[test]
    fn every_controller_input_but_the_references_is_wired_and_motor_cmd_drives_the_plant() {
        let (ssd, n) = super::system_structure(
            ("QuadrotorPlant", QuadrotorPlant::QuadrotorPlant::VARIABLES),
            ("QuadPID", QuadPID::QuadPid::VARIABLES),
        );
        // 5 measured 3-vectors to the controller, 4 motor commands back.
        assert_eq!(n, 15 + 4);
        assert!(ssd.contains(r#"startElement="controller" startConnector="motor_cmd[4]" endElement="plant""#));
        assert!(ssd.contains(r#"startConnector="gyro[3]" endElement="controller""#));
        assert!(!ssd.contains(r#"endConnector="position_ref[1]""#));
    }

    /// libcosim (no step size given) runs the SSP at the annotated base step;
    /// it must be the step both FMUs declare in their default experiment.
    #[test]
    fn default_experiment_carries_the_osp_fixed_step_of_the_fmus() {
        let (ssd, _) = super::system_structure(
            ("QuadrotorPlant", QuadrotorPlant::QuadrotorPlant::VARIABLES),
            ("QuadPID", QuadPID::QuadPid::VARIABLES),
        );
        assert_eq!(super::BASE_STEP_SIZE, 0.01);
        assert_eq!(QuadPID::QuadPid::DEFAULT_EXPERIMENT.step_size, super::BASE_STEP_SIZE);
        assert!(ssd.contains(r#"xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations""#));
        let annotation = r#"  <ssd:DefaultExperiment startTime="0" stopTime="20">
    <ssd:Annotations>
      <ssc:Annotation type="com.opensimulationplatform">
        <osp:Algorithm>
          <osp:FixedStepAlgorithm baseStepSize="0.01"/>
        </osp:Algorithm>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#;
        assert!(ssd.ends_with(annotation), "{ssd}");
    }

    #[test]
    fn each_ssd_binds_one_airframe_set_to_the_plant() {
        let (ssds, _) = super::system_structures(
            ("QuadrotorPlant", QuadrotorPlant::QuadrotorPlant::VARIABLES),
            ("QuadPID", QuadPID::QuadPid::VARIABLES),
        );
        let names: Vec<&str> = ssds.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["SystemStructure.ssd", "SystemStructure_paper001.ssd"]);
        for ((_, ssd), (file, ..)) in ssds.iter().zip(super::AIRFRAME_SETS) {
            assert_eq!(ssd.matches("<ssd:ParameterBinding ").count(), 1, "{ssd}");
            // Inside the plant component, after its connectors.
            let plant = &ssd[ssd.find(r#"name="plant""#).unwrap()..ssd.find(r#"name="controller""#).unwrap()];
            assert!(plant.contains(&format!(r#"<ssd:ParameterBinding source="resources/{file}"/>"#)), "{plant}");
        }
        let set = super::airframe_parameter_set("paper001", 2, "Paper 001's airframe: 1.2 kg");
        assert!(set.contains(r#"<ssv:Parameter name="airframe">"#) && set.contains(r#"<ssv:Integer value="2"/>"#));
        // The variable the sets bind exists in the plant, as an Integer parameter.
        let v = QuadrotorPlant::QuadrotorPlant::VARIABLES.iter().find(|v| v.name == "airframe").unwrap();
        assert_eq!(v.causality, fmi2_cs::vars::Causality::Parameter);
    }
}
