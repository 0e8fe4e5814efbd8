//! libFuzzer on `pgnn_fuzzing::targets::model_file`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| pgnn_fuzzing::targets::model_file(data));
