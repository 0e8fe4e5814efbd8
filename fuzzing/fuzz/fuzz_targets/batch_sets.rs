//! libFuzzer on `pgnn_fuzzing::targets::batch_sets`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| pgnn_fuzzing::targets::batch_sets(data));
