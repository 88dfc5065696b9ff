//! Any bytes as a sweep spec, in both formats: parsing and laying out the
//! plan either refuse with a field error or give a plan, and never panic,
//! abort or hang (docs/sweep-spec.md). A base case named by path is looked
//! for in an empty folder, so only inline bases resolve; plans of more than
//! a few hundred combinations are parsed but not laid out, so each input
//! stays fast.

#![no_main]

use bearing_sweep::{Format, Plan, SpecSource, SweepSpec, combination_count};
use libfuzzer_sys::fuzz_target;

/// The most combinations an input is laid out with.
const MAX_LAID_OUT: u64 = 256;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let nowhere = std::env::temp_dir().join("bearing-fuzz-empty");
    for format in [Format::Toml, Format::Json] {
        let Ok(source) = SpecSource::from_text("fuzz".into(), text.into(), format, &nowhere) else {
            continue;
        };
        let Ok(spec) = SweepSpec::parse(&source) else {
            continue;
        };
        if combination_count(&spec).is_ok_and(|n| n <= MAX_LAID_OUT) {
            if let Ok(plan) = Plan::build(&source) {
                for case in plan.cases() {
                    let _ = plan.describe(case);
                }
            }
        }
    }
});
