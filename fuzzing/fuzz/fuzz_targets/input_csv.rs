//! libFuzzer on `pgnn_fuzzing::targets::input_csv`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| pgnn_fuzzing::targets::input_csv(data));
