//! Scalars the algorithms run on: the [`Real`] bound, the forward-mode [`Dual`] number and the
//! vectorised sine/cosine kernel.

pub(crate) mod dual;
pub(crate) mod real;
pub(crate) mod trig;

pub use dual::Dual;
pub use real::{Float, Real};
