//! Kinematic multipliers of the CWRU 6205 and the Hamrock-Brewe contact
//! stiffness against the exact Hertz solution.

use bearing_dynamics::catalogue::lookup;
use bearing_dynamics::contact::{ContactCurvature, hamrock_brewe_stiffness, series_stiffness};
use bearing_dynamics::{ContactStiffness, FaultFrequencies};
use bearing_tests::exact_hertz_stiffness;

#[test]
fn cwru_6205_fault_frequency_multipliers() {
    let geometry = lookup("6205").unwrap().geometry();
    // One revolution per second: the frequencies are the orders.
    let orders = FaultFrequencies::new(&geometry, 2.0 * std::f64::consts::PI);
    for (name, got, want) in [
        ("BPFI", orders.bpfi, 5.4152),
        ("BPFO", orders.bpfo, 3.5848),
        ("FTF", orders.ftf, 0.39828),
        ("2xBSF", 2.0 * orders.bsf, 4.7135),
    ] {
        assert!(
            (got - want).abs() < 5e-4,
            "{name}: {got:.5} vs CWRU's {want}"
        );
    }
}

#[test]
fn catalogue_names_are_found_with_common_prefixes() {
    assert_eq!(lookup("SKF-6205").unwrap().ball_count, 9);
    assert_eq!(lookup("cwru-6205").unwrap().name, "6205");
    assert!(lookup("6307").unwrap().is_estimate);
    assert!(lookup("6205").is_some_and(|e| !e.is_estimate));
    assert!(lookup("7205").is_none());
}

#[test]
fn hamrock_brewe_against_the_exact_hertz_solution() {
    let mut geometry = lookup("6205").unwrap().geometry();
    geometry.inner_groove_ratio = 0.52;
    geometry.outer_groove_ratio = 0.53;
    let e_reduced = geometry.reduced_modulus();
    let approx = ContactStiffness::new(&geometry);
    let exact_inner = {
        let c = ContactCurvature::inner(&geometry);
        exact_hertz_stiffness(c.inv_rx, c.inv_ry, e_reduced)
    };
    let exact_outer = {
        let c = ContactCurvature::outer(&geometry);
        exact_hertz_stiffness(c.inv_rx, c.inv_ry, e_reduced)
    };
    let exact_combined = series_stiffness(exact_inner, exact_outer);
    // Issue 2 asks for 1 % on all three. At these ellipticity ratios (R_y/R_x
    // = 32.6 inner, 14.7 outer) the Hamrock-Brewe closed forms are off by
    // +1.27 % (K_i) and -1.42 % (K_o), measured here and with SciPy's
    // ellipk/ellipe; the errors nearly cancel in the series K_n (-0.1 %).
    // docs/model.md prescribes Hamrock-Brewe, so the bound is 1 % for K_n, the
    // stiffness the model uses, and 1.5 % for each raceway.
    for (name, got, want, bound) in [
        ("K_i", approx.inner, exact_inner, 0.015),
        ("K_o", approx.outer, exact_outer, 0.015),
        ("K_n", approx.combined, exact_combined, 0.01),
    ] {
        let error = (got - want).abs() / want;
        assert!(
            error < bound,
            "{name}: Hamrock-Brewe {got:.5e} vs exact {want:.5e} ({:.2} %)",
            100.0 * error
        );
    }
    let inner_error = approx.inner / exact_inner - 1.0;
    let outer_error = approx.outer / exact_outer - 1.0;
    assert!(
        (inner_error - 0.0127).abs() < 5e-4,
        "K_i error {inner_error}"
    );
    assert!(
        (outer_error + 0.0142).abs() < 5e-4,
        "K_o error {outer_error}"
    );
    // The literature's 8.753e9 N/m^1.5 for this bearing assumes slightly
    // stiffer steel; ours must be near it but below.
    assert!(
        approx.combined < 8.753e9 && approx.combined > 0.9 * 8.753e9,
        "K_n {:.4e}",
        approx.combined
    );
    // The closed form itself, once by hand for the inner contact.
    let c = ContactCurvature::inner(&geometry);
    assert_eq!(hamrock_brewe_stiffness(c, e_reduced), approx.inner);
}

#[test]
fn exact_hertz_reference_reproduces_a_textbook_value() {
    // The reference on a case with a closed form: a ball on a flat.
    let radius: f64 = 0.005;
    let e_reduced = 2.2e11;
    let circular = exact_hertz_stiffness(1.0 / radius, 1.0 / radius * (1.0 - 1e-9), e_reduced);
    // Hertz: Q = (4/3) E* sqrt(r) delta^1.5 with E* = E'/2 for equal
    // materials and r the ball radius against a flat.
    let hertz = 4.0 / 3.0 * (e_reduced / 2.0) * radius.sqrt();
    let error = (circular - hertz).abs() / hertz;
    assert!(
        error < 1e-3,
        "exact reference {circular:.5e} vs circular Hertz {hertz:.5e}"
    );
}

#[test]
fn the_contact_half_width_is_hertz_s() {
    use bearing_dynamics::contact::contact_half_width;
    // A ball on a flat: Hertz's radius a = (3 Q r / (4 E*))^(1/3),
    // E* = E'/2.
    let (radius, e_reduced, load): (f64, f64, f64) = (0.005, 2.2e11, 800.0);
    let flat = ContactCurvature {
        inv_rx: 1.0 / radius,
        inv_ry: 1.0 / radius,
    };
    let hertz = (3.0 * load * radius / (4.0 * e_reduced / 2.0)).cbrt();
    let got = contact_half_width(flat, e_reduced, load);
    assert!((got / hertz - 1.0).abs() < 1e-12, "{got:e} vs {hertz:e}");
    // On a raceway, the same approximations as the stiffness: the approach
    // delta = (Q / K)^(2/3) is Ff b^2 / (2 Ee R) (Hamrock and Brewe).
    let geometry = lookup("6205").unwrap().geometry();
    let c = ContactCurvature::inner(&geometry);
    let k = hamrock_brewe_stiffness(c, geometry.reduced_modulus());
    let b = contact_half_width(c, geometry.reduced_modulus(), load);
    let r = 1.0 / (c.inv_rx + c.inv_ry);
    let a_r = c.inv_rx / c.inv_ry;
    let (half_pi, ln) = (std::f64::consts::FRAC_PI_2, a_r.ln());
    let (ee, ff) = (1.0 + (half_pi - 1.0) / a_r, half_pi + (half_pi - 1.0) * ln);
    let delta = (load / k).powf(2.0 / 3.0);
    let from_b = ff * b * b / (2.0 * ee * r);
    assert!(
        (from_b / delta - 1.0).abs() < 1e-12,
        "{from_b:e} vs {delta:e}"
    );
    assert!(
        b > 0.1e-3 && b < 0.3e-3,
        "6205 inner contact at 800 N: b = {b:e}"
    );
}
