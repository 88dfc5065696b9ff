pub mod catalogue;
pub mod simulate;
