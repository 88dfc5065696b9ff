//! Golden results: the `bearing simulate CASE --json` object of the two
//! docs/model.md benchmark cases (`sweeps/cases/`) and of an inner-race and a
//! ball defect on the cwru-6205 rig (`tests/golden/cases/`), each in both
//! models, held to the objects stored in `tests/golden/` exactly: every
//! statistic, frequency, static value and solver count (steps, rejected
//! steps, right-hand-side evaluations), everything but `solver.wall_s`.
//! A refactoring leaves them bit for bit as they are; a change that is
//! meant to move results updates them in a commit of its own that says
//! why. The ball-resolved run of a case is its file with `model =
//! "ball-resolved"` in place of `model = "rigid-ring-6dof"`.
//!
//! Regenerate after such a change (with `-- --nocapture` the test prints
//! what moved):
//!
//! ```text
//! BEARING_UPDATE_GOLDEN=1 cargo test -p bearing-cli --test golden
//! ```
//!
//! "Exactly" is f64 equality of every number: serde_json reads numbers
//! back exactly as printed (the workspace enables its `float_roundtrip`),
//! and the stored files are the objects as serde_json lays them out.
//!
//! The numbers depend on the platform's floating point only through the
//! system's `sin`, `cos`, `powf`, `exp` and the FFT's choice of kernels
//! (rustfft picks SIMD kernels by processor), so the files hold for the
//! x86-64 machines the project is built and checked on.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const UPDATE_VARIABLE: &str = "BEARING_UPDATE_GOLDEN";

/// The model line every golden case file carries; the ball-resolved run
/// replaces it.
const RIGID_RING_LINE: &str = "model = \"rigid-ring-6dof\"";

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The `--json` object less `solver.wall_s`, the one value that differs
/// between runs.
fn without_wall_time(mut object: Value) -> Value {
    let removed = object
        .get_mut("solver")
        .and_then(Value::as_object_mut)
        .and_then(|solver| solver.remove("wall_s"));
    assert!(
        removed.is_some(),
        "the --json object has a solver.wall_s: {object}"
    );
    object
}

/// Every member of `now` that differs from `golden`, as `path: golden A,
/// now B`.
fn differences(path: &str, golden: &Value, now: &Value, found: &mut Vec<String>) {
    match (golden, now) {
        (Value::Object(g), Value::Object(n)) => {
            for (key, g_value) in g {
                let inner = format!("{path}.{key}");
                match n.get(key) {
                    Some(n_value) => differences(&inner, g_value, n_value, found),
                    None => found.push(format!("{inner}: golden {g_value}, now missing")),
                }
            }
            for (key, n_value) in n {
                if !g.contains_key(key) {
                    found.push(format!("{path}.{key}: not in golden, now {n_value}"));
                }
            }
        }
        (Value::Array(g), Value::Array(n)) if g.len() == n.len() => {
            for (k, (g_value, n_value)) in g.iter().zip(n).enumerate() {
                differences(&format!("{path}[{k}]"), g_value, n_value, found);
            }
        }
        (Value::Number(g), Value::Number(n)) if g.is_f64() || n.is_f64() => {
            let (g, n) = (g.as_f64().unwrap(), n.as_f64().unwrap());
            if g != n {
                found.push(format!(
                    "{path}: golden {g:?}, now {n:?} (relative change {:.3e})",
                    (n - g) / g.abs()
                ));
            }
        }
        (g, n) if g != n => found.push(format!("{path}: golden {g}, now {n}")),
        _ => {}
    }
}

/// What moved between two objects, member by member.
fn describe_changes(golden: &Value, now: &Value) -> Vec<String> {
    let mut found = Vec::new();
    differences("", golden, now, &mut found);
    found
}

/// Runs `case` (a path under the workspace root) in `model` and holds its
/// object to `tests/golden/NAME.MODEL.json`.
fn check(name: &str, case: &str, model: &str) {
    let root = workspace_root();
    let text = std::fs::read_to_string(root.join(case)).unwrap();
    assert_eq!(
        text.lines().filter(|l| *l == RIGID_RING_LINE).count(),
        1,
        "{case}: a golden case file carries the line `{RIGID_RING_LINE}` once"
    );
    let dir = tempfile::tempdir().unwrap();
    let case_file = dir.path().join(format!("{name}.toml"));
    std::fs::write(
        &case_file,
        text.replace(RIGID_RING_LINE, &format!("model = \"{model}\"")),
    )
    .unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_bearing"))
        .arg("simulate")
        .arg(&case_file)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{case} ({model}): {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let now = without_wall_time(serde_json::from_slice(&output.stdout).unwrap());
    let golden_file = format!("tests/golden/{name}.{model}.json");
    let golden_path = root.join(&golden_file);
    let golden: Option<Value> = std::fs::read_to_string(&golden_path)
        .ok()
        .map(|text| serde_json::from_str(&text).unwrap());
    let update = std::env::var_os(UPDATE_VARIABLE).is_some_and(|v| v == "1");
    if update {
        match &golden {
            Some(golden) if *golden == now => {}
            Some(golden) => eprintln!(
                "{golden_file}: updated; moved:\n  {}",
                describe_changes(golden, &now).join("\n  ")
            ),
            None => eprintln!("{golden_file}: written"),
        }
        let text = serde_json::to_string_pretty(&now).unwrap() + "\n";
        std::fs::write(&golden_path, text).unwrap();
        return;
    }
    let golden = golden.unwrap_or_else(|| {
        panic!("{golden_file}: missing; `{UPDATE_VARIABLE}=1 cargo test -p bearing-cli --test golden` writes it")
    });
    if golden != now {
        panic!(
            "{case} ({model}) moved from {golden_file}:\n  {}\nA change meant to move results: `{UPDATE_VARIABLE}=1 cargo test -p bearing-cli --test golden`, committed on its own with the reason",
            describe_changes(&golden, &now).join("\n  ")
        );
    }
}

const CWRU_6205_OUTER: &str = "sweeps/cases/cwru-6205-outer.toml";
const PAPER_6307_BALL: &str = "sweeps/cases/paper-6307-ball.toml";
const CWRU_6205_INNER: &str = "tests/golden/cases/cwru-6205-inner.toml";
const CWRU_6205_BALL: &str = "tests/golden/cases/cwru-6205-ball.toml";

#[test]
fn cwru_6205_outer_rigid_ring() {
    check("cwru-6205-outer", CWRU_6205_OUTER, "rigid-ring-6dof");
}

#[test]
fn cwru_6205_outer_ball_resolved() {
    check("cwru-6205-outer", CWRU_6205_OUTER, "ball-resolved");
}

#[test]
fn paper_6307_ball_rigid_ring() {
    check("paper-6307-ball", PAPER_6307_BALL, "rigid-ring-6dof");
}

#[test]
fn paper_6307_ball_ball_resolved() {
    check("paper-6307-ball", PAPER_6307_BALL, "ball-resolved");
}

#[test]
fn cwru_6205_inner_rigid_ring() {
    check("cwru-6205-inner", CWRU_6205_INNER, "rigid-ring-6dof");
}

#[test]
fn cwru_6205_inner_ball_resolved() {
    check("cwru-6205-inner", CWRU_6205_INNER, "ball-resolved");
}

#[test]
fn cwru_6205_ball_rigid_ring() {
    check("cwru-6205-ball", CWRU_6205_BALL, "rigid-ring-6dof");
}

#[test]
fn cwru_6205_ball_ball_resolved() {
    check("cwru-6205-ball", CWRU_6205_BALL, "ball-resolved");
}
