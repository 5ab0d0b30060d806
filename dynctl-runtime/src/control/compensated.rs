//! The shape the friction-compensating joint laws share ([`PdFeedforward`](super::PdFeedforward),
//! [`PdGravity`](super::PdGravity), [`ComputedTorque`](super::ComputedTorque),
//! [`SlidingMode`](super::SlidingMode)): the public fields `model` (the controller's model),
//! `gains` and `friction` (the friction model compensated, none by default), the constructor
//! `new(model, gains)` and the builder `with_friction_compensation`. Each law's file keeps its
//! struct (the fields' meaning for that law) and its `Controller` impl (the law itself, which
//! adds [`JointFriction::effort_of`](crate::model::friction::JointFriction) at the velocity it
//! chooses); this macro writes the constructor and the builder once.

/// Implements `new` and `with_friction_compensation` for `$law<R, N>`, a struct with exactly
/// the fields `model: R`, `gains: $gains<N>` and `friction: Option<JointFriction<N>>`. The
/// doc comments given are the builder's (the law's own words on where the friction is
/// evaluated and what it cancels).
macro_rules! friction_compensated_law {
    ($law:ident, $gains:ident, $(#[$builder_doc:meta])*) => {
        impl<R, const N: usize> $law<R, N> {
            /// The law on `model` with `gains`.
            pub fn new(model: R, gains: $gains<N>) -> Self {
                $law {
                    model,
                    gains,
                    friction: None,
                }
            }

            $(#[$builder_doc])*
            pub fn with_friction_compensation(
                mut self,
                friction: $crate::model::friction::JointFriction<N>,
            ) -> Self {
                self.friction = Some(friction);
                self
            }
        }
    };
}

pub(crate) use friction_compensated_law;
