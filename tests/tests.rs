//! The workspace's integration tests, one binary with a module per area.

mod check_values;
mod dynamics;
mod kinematics_contact;
