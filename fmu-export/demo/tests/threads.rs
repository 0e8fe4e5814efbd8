//! Instances keep all state to themselves: two in two threads give what one gives alone.

mod common;

use common::*;
use fmu_export::abi::Fmi2Status;

fn trajectory(name: &str, k: f64, t_const: f64) -> Vec<f64> {
    let inst = initialized(name, 0.0, &[(VR_K, k), (VR_T, t_const)]);
    (0..2000)
        .map(|n| {
            let u = (f64::from(n) * 0.01).sin();
            assert_eq!(inst.set_real(&[(VR_U, u)]), Fmi2Status::OK);
            assert_eq!(inst.step(f64::from(n) * 1e-3, 1e-3), Fmi2Status::OK);
            inst.get_real(VR_X)
        })
        .collect()
}

#[test]
fn two_instances_in_two_threads_equal_one_alone() {
    let alone_a = trajectory("alone-a", 2.0, 0.1);
    let alone_b = trajectory("alone-b", -1.0, 0.05);
    let a = std::thread::spawn(|| trajectory("thread-a", 2.0, 0.1));
    let b = std::thread::spawn(|| trajectory("thread-b", -1.0, 0.05));
    assert_eq!(a.join().unwrap(), alone_a);
    assert_eq!(b.join().unwrap(), alone_b);
    assert_ne!(alone_a, alone_b);
}

#[test]
fn two_live_instances_in_one_thread_do_not_interfere() {
    let a = initialized("one", 0.0, &[(VR_K, 3.0), (VR_U, 1.0)]);
    let b = initialized("two", 0.0, &[(VR_K, -3.0), (VR_U, 1.0)]);
    assert_eq!(a.step(0.0, 0.5), Fmi2Status::OK);
    assert_eq!(b.step(0.0, 0.5), Fmi2Status::OK);
    assert_eq!(a.get_real(VR_X), -b.get_real(VR_X));
    assert_eq!(a.get_real(VR_X), exact(0.0, 3.0, 1.0, 1.0, 0.5));
    assert!(a.messages().is_empty() && b.messages().is_empty());
}
