#![no_main]
//! Arbitrary bytes as a design JSON file; a design that reads is built at T = 0.

use curvefold_fuzz::{build_and_check, check_design, write_all};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(d) = curvefold_formats::design_json::from_str("fuzz.json", text) {
        check_design(&d);
        if let Some(m) = build_and_check(&d, 0.0) {
            write_all(&d, &m);
        }
    }
});
