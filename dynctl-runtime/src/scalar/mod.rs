//! Scalars the algorithms run on: the [`Real`] bound, the forward-mode [`Dual`] number, the
//! vectorised sine/cosine kernel, the lane scalars ([`F64x4`], [`F64x8`], [`F32x8`]) and the
//! batch machinery behind the `_batch` methods.

pub mod batch;
pub(crate) mod dual;
pub(crate) mod lanes;
pub(crate) mod real;
pub(crate) mod trig;

pub use batch::BatchScalar;
pub use dual::Dual;
pub use lanes::{F32x8, F64x4, F64x8, Lanes};
pub use real::{Float, Real};
