//! Any bytes as a case file, in both formats: parsing and resolving
//! either refuse with a field error or give a case, and never panic,
//! abort or hang (docs/case-format.md).

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for result in [
        bearing_case::parse_case_toml(text),
        bearing_case::parse_case_json(text),
    ] {
        match result {
            Ok(resolved) => {
                // A resolved case names its labels and columns without fault.
                let _ = bearing_case::flatten_user_columns(&resolved.user);
            }
            Err(error) => {
                let _ = error.to_string();
            }
        }
    }
});
