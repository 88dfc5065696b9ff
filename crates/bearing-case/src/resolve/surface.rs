//! `[surface]`: one waviness harmonic per raceway and for one ball, and a
//! shaft unbalance (docs/model.md section 9), into the core's
//! [`SurfaceTerms`]. A harmonic is present when its order is given; its
//! amplitude is then required, and an amplitude without an order is an
//! error rather than a setting silently ignored. A raceway's roughness is
//! present when its rms is given, and then needs its correlation length.

use super::checks::err;
use crate::error::FieldError;
use crate::fields::{SURFACE, check_fields};
use crate::schema::SurfaceSpec;
use crate::units::{G_MM, UM, position_angle_to_si};
use bearing_dynamics::{Raceway, Roughness, SurfaceTerms, Unbalance, Waviness, WavySurface};

/// Harmonics a raceway's roughness is made of unless the case says.
pub const DEFAULT_ROUGHNESS_HARMONICS: u64 = 32;
/// Most harmonics a raceway's roughness may be made of.
pub const MAX_ROUGHNESS_HARMONICS: u64 = 4096;

/// One harmonic's keys as given.
struct Harmonic {
    name: &'static str,
    order: Option<u64>,
    amplitude_um: Option<f64>,
    phase_deg: Option<f64>,
}

/// The filled section, with every default written, and the core's terms.
pub(super) fn resolve_surface(
    spec: &SurfaceSpec,
    ball_count: usize,
) -> Result<(SurfaceSpec, SurfaceTerms), FieldError> {
    if spec.is_empty() {
        return Ok((SurfaceSpec::default(), SurfaceTerms::default()));
    }
    check_fields("surface.", SURFACE, spec)?;
    let harmonics = [
        Harmonic {
            name: "outer",
            order: spec.outer_waviness_order,
            amplitude_um: spec.outer_waviness_um,
            phase_deg: spec.outer_waviness_phase_deg,
        },
        Harmonic {
            name: "inner",
            order: spec.inner_waviness_order,
            amplitude_um: spec.inner_waviness_um,
            phase_deg: spec.inner_waviness_phase_deg,
        },
        Harmonic {
            name: "ball",
            order: spec.ball_waviness_order,
            amplitude_um: spec.ball_waviness_um,
            phase_deg: spec.ball_waviness_phase_deg,
        },
    ];
    let mut filled = SurfaceSpec::default();
    let mut waviness = Vec::new();
    for h in &harmonics {
        let key = |what: &str| format!("surface.{}_waviness_{what}", h.name);
        let Some(order) = h.order else {
            if h.amplitude_um.is_some() || h.phase_deg.is_some() {
                return Err(err(
                    key("order"),
                    format!(
                        "give the order of the {} waviness harmonic with its amplitude and phase",
                        h.name
                    ),
                ));
            }
            continue;
        };
        if order == 0 || order > u32::MAX as u64 {
            return Err(err(
                key("order"),
                format!("an order must be a whole number of at least 1, got {order}"),
            ));
        }
        let Some(amplitude_um) = h.amplitude_um else {
            return Err(err(
                key("um"),
                format!(
                    "a waviness harmonic needs its amplitude (`{}_waviness_um`)",
                    h.name
                ),
            ));
        };
        let phase_deg = h.phase_deg.unwrap_or(0.0);
        let surface = match h.name {
            "outer" => {
                filled.outer_waviness_order = Some(order);
                filled.outer_waviness_um = Some(amplitude_um);
                filled.outer_waviness_phase_deg = Some(phase_deg);
                WavySurface::Outer
            }
            "inner" => {
                filled.inner_waviness_order = Some(order);
                filled.inner_waviness_um = Some(amplitude_um);
                filled.inner_waviness_phase_deg = Some(phase_deg);
                WavySurface::Inner
            }
            _ => {
                let ball = spec.ball_waviness_ball.unwrap_or(0);
                if ball >= ball_count {
                    return Err(err(
                        "surface.ball_waviness_ball",
                        format!(
                            "a ball index must be below the ball count {ball_count}, got {ball}"
                        ),
                    ));
                }
                filled.ball_waviness_order = Some(order);
                filled.ball_waviness_um = Some(amplitude_um);
                filled.ball_waviness_phase_deg = Some(phase_deg);
                filled.ball_waviness_ball = Some(ball);
                WavySurface::Ball { ball }
            }
        };
        waviness.push(Waviness {
            surface,
            order: order as u32,
            amplitude: UM.to_si(amplitude_um),
            phase: position_angle_to_si(phase_deg),
        });
    }
    if spec.ball_waviness_ball.is_some() && spec.ball_waviness_order.is_none() {
        return Err(err(
            "surface.ball_waviness_order",
            "give the order of the ball waviness harmonic with its ball",
        ));
    }
    let unbalance = match (spec.unbalance_g_mm, spec.unbalance_phase_deg) {
        (Some(g_mm), phase) => {
            let phase_deg = phase.unwrap_or(0.0);
            filled.unbalance_g_mm = Some(g_mm);
            filled.unbalance_phase_deg = Some(phase_deg);
            Some(Unbalance {
                mass_radius: G_MM.to_si(g_mm),
                phase: position_angle_to_si(phase_deg),
            })
        }
        (None, Some(_)) => {
            return Err(err(
                "surface.unbalance_g_mm",
                "give the unbalance `unbalance_g_mm` with its phase",
            ));
        }
        (None, None) => None,
    };
    let roughness = resolve_roughness(spec, &mut filled)?;
    Ok((
        filled,
        SurfaceTerms {
            waviness,
            unbalance,
            roughness,
        },
    ))
}

/// Each raceway's roughness, its keys written into `filled`.
fn resolve_roughness(
    spec: &SurfaceSpec,
    filled: &mut SurfaceSpec,
) -> Result<Vec<Roughness>, FieldError> {
    let given = [
        (
            "outer",
            Raceway::Outer,
            spec.outer_roughness_um,
            spec.outer_roughness_correlation_um,
        ),
        (
            "inner",
            Raceway::Inner,
            spec.inner_roughness_um,
            spec.inner_roughness_correlation_um,
        ),
    ];
    let any = given.iter().any(|g| g.2.is_some());
    if !any {
        for (name, _, _, correlation) in &given {
            if correlation.is_some() {
                return Err(err(
                    format!("surface.{name}_roughness_um"),
                    format!("give the rms `{name}_roughness_um` with its correlation length"),
                ));
            }
        }
        for (key, value) in [
            ("roughness_harmonics", spec.roughness_harmonics.is_some()),
            ("roughness_seed", spec.roughness_seed.is_some()),
        ] {
            if value {
                return Err(err(
                    format!("surface.{key}"),
                    "give a raceway's roughness (`outer_roughness_um` or `inner_roughness_um`) with it",
                ));
            }
        }
        return Ok(Vec::new());
    }
    let harmonics = spec
        .roughness_harmonics
        .unwrap_or(DEFAULT_ROUGHNESS_HARMONICS);
    if !(1..=MAX_ROUGHNESS_HARMONICS).contains(&harmonics) {
        return Err(err(
            "surface.roughness_harmonics",
            format!("must be a whole number from 1 to {MAX_ROUGHNESS_HARMONICS}, got {harmonics}"),
        ));
    }
    let seed = spec.roughness_seed.unwrap_or(0);
    filled.roughness_harmonics = Some(harmonics);
    filled.roughness_seed = Some(seed);
    let mut out = Vec::new();
    for (name, raceway, rms_um, correlation_um) in given {
        let Some(rms_um) = rms_um else {
            if correlation_um.is_some() {
                return Err(err(
                    format!("surface.{name}_roughness_um"),
                    format!("give the rms `{name}_roughness_um` with its correlation length"),
                ));
            }
            continue;
        };
        let Some(correlation_um) = correlation_um else {
            return Err(err(
                format!("surface.{name}_roughness_correlation_um"),
                format!(
                    "a roughness needs its correlation length (`{name}_roughness_correlation_um`)"
                ),
            ));
        };
        match raceway {
            Raceway::Outer => {
                filled.outer_roughness_um = Some(rms_um);
                filled.outer_roughness_correlation_um = Some(correlation_um);
            }
            Raceway::Inner => {
                filled.inner_roughness_um = Some(rms_um);
                filled.inner_roughness_correlation_um = Some(correlation_um);
            }
        }
        out.push(Roughness {
            raceway,
            rms: UM.to_si(rms_um),
            correlation_length: UM.to_si(correlation_um),
            seed,
            harmonics: harmonics as u32,
        });
    }
    Ok(out)
}
