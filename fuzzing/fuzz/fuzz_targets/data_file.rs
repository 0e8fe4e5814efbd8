//! libFuzzer on `pgnn_fuzzing::targets::data_file`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| pgnn_fuzzing::targets::data_file(data));
