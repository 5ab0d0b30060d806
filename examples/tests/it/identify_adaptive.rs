//! The cores of the `identify` and `adaptive` examples.

use dynctl_examples::{adaptive, identification};

#[test]
fn identify_recovers_the_ur5_and_predicts_the_validation_run() {
    let r = identification::run();
    eprintln!(
        "validation error {:.2} % (consistent {:.2} %), conditions {:?}",
        r.validation_error, r.consistent_error, r.condition
    );
    // The optimiser improved the excitation; the prediction on a trajectory the fit never
    // saw is at the noise level.
    assert!(r.condition.1 < r.condition.0);
    assert!(r.validation_error < 5.0, "{}", r.validation_error);
    assert!(r.consistent_error < 1.5 * r.validation_error + 0.5);
    // Well-determined base parameters (σ below 1 % of the value) within 4 σ of the truth.
    for b in 0..r.names.len() {
        if r.std[b] < 0.01 * r.truth[b].abs() {
            let z = (r.estimate[b] - r.truth[b]) / r.std[b];
            assert!(
                z.abs() < 4.0,
                "{}: {} vs {} (σ {})",
                r.names[b],
                r.estimate[b],
                r.truth[b],
                r.std[b]
            );
        }
    }
    // Friction within 4 σ, and the large joints' within 10 %.
    for (i, (t, e, s)) in r.friction.iter().enumerate() {
        for k in 0..3 {
            assert!(
                (e[k] - t[k]).abs() < 4.0 * s[k],
                "joint {i}: {t:?} vs {e:?} (σ {s:?})"
            );
            if i < 3 && k < 2 {
                assert!(
                    (e[k] - t[k]).abs() < 0.1 * t[k],
                    "joint {i}: {t:?} vs {e:?}"
                );
            }
        }
    }
}

#[test]
fn adaptive_ends_far_below_computed_torque() {
    let r = adaptive::run();
    let (ct, ad) = (
        adaptive::final_rms(&r.computed_torque),
        adaptive::final_rms(&r.adaptive),
    );
    eprintln!(
        "final RMS: computed torque {ct:.3e}, adaptive {ad:.3e}; estimate {:?}",
        r.estimate_error
    );
    assert!(ad < 0.1 * ct, "computed torque {ct}, adaptive {ad}");
}
