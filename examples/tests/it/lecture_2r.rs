//! The `lecture_2r` example's claims hold on its runs.

use dynctl_examples::lecture::lecture;

#[test]
fn the_lecture_claims_hold() {
    let l = lecture();
    assert_eq!(l.claims.len(), 4);
    for c in &l.claims {
        eprintln!("{}", c.text);
        assert!(c.holds, "{}", c.text);
    }
}
