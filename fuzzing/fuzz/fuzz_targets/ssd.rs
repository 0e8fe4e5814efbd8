//! libFuzzer on `pgnn_fuzzing::targets::ssd`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| pgnn_fuzzing::targets::ssd(data));
