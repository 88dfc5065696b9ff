//! Library-level tests of bearing-report, on synthetic sweep tables and on
//! the committed `results/paper-6307/` study. One test binary, a module
//! per area.

mod beside;
mod figures;
mod paper;
mod support;
mod tables;
