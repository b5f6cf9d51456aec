#![no_main]
//! Arbitrary bytes as a FOLD file; an editable design that reads is built at T = 0.

use curvefold_fuzz::{build_and_check, check_design};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(d) = curvefold_formats::fold::design_from_str("fuzz.fold", text) {
        check_design(&d);
        build_and_check(&d, 0.0);
    }
});
