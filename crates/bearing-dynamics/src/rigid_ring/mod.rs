//! The rigid-ring 6-DOF model of docs/model.md (`rigid-ring-6dof`), sections 3
//! and 5: balls are massless springs between two rigid rings. Each one's
//! load follows from the rings' relative displacement, its orbital angle
//! and any defect clearance it meets, so the whole bearing reduces to three
//! contact force components on the inner ring; the shaft, the pedestal
//! (outer ring) and a resonator on the pedestal carry the dynamics
//! ([`crate::supports`]).
//!
//! - [`equations`]: the model in its plain form, ball after ball, as
//!   section 3 reads;
//! - [`kernel`] and `kernel_avx2`: the same contact sum written for speed
//!   (a block of balls at a time, one sine and cosine a step), the AVX2
//!   copy in intrinsics, over the data layout of `lanes`; the kernel is
//!   held to the plain form, the AVX2 copy to the kernel bit for bit;
//! - [`statics`]: the static equilibrium every run starts from;
//! - [`system`]: the model as the integrator takes it.

pub mod equations;
pub mod kernel;
#[cfg(target_arch = "x86_64")]
mod kernel_avx2;
mod lanes;
pub mod statics;
pub mod system;

pub use equations::{ContactForces, RigidRingModel};
pub use kernel::StepContext;
pub use statics::{StaticError, solve_static};
pub use system::RigidRingSystem;
