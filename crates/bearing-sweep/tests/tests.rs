//! Integration tests of the sweep orchestrator, built as one binary.

mod plan;
mod run;
mod spec_errors;
mod support;
