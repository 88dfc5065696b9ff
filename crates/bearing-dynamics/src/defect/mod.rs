//! Localized defects (docs/model.md section 4): the extra clearance `lambda` a
//! ball meets when its contact crosses a pit.
//!
//! - `definition`: what a defect is and the checks it must pass against
//!   the bearing it sits in;
//! - [`profile`]: the clearance across a defect for each profile, capped by
//!   the relative sag of the ball's path (a ball cannot reach the bottom of
//!   a pit narrower than itself);
//! - [`resolved`]: a defect resolved against its bearing, the clearance it
//!   gives each ball at each instant (and each of the ball's two contacts),
//!   and the fast lookup of the one ball it can hold;
//! - [`events`]: the times at which a defect's clearance is not smooth,
//!   where the adaptive integrator ends its steps.

mod definition;
pub mod events;
pub mod profile;
pub mod resolved;

pub use definition::{Defect, DefectError, DefectLocation, DefectProfile, MAX_DEFECTS};
pub use events::{EVENT_RESOLUTION, next_kink_time_of};
pub use profile::{
    inner_relative_curvature, outer_relative_curvature, profile_clearance, wrap_angle,
};
pub use resolved::{RacewayClearances, ResolvedDefect};
