//! The contact steps run without allocating (a real-time path):
//! `FloatingSimulator::step_with_contacts` and `Simulator::step_with_contacts` under the
//! compliant and the rigid model, in contact, under the counting global allocator
//! (`alloc_support`).

use crate::alloc_support;
use crate::allocation_free_constraints::floating_arm;
use alloc_support::allocations;
use dynctl_runtime::model::examples;
use dynctl_runtime::nalgebra::{SVector, Vector3};
use dynctl_runtime::sim::{CompliantContact, ContactModel, ContactReport, Contacts};
use dynctl_runtime::sim::{FloatingSimulator, Plane, RigidContact};
use dynctl_runtime::{FloatingModel, GenericModel, Simulator};

#[test]
fn contact_steps_do_not_allocate() {
    assert_eq!(allocations(|| Vec::<u8>::with_capacity(8)).0, 1);
    let floating = floating_arm();
    let fixed = GenericModel::<2>::new(examples::planar_2r(), None)
        .and_then(|m| m.with_frames(["tip"]))
        .expect("the arm");
    // The plane just above the tip at rest: both arms start in contact.
    let table = Plane::new(Vector3::new(0.0, 0.0, 0.01), Vector3::z()).expect("a plane");
    let models = [
        ContactModel::Compliant(CompliantContact::for_mass(table, 5.0).expect("defaults")),
        ContactModel::Rigid(RigidContact::new(table, 0.5).expect("valid")),
    ];
    for model in models {
        let contacts = Contacts::<1, 3>::new(["tip"], &["tip"], model).expect("the tip");
        let mut reports = [ContactReport::default(); 1];
        let sim = FloatingSimulator::new(floating.clone(), 1e-3);
        let (q, v) = (floating.neutral(), SVector::<f64, 8>::repeat(0.1));
        let (n, next) = allocations(|| {
            sim.step_with_contacts(
                &contacts,
                0.0,
                (&q, &v),
                |_, _, _| SVector::zeros(),
                &mut reports,
            )
        });
        assert_eq!(
            n, 0,
            "FloatingSimulator::step_with_contacts: {n} allocations"
        );
        assert!(
            next.is_ok() && reports[0].normal_force > 0.0,
            "{model:?}: {reports:?}"
        );
        let sim = Simulator::new(fixed.clone(), 1e-3);
        let (q, qd) = (SVector::<f64, 2>::zeros(), SVector::<f64, 2>::repeat(-0.1));
        let (n, next) = allocations(|| {
            sim.step_with_contacts(&contacts, (&q, &qd), &SVector::zeros(), &mut reports)
        });
        assert_eq!(n, 0, "Simulator::step_with_contacts: {n} allocations");
        assert!(
            next.is_ok() && reports[0].normal_force > 0.0,
            "{model:?}: {reports:?}"
        );
    }
}
