//! The generic models' fused terms over all frames run without allocating (a real-time path):
//! `frames_dynamics_terms` of `GenericFramesModel` and `GenericFloatingFramesModel` under a
//! counting global allocator. One test in this binary, so no other test allocates meanwhile.

use dynctl_runtime::model::{body_inertia, rpy_matrix, Root};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::{FloatingFramesModel, FramesModel, GenericFloatingModel, GenericModel};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, counting allocations.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to `System`, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// How many allocations `f` makes.
fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let r = f();
    (ALLOCATIONS.load(Ordering::Relaxed) - before, r)
}

#[test]
fn fused_frames_terms_do_not_allocate() {
    // The counter sees an allocation.
    assert_eq!(allocations(|| Vec::<u8>::with_capacity(8)).0, 1);
    let model = dynctl_runtime::model::examples::planar_2r();
    let arm = GenericModel::<2>::new(model.clone(), None)
        .and_then(|g| g.with_frames(["j2_link", "tip"]))
        .unwrap();
    let q = SVector::<f64, 2>::from([0.3, -0.7]);
    let qd = SVector::<f64, 2>::from([1.1, 0.4]);
    let (n, terms) = allocations(|| arm.frames_dynamics_terms(&q, &qd));
    assert_eq!(n, 0, "fixed base: {n} allocations");
    // The call did compute something: the elbow is 1 m from the base.
    assert!((terms.poses[0].translation.vector.norm() - 1.0).abs() < 1e-12);

    let mut floating = model;
    let inertia = body_inertia(
        2.0,
        [0.0; 3],
        rpy_matrix([0.0; 3]),
        [0.1, 0.1, 0.1, 0.0, 0.0, 0.0],
    );
    floating.root = Root::FreeFlyer { inertia };
    let robot = GenericFloatingModel::<9, 8>::new(floating)
        .and_then(|g| g.with_frames(["j2_link", "tip"]))
        .unwrap();
    let mut q = SVector::<f64, 9>::zeros();
    q[6] = 1.0;
    q[7] = 0.3;
    let v = SVector::<f64, 8>::from_fn(|k, _| 0.1 * k as f64 - 0.3);
    let (n, terms) = allocations(|| robot.frames_dynamics_terms(&q, &v));
    assert_eq!(n, 0, "floating base: {n} allocations");
    assert!(terms.mass_matrix[(0, 0)] > 0.0);
}
