//! Instances keep all their state to themselves: in other threads and side by side in one
//! thread they give exactly what one instance gives alone.

use super::Subject;

pub fn two_instances_in_two_threads_equal_one_alone(s: &Subject) {
    let n = s.long_run;
    let alone = s.run(&s.initialized("alone"), 0, n);
    let alone_other = s.run(&s.initialized_other("alone-other"), 0, n);
    assert_ne!(
        alone, alone_other,
        "the other configuration gives other outputs"
    );
    let (a, b) = std::thread::scope(|scope| {
        let a = scope.spawn(|| s.run(&s.initialized("thread-a"), 0, n));
        let b = scope.spawn(|| s.run(&s.initialized_other("thread-b"), 0, n));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!(a, alone);
    assert_eq!(b, alone_other);
}

pub fn two_live_instances_in_one_thread_do_not_interfere(s: &Subject) {
    let n = s.long_run / 4;
    let alone = s.run(&s.initialized("alone"), 0, n);
    let alone_other = s.run(&s.initialized_other("alone-other"), 0, n);
    let (a, b) = (s.initialized("one"), s.initialized_other("two"));
    let (mut got_a, mut got_b) = (Vec::new(), Vec::new());
    for k in 0..n {
        got_a.extend(s.run(&a, k, 1));
        got_b.extend(s.run(&b, k, 1));
    }
    assert_eq!(got_a, alone);
    assert_eq!(got_b, alone_other);
    assert!(a.messages().is_empty() && b.messages().is_empty());
}
