//! The parameter count of a layout with checked arithmetic (docs/hostile_input.md): a size read from a
//! file whose count overflows is `None` (saturated in `len`), never a wrapped small number,
//! and a network of such a size is refused by name.

use pgnn_network::{Activation, Kind, Layout, MinMax, Network, NetworkError};

#[test]
fn the_count_is_exact_below_the_overflow_and_none_beyond() {
    let pgnn2 = Kind::Pgnn2.layout(4);
    // W1 (4 x d), b1 (4), W2 (4), Wp (d), b2 (1).
    let d = pgnn2.inputs;
    assert_eq!(pgnn2.checked_len(), Some(4 * d + 4 + 4 + d + 1));
    assert_eq!(pgnn2.len(), 5 * d + 9);
    assert_eq!(pgnn2.b2(), pgnn2.len() - 1);

    // 2^63 hidden neurons: hidden * d and 2 * hidden overflow; the unchecked count wrapped
    // to d + 1 (or 1) and passed a check against a short vector.
    for kind in Kind::ALL {
        let huge = kind.layout(1 << 63);
        assert_eq!(huge.checked_len(), None, "{kind:?}");
        assert_eq!(huge.len(), usize::MAX, "{kind:?}: saturated");
    }
    // Overflow in the last additions only: hidden * inputs + 2 * hidden fits, + 1 does not.
    let edge = Layout {
        inputs: 1,
        hidden: usize::MAX / 3,
        linear: false,
    };
    assert_eq!(3 * (usize::MAX / 3), usize::MAX);
    assert_eq!(edge.checked_len(), None);
    let fits = Layout {
        inputs: 1,
        hidden: usize::MAX / 3 - 1,
        linear: true,
    };
    assert_eq!(fits.checked_len(), Some(usize::MAX - 3 + 1 + 1));
}

#[test]
fn a_network_whose_count_overflows_is_refused_as_too_large() {
    let net = Network {
        kind: Kind::Pgnn1,
        activation: Activation::Tanh,
        hidden: 1 << 63,
        input_norm: MinMax {
            min: vec![-1.0; Kind::Pgnn1.feature_map().dim()],
            max: vec![1.0; Kind::Pgnn1.feature_map().dim()],
        },
        output_norm: MinMax {
            min: vec![-1.0],
            max: vec![1.0],
        },
        ts: 1e-4,
        // What the wrapped count of the unchecked arithmetic asked for.
        params: vec![0.0; 1],
    };
    assert_eq!(
        net.validate(),
        Err(NetworkError::TooLarge {
            kind: "pgnn1",
            hidden: 1 << 63
        })
    );
    assert_eq!(
        net.validate().unwrap_err().to_string(),
        "pgnn1 network with 9223372036854775808 hidden neurons: its parameter count overflows"
    );
}
