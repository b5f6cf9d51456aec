#![no_main]
//! Arbitrary bytes (lossy UTF-8) as a P.txt; a design that reads is built at T = 0.

use curvefold_fuzz::{build_and_check, check_design, write_all};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(d) = curvefold_formats::original::parse_p_txt("P.txt", &text) {
        check_design(&d);
        if let Some(m) = build_and_check(&d, 0.0) {
            write_all(&d, &m);
        }
    }
});
