//! The command line as a user meets it: `run -` reads the scenario from standard input, an FMU
//! without the controller interface is named with what it lacks, and `batch --jobs N` answers the
//! same bytes, in input order, whatever N.

use std::io::Write;

use std::process::{Command, Output, Stdio};

mod common;
use common::*;

fn quadsim(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(args)
        .env("QUAD_FMU_DIR", dist())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("quadsim starts");
    let mut pipe = child.stdin.take().unwrap();
    pipe.write_all(stdin.unwrap_or("").as_bytes()).unwrap();
    drop(pipe);
    child.wait_with_output().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

const HOVER: &str = r#"{"name": "stdin_hover", "duration": 1.0, "step": 0.005, "reference": {"kind": "steps", "steps": [
    {"time": 0.5, "position": [0.5, 0, 1.2]}, {"time": 0, "position": [0, 0, 1]}]}}"#;

#[test]
fn run_reads_the_scenario_from_standard_input() {
    let dir = Scratch::new("stdin");
    let file = dir.0.join("hover.json");
    std::fs::write(&file, HOVER).unwrap();
    let (a, b) = (dir.0.join("a"), dir.0.join("b"));
    let common = ["--controller", "QuadPID.fmu", "--quiet", "--no-timing"];
    let from_stdin = quadsim(&[&["run", "-", "--out", a.to_str().unwrap()][..], &common].concat(), Some(HOVER));
    assert!(from_stdin.status.success(), "{}", text(&from_stdin.stderr));
    let from_file =
        quadsim(&[&["run", file.to_str().unwrap(), "--out", b.to_str().unwrap()][..], &common].concat(), None);
    assert!(from_file.status.success(), "{}", text(&from_file.stderr));
    let line = text(&from_stdin.stdout);
    assert!(line.contains(r#""scenario":"stdin_hover""#) && line.contains(r#""steps":200"#), "{line}");
    assert_eq!(line, text(&from_file.stdout));
    assert_eq!(std::fs::read(a.join("QuadPID.csv")).unwrap(), std::fs::read(b.join("QuadPID.csv")).unwrap());
    assert!(a.join("metrics.json").is_file());
}

#[test]
fn the_plant_given_as_the_controller_is_named_with_what_it_lacks() {
    let dir = Scratch::new("not-a-controller");
    let plant = dist().join("QuadrotorPlant.fmu");
    let plant = plant.to_str().unwrap();
    let out = quadsim(&["run", "-", "--controller", plant, "--out", dir.0.to_str().unwrap(), "--quiet"], Some(HOVER));
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    let want = format!(
        "{plant} is not a controller: it has no input position_ref[1..3], yaw_ref and no output motor_cmd[1..4]"
    );
    assert!(err.contains(&want), "{err}\nwanted: {want}");
    // And a controller given as the plant.
    let out =
        quadsim(&["run", "-", "--plant", "QuadPID.fmu", "--out", dir.0.to_str().unwrap(), "--quiet"], Some(HOVER));
    let err = text(&out.stderr);
    assert!(err.contains("QuadPID.fmu is not a plant: it has no input motor_cmd[1..4]"), "{err}");
}

/// A campaign-like batch: short hover cases with a fault, two controllers, one bad case.
fn cases(n: usize) -> String {
    let mut s = String::new();
    for k in 0..n {
        let controller = ["QuadPID.fmu", "QuadFuzzyPID.fmu"][k % 2];
        if k == 3 {
            s.push_str(&format!("{{\"id\": \"c{k}\", \"scenario\": {{\"name\": \"bad\"}}}}\n"));
            continue;
        }
        s.push_str(&format!(
            "{{\"id\": \"c{k}\", \"scenario\": {{\"name\": \"hover_{k}\", \"controller\": \"{controller}\", \"duration\": 0.6, \
             \"step\": 0.005, \"seed\": {}, \"noise\": {{\"position\": 0.01}}, \"reference\": {{\"kind\": \"hold\"}}, \
             \"faults\": [{{\"time\": 0.2, \"input\": \"rotor_effectiveness\", \"index\": {}, \"value\": 0.{}}}]}}}}\n",
            k % 16,
            1 + k % 4,
            k % 10
        ));
    }
    s
}

#[test]
fn batch_answers_the_same_bytes_in_input_order_on_any_number_of_threads() {
    let dir = Scratch::new("batch");
    let file = dir.0.join("cases.jsonl");
    std::fs::write(&file, cases(9)).unwrap();
    let file = file.to_str().unwrap();
    let one = quadsim(&["batch", file, "--jobs", "1", "--no-timing"], None);
    assert!(one.status.success(), "{}", text(&one.stderr));
    let ids: Vec<String> = text(&one.stdout)
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["id"].as_str().unwrap().to_owned())
        .collect();
    assert_eq!(ids, (0..9).map(|k| format!("c{k}")).collect::<Vec<_>>());
    let out = text(&one.stdout);
    assert!(out.lines().nth(3).unwrap().contains("\"error\""), "{out}");
    assert!(!out.contains("wall_s"), "{out}");
    for jobs in ["2", "3"] {
        let many = quadsim(&["batch", file, "--jobs", jobs, "--no-timing"], None);
        assert!(many.status.success(), "{}", text(&many.stderr));
        assert_eq!(text(&many.stdout), out, "--jobs {jobs} differs from --jobs 1");
    }
    // With timing (the default), the lines carry wall_s.
    let timed = quadsim(&["batch", file, "--jobs", "2"], None);
    assert!(text(&timed.stdout).lines().next().unwrap().contains("\"wall_s\""));
}

#[test]
fn feasible_prints_the_oracles_verdict_for_the_final_rotor_effectiveness() {
    let one = r#"{"name": "one", "duration": 4, "step": 0.01, "reference": {"kind": "hold"},
        "faults": [{"time": 1, "input": "rotor_effectiveness", "index": 1, "value": 0}]}"#;
    let out = quadsim(&["feasible", "-"], Some(one));
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_str(text(&out.stdout).trim()).unwrap();
    assert_eq!(v["effectiveness"], serde_json::json!([0.0, 1.0, 1.0, 1.0]));
    assert_eq!(v["verdict"]["feasible"], true);
    assert_eq!(v["verdict"]["mode"], "ThreeRotors");
    // Rotor 2 lost later too: two adjacent rotors, no steady hover.
    let two = one.replace(r#"}]}"#, r#"}, {"time": 2, "input": "rotor_effectiveness", "index": 2, "value": 0}]}"#);
    let out = quadsim(&["feasible", "-"], Some(&two));
    let v: serde_json::Value = serde_json::from_str(text(&out.stdout).trim()).unwrap();
    assert_eq!(v["effectiveness"], serde_json::json!([0.0, 0.0, 1.0, 1.0]));
    assert_eq!(v["verdict"]["feasible"], false);
}
