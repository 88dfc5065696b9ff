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
//! "Exactly" is a comparison of text as well as of values: the binary
//! prints each number in its shortest form that reads back to the same
//! `f64` (one text per value), and the stored file keeps those texts as
//! printed, only laid out one member a line. Parsed values alone would not
//! do: serde_json's default float parser is best-effort, and may read two
//! neighbouring shortest forms as one `f64`. On a mismatch the parsed
//! objects are walked to name each member that moved, from what to what.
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

/// `"wall_s":NUMBER` taken out of the compact object, with the comma that
/// joined it to its neighbours.
fn without_wall_time(compact: &str) -> String {
    const KEY: &str = "\"wall_s\":";
    assert_eq!(
        compact.matches(KEY).count(),
        1,
        "the --json object has one solver.wall_s: {compact}"
    );
    let start = compact.find(KEY).unwrap();
    let value_start = start + KEY.len();
    let value_end = value_start
        + compact[value_start..]
            .find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))
            .expect("the object goes on after wall_s");
    if compact[..start].ends_with(',') {
        format!("{}{}", &compact[..start - 1], &compact[value_end..])
    } else {
        let after = value_end + usize::from(compact[value_end..].starts_with(','));
        format!("{}{}", &compact[..start], &compact[after..])
    }
}

/// A compact JSON text laid out one member or element a line, indented by
/// two spaces a level, its strings and numbers as they are.
fn one_member_a_line(compact: &str) -> String {
    let mut out = String::with_capacity(2 * compact.len());
    let (mut depth, mut in_string, mut escaped) = (0usize, false, false);
    let newline = |out: &mut String, depth: usize| {
        out.push('\n');
        out.extend(std::iter::repeat_n(' ', 2 * depth));
    };
    for c in compact.chars() {
        if in_string {
            out.push(c);
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => in_string = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => {
                in_string = true;
                out.push(c);
            }
            '{' | '[' => {
                out.push(c);
                depth += 1;
                newline(&mut out, depth);
            }
            '}' | ']' => {
                depth -= 1;
                newline(&mut out, depth);
                out.push(c);
            }
            ',' => {
                out.push(c);
                newline(&mut out, depth);
            }
            ':' => out.push_str(": "),
            c if c.is_whitespace() => {}
            c => out.push(c),
        }
    }
    out.push('\n');
    out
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

/// What moved between two laid-out objects: the members by value, or,
/// where the values read back equal (see the module doc), the lines.
fn describe_changes(golden: &str, now: &str) -> Vec<String> {
    let mut found = Vec::new();
    match (
        serde_json::from_str::<Value>(golden),
        serde_json::from_str::<Value>(now),
    ) {
        (Ok(g), Ok(n)) => differences("", &g, &n, &mut found),
        (g, n) => found.push(format!(
            "not both JSON: golden {:?}, now {:?}",
            g.err(),
            n.err()
        )),
    }
    if found.is_empty() {
        found.extend(
            golden
                .lines()
                .zip(now.lines())
                .filter(|(g, n)| g != n)
                .map(|(g, n)| format!("golden `{}`, now `{}`", g.trim(), n.trim())),
        );
    }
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
    let stdout = String::from_utf8(output.stdout).unwrap();
    let now = one_member_a_line(&without_wall_time(stdout.trim()));
    let golden_file = format!("tests/golden/{name}.{model}.json");
    let golden_path = root.join(&golden_file);
    let golden = std::fs::read_to_string(&golden_path);
    let update = std::env::var_os(UPDATE_VARIABLE).is_some_and(|v| v == "1");
    if update {
        match &golden {
            Ok(golden) if *golden == now => {}
            Ok(golden) => eprintln!(
                "{golden_file}: updated; moved:\n  {}",
                describe_changes(golden, &now).join("\n  ")
            ),
            Err(_) => eprintln!("{golden_file}: written"),
        }
        std::fs::write(&golden_path, &now).unwrap();
        return;
    }
    let golden = golden.unwrap_or_else(|e| {
        panic!("{golden_file}: {e}; `{UPDATE_VARIABLE}=1 cargo test -p bearing-cli --test golden` writes it")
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

#[test]
fn the_layout_keeps_every_number_as_printed() {
    let compact =
        r#"{"a":{"b":[1,2.5e-7,-0.1]},"s":"x,{y}:\"z\"","solver":{"steps":3,"wall_s":1.25e-3}}"#;
    let laid_out = one_member_a_line(&without_wall_time(compact));
    assert_eq!(
        laid_out,
        "{\n  \"a\": {\n    \"b\": [\n      1,\n      2.5e-7,\n      -0.1\n    ]\n  },\n  \"s\": \"x,{y}:\\\"z\\\"\",\n  \"solver\": {\n    \"steps\": 3\n  }\n}\n"
    );
    let reread: Value = serde_json::from_str(&laid_out).unwrap();
    let mut original: Value = serde_json::from_str(compact).unwrap();
    original["solver"].as_object_mut().unwrap().remove("wall_s");
    assert_eq!(reread, original);
}
