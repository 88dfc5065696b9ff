//! The workspace's integration tests, one binary with a module per area.

mod acquisition;
mod ball_resolved;
mod ball_resolved_implicit;
mod check_values;
mod diagnosis;
mod dynamics;
mod instruction_sets;
mod kinematics_contact;
mod measurement_noise;
mod reference_path;
mod surface;
