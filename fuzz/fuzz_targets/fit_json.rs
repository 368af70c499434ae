//! JSON input → fit → evaluate → every writer (streamed motion file, sample CSV, export) →
//! motion file round trip; and motion files
//! read directly. Any panic, and any non-finite number in the output, is a crash. The
//! path itself is `rational_motion_tests::fuzz::replay`, which the regression tests
//! replay recorded crash inputs through.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| rational_motion_tests::fuzz::replay(data));
