//! Writes the seeds of [`pgnn_fuzzing::seeds::all`] into `fuzzing/fuzz/corpus/<target>/` (files
//! already there, e.g. hand-written seeds and what libFuzzer found, are kept).

fn main() {
    let scratch = tempfile::tempdir().expect("a scratch folder");
    let corpus = pgnn_fuzzing::run::corpus_dir();
    for (target, name, bytes) in pgnn_fuzzing::seeds::all(scratch.path()) {
        let dir = corpus.join(target);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(&name), &bytes).unwrap();
        println!("{target}/{name}: {} bytes", bytes.len());
    }
}
