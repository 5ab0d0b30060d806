//! Robust (sliding-mode) computed torque: under a stated parameter and friction mismatch the
//! error stays within the boundary layer's guaranteed bound, and a wider layer chatters less.

use crate::control_support;

use control_support::{planar_2r, plant_friction};
use dynctl_runtime::control::{SlidingMode, SlidingModeGains};
use dynctl_runtime::nalgebra::{SVector, Vector2};
use dynctl_runtime::sim::{ControlMode, Simulator};
use dynctl_runtime::spatial::Inertia;
use dynctl_runtime::{GenericModel, JointReference, Model, Record, RobotModel};

/// The stated mismatch: the controller's inertial parameters are this fraction of the
/// plant's, and it knows nothing of the plant's friction ([`plant_friction`]).
const PARAMETER_FACTOR: f64 = 0.8;
/// The model-error bound ρ is the largest error along the desired motion times this margin
/// (the actual motion's `q̇_r`, `q̈_r` differ from the desired by `Λe`; the test checks
/// that the margin covered them).
const RHO_MARGIN: f64 = 1.3;
/// Chattering runs at the same level compare equal to this factor.
const PLATEAU: f64 = 1.01;

fn scaled(model: &Model, factor: f64) -> Model {
    let mut m = model.clone();
    for j in &mut m.joints {
        let p = j.inertia.to_parameters().map(|x| x * factor);
        j.inertia = Inertia::from_parameters(&p);
    }
    m
}

fn sines(t: f64) -> JointReference<2> {
    let (w1, w2) = (1.3, 2.1);
    JointReference {
        pos: Vector2::new(0.4 * (w1 * t).sin(), 0.3 + 0.5 * (w2 * t).sin()),
        vel: Vector2::new(0.4 * w1 * (w1 * t).cos(), 0.5 * w2 * (w2 * t).cos()),
        acc: Vector2::new(
            -0.4 * w1 * w1 * (w1 * t).sin(),
            -0.5 * w2 * w2 * (w2 * t).sin(),
        ),
    }
}

struct Setup {
    plant: GenericModel<2>,
    model: GenericModel<2>,
}

fn setup() -> Setup {
    let plant = GenericModel::new(planar_2r(), Some("tip")).unwrap();
    let model = GenericModel::new(scaled(&planar_2r(), PARAMETER_FACTOR), Some("tip")).unwrap();
    Setup { plant, model }
}

/// `Δ = (M q̈_r + C q̇_r + g + τ_f)(plant) − (M̂ q̈_r + Ĉ q̇_r + ĝ)(model)`.
fn model_error(
    s: &Setup,
    q: &SVector<f64, 2>,
    qd: &SVector<f64, 2>,
    qd_r: &SVector<f64, 2>,
    qdd_r: &SVector<f64, 2>,
) -> SVector<f64, 2> {
    let side = |m: &GenericModel<2>| {
        m.mass_matrix(q) * qdd_r + m.coriolis_matrix(q, qd) * qd_r + m.gravity(q)
    };
    side(&s.plant) + plant_friction().effort(qd) - side(&s.model)
}

/// The inertia eigenvalue range of the planar 2R over every configuration (M depends on q₂
/// only; a 0.1° grid, widened by 1 %).
fn inertia_range(plant: &GenericModel<2>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for k in 0..3600 {
        let q2 = -std::f64::consts::PI + k as f64 * std::f64::consts::PI / 1800.0;
        let e = plant
            .mass_matrix(&Vector2::new(0.0, q2))
            .symmetric_eigenvalues();
        lo = lo.min(e.min());
        hi = hi.max(e.max());
    }
    (0.99 * lo, 1.01 * hi)
}

/// ρ from the desired motion (`q = q_d`, `q̇_r = q̇_d`): the largest `|Δᵢ|` over a period,
/// times the margin.
fn rho(s: &Setup, duration: f64) -> SVector<f64, 2> {
    let mut rho = SVector::<f64, 2>::zeros();
    for k in 0..=(duration * 1000.0) as usize {
        let r = sines(k as f64 * 1e-3);
        rho = rho.sup(&model_error(s, &r.pos, &r.vel, &r.vel, &r.acc).abs());
    }
    rho * RHO_MARGIN
}

fn gains(rho: &SVector<f64, 2>, layer: f64) -> SlidingModeGains<2> {
    SlidingModeGains::new(
        Vector2::new(5.0, 5.0),
        Vector2::new(10.0, 3.0),
        *rho,
        SVector::repeat(layer),
    )
    .unwrap()
}

fn run(
    s: &Setup,
    law: &mut SlidingMode<GenericModel<2>, 2>,
    mode: ControlMode,
    t: f64,
) -> Record<2> {
    let f = plant_friction();
    let r0 = sines(0.0);
    Simulator::new(s.plant.clone(), 1e-3)
        .with_friction(f.actuators, f.coulomb)
        .unwrap()
        .with_control(mode)
        .run(law, sines, &r0.pos, &r0.vel, t)
        .unwrap()
}

#[test]
fn error_stays_within_the_boundary_layer_bound() {
    let s = setup();
    let duration = 10.0;
    let rho = rho(&s, duration);
    let inertia = inertia_range(&s.plant);
    for layer in [0.02, 0.2] {
        let mut law = SlidingMode::new(s.model.clone(), gains(&rho, layer));
        let bound = law.bound(&rho, inertia).unwrap();
        let rec = run(&s, &mut law, ControlMode::Continuous, duration);
        // The premise: |Δᵢ| ≤ ρᵢ along the actual motion.
        let mut worst = SVector::<f64, 2>::zeros();
        let mut worst_e = SVector::<f64, 2>::zeros();
        let mut worst_s = 0.0f64;
        let mut worst_si = 0.0f64;
        for k in 0..rec.len() {
            let (q, qd, r) = (rec.q[k], rec.qd[k], sines(rec.t[k]));
            let l = law.gains.lambda;
            let qd_r = r.vel + l.component_mul(&(r.pos - q));
            let qdd_r = r.acc + l.component_mul(&(r.vel - qd));
            let delta = model_error(&s, &q, &qd, &qd_r, &qdd_r);
            worst = worst.sup(&delta.component_div(&rho).abs());
            worst_e = worst_e.sup(&(r.pos - q).abs());
            let sv = law.sliding_variable(&q, &qd, &r);
            worst_s = worst_s.max(sv.norm());
            worst_si = worst_si.max(sv.amax());
        }
        eprintln!(
            "φ = {layer}: ρ = {rho:?}, max |Δ|/ρ {worst:?}; ‖s‖ ≤ {worst_s:.3e} (bound {:.3e}), \
             |e| ≤ {worst_e:?} (bound {:?})",
            bound.sliding, bound.error
        );
        assert!(
            worst.max() <= 1.0,
            "the mismatch exceeded the stated ρ: {worst:?}"
        );
        assert!(
            worst_s <= bound.sliding,
            "‖s‖ {worst_s} beyond {}",
            bound.sliding
        );
        // The README: the runs reach 3–7 % of the (conservative) bound.
        let share = worst_s / bound.sliding;
        assert!((0.025..0.08).contains(&share), "‖s‖ reaches {share} of s̄");
        for i in 0..2 {
            assert!(
                worst_e[i] <= bound.error[i],
                "joint {i}: {worst_e:?} vs {:?}",
                bound.error
            );
        }
        // Slotine's per-joint layer bound |sᵢ| ≤ φᵢ is proved for decoupled joints only (the
        // coupled arm has the ball above); it holds here as well, and the same law without
        // the switching term leaves the layer far behind: the switching term keeps s in it.
        eprintln!("  max |sᵢ| {worst_si:.3e} vs the layer φ = {layer}");
        assert!(
            worst_si <= layer,
            "max |sᵢ| {worst_si} outside the layer {layer}"
        );
        // K = 0 is refused by the constructor (it is no sliding-mode law): set the field.
        let no_switching = SlidingModeGains {
            switching: SVector::zeros(),
            ..gains(&rho, layer)
        };
        let mut plain = SlidingMode::new(s.model.clone(), no_switching);
        let rec = run(&s, &mut plain, ControlMode::Continuous, duration);
        let plain_s = (0..rec.len())
            .map(|k| {
                let r = sines(rec.t[k]);
                plain.sliding_variable(&rec.q[k], &rec.qd[k], &r).amax()
            })
            .fold(0.0, f64::max);
        eprintln!("  without the switching term max |sᵢ| reaches {plain_s:.3e}");
        assert!(plain_s > 2.0 * layer, "K = 0 stayed within the layer too");
    }
}

#[test]
fn a_wider_layer_chatters_less() {
    let s = setup();
    let duration = 5.0;
    let rho = rho(&s, duration) * 2.0;
    let sampled = ControlMode::ZeroOrderHold { period: 1e-3 };
    let runs: Vec<(f64, f64, f64)> = [0.0, 0.003, 0.01, 0.02, 0.03, 0.05, 0.1, 0.3]
        .iter()
        .map(|&layer| {
            let mut law = SlidingMode::new(s.model.clone(), gains(&rho, layer));
            let rec = run(&s, &mut law, sampled, duration);
            (
                layer,
                rec.torque_variation(1.0),
                rec.max_error_after(1.0, 0..2),
            )
        })
        .collect();
    for (layer, tv, e) in &runs {
        eprintln!("φ = {layer}: torque variation {tv:.1} N·m/s, max error {e:.2e} rad");
    }
    // Wider never chatters more (to 1 %: thin layers all chatter at the full ±K, and wide
    // ones all leave only the trajectory's own variation).
    for w in runs.windows(2) {
        let (a, b) = (w[0], w[1]);
        assert!(
            b.1 <= PLATEAU * a.1,
            "φ {} → {}: chattering {} → {}",
            a.0,
            b.0,
            a.1,
            b.1
        );
    }
    // sign(s) sampled at 1 ms switches between ±K every few samples; a layer wide enough for
    // the sampled loop's gain K/φ does not switch at all.
    let (first, last) = (runs[0], runs[runs.len() - 1]);
    assert!(
        first.1 > 100.0 * last.1,
        "sign {} vs widest {}",
        first.1,
        last.1
    );
    // The README's figures: 23 000 N·m/s with sign(s), 4 N·m/s with a wide layer.
    assert!(first.1 > 2.0e4 && last.1 < 5.0, "{} → {}", first.1, last.1);
    // The price: in the smooth regime the error grows with the layer (∝ φ).
    let smooth: Vec<_> = runs.iter().filter(|r| r.1 < 10.0 * last.1).collect();
    assert!(smooth.len() >= 3);
    for w in smooth.windows(2) {
        let (a, b) = (w[0], w[1]);
        assert!(
            b.2 > a.2,
            "error {} → {} from φ {} to {}",
            a.2,
            b.2,
            a.0,
            b.0
        );
    }
}

#[test]
fn bound_rejects_a_switching_gain_below_the_model_error() {
    let s = setup();
    let rho = Vector2::new(1.0, 1.0);
    let law = SlidingMode::new(s.model.clone(), gains(&(rho * 0.5), 0.1));
    assert!(law.bound(&rho, (0.1, 1.0)).is_err());
    assert!(law.bound(&(rho * 0.5), (0.0, 1.0)).is_err());
    assert!(SlidingModeGains::<2>::uniform(f64::NAN, 1.0, 1.0, 1.0).is_err());
    // Zeros where the theory needs positive gains: Λ (the surface), K (the robust term).
    let e = SlidingModeGains::<2>::uniform(0.0, 1.0, 1.0, 1.0).unwrap_err();
    assert!(e.to_string().contains("Λ of axis 0"), "{e}");
    let e = SlidingModeGains::<2>::uniform(1.0, 1.0, 0.0, 1.0).unwrap_err();
    assert!(e.to_string().contains("switching gain K of axis 0"), "{e}");
    // K_D = 0 (Slotine's original law) and φ = 0 (sign) are laws; the bound needs K_D > 0.
    let classic = SlidingModeGains::<2>::uniform(1.0, 0.0, 1.0, 0.0).unwrap();
    let law = SlidingMode::new(s.model.clone(), classic);
    assert!(law.bound(&Vector2::new(0.5, 0.5), (0.1, 1.0)).is_err());
}

/// The largest `‖s‖` and `max |sᵢ|` of a run.
fn worst_sliding(law: &SlidingMode<GenericModel<2>, 2>, rec: &Record<2>) -> (f64, f64) {
    (0..rec.len())
        .map(|k| law.sliding_variable(&rec.q[k], &rec.qd[k], &sines(rec.t[k])))
        .fold((0.0, 0.0), |(n, a), s| (s.norm().max(n), s.amax().max(a)))
}

/// The bound is proved for the law evaluated in continuous time, started inside (here on the
/// reference, `s₀ = 0`). Sampled at 1 kHz with a zero-order hold, as a real loop runs it,
/// what holds on this arm: the sign law (`φ = 0`, continuous bound `s ≡ 0`) chatters at
/// `‖s‖` of a few 1e-2 — the per-sample kick `M⁻¹ K h`; a thin layer (`φ = 2e-3`) is left
/// (`|sᵢ| > φ`), though `‖s‖` stays within `s̄`; layers whose sampled gain `K h / φ` is small
/// (`φ ≥ 0.02`: `K h/φ ≤ 0.33`) keep every `|sᵢ| ≤ φ` and match the continuous run.
#[test]
fn sampled_law_holds_the_bound_only_with_a_wide_enough_layer() {
    let s = setup();
    let duration = 10.0;
    let rho = rho(&s, duration);
    let inertia = inertia_range(&s.plant);
    let sampled = ControlMode::ZeroOrderHold { period: 1e-3 };
    for layer in [0.0, 0.002, 0.02, 0.2] {
        let mut law = SlidingMode::new(s.model.clone(), gains(&rho, layer));
        let bound = law.bound(&rho, inertia).unwrap();
        let rec = run(&s, &mut law, sampled, duration);
        let (norm, per_joint) = worst_sliding(&law, &rec);
        let rec = run(&s, &mut law, ControlMode::Continuous, duration);
        let (norm_c, _) = worst_sliding(&law, &rec);
        eprintln!(
            "φ = {layer}: sampled ‖s‖ ≤ {norm:.3e}, max |sᵢ| {per_joint:.3e}; continuous \
             ‖s‖ ≤ {norm_c:.3e}; bound s̄ = {:.3e}",
            bound.sliding
        );
        if layer == 0.0 {
            assert!(bound.sliding == 0.0 && norm > 1e-2, "sign law: ‖s‖ {norm}");
            continue;
        }
        assert!(
            norm <= bound.sliding,
            "‖s‖ {norm} beyond s̄ {}",
            bound.sliding
        );
        if layer < 0.01 {
            assert!(per_joint > 2.0 * layer, "a thin layer held: {per_joint}");
        } else {
            assert!(per_joint <= layer, "max |sᵢ| {per_joint} outside φ {layer}");
            assert!((norm - norm_c).abs() <= 0.01 * norm_c, "{norm} vs {norm_c}");
        }
    }
}
