//! docs/model.md section 8: closed-form and static quantities of the two
//! benchmark cases against an independent implementation's values.

use bearing_dynamics::rigid_ring::{RigidRingModel, solve_static};
use bearing_dynamics::{Case, ContactStiffness, FaultFrequencies};

fn assert_close(name: &str, got: f64, want: f64, relative: f64) {
    let error = (got - want).abs() / want.abs().max(1e-300);
    assert!(
        error <= relative,
        "{name}: got {got:.9e}, want {want:.9e} (relative error {error:.2e})"
    );
}

#[test]
fn contact_stiffness_matches_model_md_table() {
    let cwru = ContactStiffness::new(&Case::cwru_6205_outer().geometry);
    assert_close("cwru K_i", cwru.inner, 2.49001e10, 1e-5);
    assert_close("cwru K_o", cwru.outer, 2.59972e10, 1e-5);
    assert_close("cwru K_n", cwru.combined, 8.99397e9, 1e-5);
    let paper = ContactStiffness::new(&Case::paper_6307_ball().geometry);
    assert_close("paper K_i", paper.inner, 3.23351e10, 1e-5);
    assert_close("paper K_o", paper.outer, 3.39888e10, 1e-5);
    assert_close("paper K_n", paper.combined, 1.17184e10, 1e-5);
}

#[test]
fn fault_frequencies_match_model_md_table() {
    for (case, want) in [
        (
            Case::cwru_6205_outer(),
            [29.95, 11.9294, 107.3643, 162.1857, 70.5846],
        ),
        (
            Case::paper_6307_ball(),
            [50.0, 19.1330, 153.0643, 246.9357, 100.6619],
        ),
    ] {
        let f = FaultFrequencies::new(&case.geometry, case.operating.shaft_speed);
        for (name, got, want) in [
            ("f_s", f.shaft, want[0]),
            ("FTF", f.ftf, want[1]),
            ("BPFO", f.bpfo, want[2]),
            ("BPFI", f.bpfi, want[3]),
            ("BSF", f.bsf, want[4]),
        ] {
            assert_close(name, got, want, 5e-6);
        }
    }
}

#[test]
fn static_equilibrium_matches_model_md_table() {
    let cwru = solve_static(&RigidRingModel::new(&Case::cwru_6205_outer())).unwrap();
    assert_close("cwru dx", cwru.relative[0], -4.24900e-7, 1e-4);
    assert_close("cwru dy", cwru.relative[1], -1.49571e-5, 1e-5);
    assert!(
        cwru.relative[2].abs() < 1e-15,
        "cwru dz {}",
        cwru.relative[2]
    );
    assert_close("cwru y_p", cwru.positions[4], -3.33333e-5, 1e-5);
    assert_close("cwru max ball load", cwru.max_ball_load, 269.869, 1e-5);

    let paper = solve_static(&RigidRingModel::new(&Case::paper_6307_ball())).unwrap();
    assert!(
        paper.relative[0].abs() < 1e-12,
        "paper dx {}",
        paper.relative[0]
    );
    assert_close("paper dy", paper.relative[1], -6.69294e-6, 1e-5);
    assert_close("paper dz", paper.relative[2], 1.72024e-4, 1e-5);
    assert_close("paper y_p", paper.positions[4], -1.33333e-4, 1e-5);
    assert_close("paper max ball load", paper.max_ball_load, 1770.09, 1e-5);
}
