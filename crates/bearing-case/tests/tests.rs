//! Integration tests of the case file, one module per area.

mod catalogue;
mod columns;
mod errors;
mod fields;
mod json;
mod robust;
mod shipped;
mod util;
