//! Integration tests of the sweep orchestrator, built as one binary.

mod columns;
mod plan;
mod run;
mod spec_errors;
mod support;
