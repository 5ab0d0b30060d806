//! Many states per call: the machinery behind every `<function>_batch` (and, with the
//! `parallel` feature, `<function>_batch_par`) method of the model traits.
//!
//! A batch call takes slices of the scalar call's arguments, one entry per state, and writes
//! the scalar call's result of state `i` into `out[i]`. It packs [`BatchScalar::Lanes`]
//! consecutive states into the lanes of a lane scalar, runs the model's own function once per
//! pack (the same generated or generic code as the scalar call), unpacks the lanes, and
//! evaluates the states left over at the end (fewer than a pack) with the scalar call. It never
//! allocates; slices of different lengths are an [`ErrorKind::Batch`] error naming them.

use crate::nalgebra::{IsometryMatrix3, Rotation3, SMatrix, Translation3, Vector3};
#[cfg(not(target_feature = "avx512f"))]
use crate::scalar::lanes::F64x4;
#[cfg(target_feature = "avx512f")]
use crate::scalar::lanes::F64x8;
use crate::scalar::lanes::{F32x8, Lanes};
use crate::{DynamicsTerms, Error, ErrorKind, FramesDynamicsTerms, Real};

/// A scalar whose states a batch call packs into lanes: `f64` (into
/// [`F64x8`](crate::F64x8) where the target has AVX-512, [`F64x4`](crate::F64x4) elsewhere)
/// and `f32` (into [`F32x8`]).
pub trait BatchScalar: Real + Send + Sync {
    /// The lane scalar that carries [`Lanes::LANES`] states of `Self` at once.
    type Lanes: Lanes<Self> + Send + Sync;
}

impl BatchScalar for f64 {
    #[cfg(target_feature = "avx512f")]
    type Lanes = F64x8;
    #[cfg(not(target_feature = "avx512f"))]
    type Lanes = F64x4;
}

impl BatchScalar for f32 {
    type Lanes = F32x8;
}

/// A result type of a model function, read out of a lane result one state at a time.
pub trait Lanewise<S: BatchScalar>: Sized + 'static {
    /// The same result over the lane scalar.
    type Packed;
    /// The result of lane `k`.
    fn lane(packed: &Self::Packed, k: usize) -> Self;
    /// Writes the result of lane `k` into `field(&mut out[k])`, for every `k < out.len()`
    /// (at most [`Lanes::LANES`]). The matrices override it to write every lane in place
    /// ([`Lanes::scatter`]: no result moved afterwards); the others pass `field` on to their
    /// parts.
    #[inline(always)]
    fn scatter<T>(packed: &Self::Packed, out: &mut [T], field: impl Fn(&mut T) -> &mut Self) {
        for (k, o) in out.iter_mut().enumerate() {
            *field(o) = Self::lane(packed, k);
        }
    }
}

impl<S: BatchScalar, const R: usize, const C: usize> Lanewise<S> for SMatrix<S, R, C> {
    type Packed = SMatrix<S::Lanes, R, C>;
    #[inline(always)]
    fn lane(packed: &Self::Packed, k: usize) -> Self {
        packed.map(|x| x.lane(k))
    }
    #[inline(always)]
    fn scatter<T>(packed: &Self::Packed, out: &mut [T], field: impl Fn(&mut T) -> &mut Self) {
        S::Lanes::scatter(packed.as_slice(), out, |o| field(o).as_mut_slice());
    }
}

impl<S: BatchScalar> Lanewise<S> for IsometryMatrix3<S> {
    type Packed = IsometryMatrix3<S::Lanes>;
    #[inline(always)]
    fn lane(packed: &Self::Packed, k: usize) -> Self {
        IsometryMatrix3 {
            rotation: Rotation3::from_matrix_unchecked(Lanewise::lane(packed.rotation.matrix(), k)),
            translation: Translation3::from(<Vector3<S> as Lanewise<S>>::lane(
                &packed.translation.vector,
                k,
            )),
        }
    }
    #[inline(always)]
    fn scatter<T>(packed: &Self::Packed, out: &mut [T], field: impl Fn(&mut T) -> &mut Self) {
        let rotation = packed.rotation.matrix();
        // each lane of a rotation is one: its matrix is written in place, unchecked
        <SMatrix<S, 3, 3> as Lanewise<S>>::scatter(rotation, out, |o| {
            field(o).rotation.matrix_mut_unchecked()
        });
        <Vector3<S> as Lanewise<S>>::scatter(&packed.translation.vector, out, |o| {
            &mut field(o).translation.vector
        });
    }
}

impl<S: BatchScalar, A: Lanewise<S>, const F: usize> Lanewise<S> for [A; F] {
    type Packed = [A::Packed; F];
    #[inline(always)]
    fn lane(packed: &Self::Packed, k: usize) -> Self {
        core::array::from_fn(|f| A::lane(&packed[f], k))
    }
    #[inline(always)]
    fn scatter<T>(packed: &Self::Packed, out: &mut [T], field: impl Fn(&mut T) -> &mut Self) {
        for (f, p) in packed.iter().enumerate() {
            A::scatter(p, out, |o| &mut field(o)[f]);
        }
    }
}

impl<S: BatchScalar, A: Lanewise<S>, B: Lanewise<S>> Lanewise<S> for (A, B) {
    type Packed = (A::Packed, B::Packed);
    #[inline(always)]
    fn lane(packed: &Self::Packed, k: usize) -> Self {
        (A::lane(&packed.0, k), B::lane(&packed.1, k))
    }
    #[inline(always)]
    fn scatter<T>(packed: &Self::Packed, out: &mut [T], field: impl Fn(&mut T) -> &mut Self) {
        A::scatter(&packed.0, out, |o| &mut field(o).0);
        B::scatter(&packed.1, out, |o| &mut field(o).1);
    }
}

impl<S: BatchScalar, A: Lanewise<S>, B: Lanewise<S>, C: Lanewise<S>> Lanewise<S> for (A, B, C) {
    type Packed = (A::Packed, B::Packed, C::Packed);
    #[inline(always)]
    fn lane(packed: &Self::Packed, k: usize) -> Self {
        (
            A::lane(&packed.0, k),
            B::lane(&packed.1, k),
            C::lane(&packed.2, k),
        )
    }
    #[inline(always)]
    fn scatter<T>(packed: &Self::Packed, out: &mut [T], field: impl Fn(&mut T) -> &mut Self) {
        A::scatter(&packed.0, out, |o| &mut field(o).0);
        B::scatter(&packed.1, out, |o| &mut field(o).1);
        C::scatter(&packed.2, out, |o| &mut field(o).2);
    }
}

impl<S: BatchScalar, const N: usize> Lanewise<S> for DynamicsTerms<S, N> {
    type Packed = DynamicsTerms<S::Lanes, N>;
    #[inline(always)]
    fn lane(p: &Self::Packed, k: usize) -> Self {
        DynamicsTerms {
            tip_pose: Lanewise::lane(&p.tip_pose, k),
            jacobian: Lanewise::lane(&p.jacobian, k),
            jacobian_dot_qdot: Lanewise::lane(&p.jacobian_dot_qdot, k),
            mass_matrix: Lanewise::lane(&p.mass_matrix, k),
            nonlinear_effects: Lanewise::lane(&p.nonlinear_effects, k),
        }
    }
    #[inline(always)]
    fn scatter<T>(p: &Self::Packed, out: &mut [T], field: impl Fn(&mut T) -> &mut Self) {
        Lanewise::scatter(&p.tip_pose, out, |o| &mut field(o).tip_pose);
        Lanewise::scatter(&p.jacobian, out, |o| &mut field(o).jacobian);
        Lanewise::scatter(&p.jacobian_dot_qdot, out, |o| {
            &mut field(o).jacobian_dot_qdot
        });
        Lanewise::scatter(&p.mass_matrix, out, |o| &mut field(o).mass_matrix);
        Lanewise::scatter(&p.nonlinear_effects, out, |o| {
            &mut field(o).nonlinear_effects
        });
    }
}

impl<S: BatchScalar, const N: usize, const F: usize> Lanewise<S> for FramesDynamicsTerms<S, N, F> {
    type Packed = FramesDynamicsTerms<S::Lanes, N, F>;
    #[inline(always)]
    fn lane(p: &Self::Packed, k: usize) -> Self {
        FramesDynamicsTerms {
            poses: Lanewise::lane(&p.poses, k),
            jacobians: Lanewise::lane(&p.jacobians, k),
            jacobian_dot_qdots: Lanewise::lane(&p.jacobian_dot_qdots, k),
            mass_matrix: Lanewise::lane(&p.mass_matrix, k),
            nonlinear_effects: Lanewise::lane(&p.nonlinear_effects, k),
        }
    }
    #[inline(always)]
    fn scatter<T>(p: &Self::Packed, out: &mut [T], field: impl Fn(&mut T) -> &mut Self) {
        Lanewise::scatter(&p.poses, out, |o| &mut field(o).poses);
        Lanewise::scatter(&p.jacobians, out, |o| &mut field(o).jacobians);
        Lanewise::scatter(&p.jacobian_dot_qdots, out, |o| {
            &mut field(o).jacobian_dot_qdots
        });
        Lanewise::scatter(&p.mass_matrix, out, |o| &mut field(o).mass_matrix);
        Lanewise::scatter(&p.nonlinear_effects, out, |o| {
            &mut field(o).nonlinear_effects
        });
    }
}

/// The first [`Lanes::LANES`] states of `states` packed into one lane matrix: lane `k` of
/// every entry is `states[k]`'s.
///
/// # Panics
///
/// If `states` holds fewer than `LANES` states (the batch loop never passes fewer).
#[inline(always)]
pub fn gather<S: BatchScalar, const R: usize, const C: usize>(
    states: &[SMatrix<S, R, C>],
) -> SMatrix<S::Lanes, R, C> {
    let states = &states[..S::Lanes::LANES];
    SMatrix::from_fn(|i, j| S::Lanes::from_fn(|k| states[k][(i, j)]))
}

/// Checks that every input slice is as long as `out`; the error names each that is not.
pub fn check_lengths(inputs: &[(&str, usize)], out: usize) -> Result<(), Error> {
    if inputs.iter().all(|&(_, n)| n == out) {
        return Ok(());
    }
    let mut message = alloc::format!("batch slices of different lengths: out has {out} states");
    for &(name, n) in inputs.iter().filter(|&&(_, n)| n != out) {
        message.push_str(&alloc::format!(", {name} has {n}"));
    }
    Err(Error::new(ErrorKind::Batch, message))
}

/// Writes the results of states `first..first + out.len()` into `out`: `lanes(i)` evaluates
/// the pack of states `i..i + LANES`, `one(i)` state `i` alone (the tail).
#[inline(always)]
pub fn fill<S: BatchScalar, O: Lanewise<S>>(
    first: usize,
    out: &mut [O],
    lanes: &impl Fn(usize) -> O::Packed,
    one: &impl Fn(usize) -> O,
) {
    let width = S::Lanes::LANES;
    let full = out.len() / width * width;
    let (packs, tail) = out.split_at_mut(full);
    for (c, pack) in packs.chunks_exact_mut(width).enumerate() {
        O::scatter(&lanes(first + c * width), pack, |o| o);
    }
    for (k, o) in tail.iter_mut().enumerate() {
        *o = one(first + full + k);
    }
}

/// A batch call: checks the lengths, then [`fill`]s `out`.
#[inline(always)]
pub fn run<S: BatchScalar, O: Lanewise<S>>(
    inputs: &[(&str, usize)],
    out: &mut [O],
    lanes: impl Fn(usize) -> O::Packed,
    one: impl Fn(usize) -> O,
) -> Result<(), Error> {
    check_lengths(inputs, out.len())?;
    fill(0, out, &lanes, &one);
    Ok(())
}

/// Packs of states per task at the least: below it a task's scheduling costs more than the
/// work it carries.
#[cfg(feature = "parallel")]
const MIN_PACKS_PER_TASK: usize = 8;
/// Tasks per thread: a few, so that a thread that finishes early takes another.
#[cfg(feature = "parallel")]
const TASKS_PER_THREAD: usize = 4;
/// Lane work (ns, measured on the first pack) below which a threaded batch runs on the calling
/// thread alone. Waking rayon's sleeping workers and joining them costs some 10–30 µs on the
/// 2-core VM of docs/benchmarks.md: at 256 states per call the threads lost to lanes alone up
/// to ≈ 30 µs of lane work (UR5 ∂τ 19 µs 0.90×, Panda M⁻¹ 28 µs 0.90×) and gained from ≈ 40 µs
/// (UR5 ∂q̈ 1.19×, xArm7 Y_b 44 µs 1.27×, Panda ∂τ 115 µs 1.36×). With less than this
/// the threads cannot pay for themselves.
#[cfg(feature = "parallel")]
pub const MIN_PARALLEL_WORK_NS: u128 = 50_000;

/// [`run`] over rayon's threads: the first pack on the calling thread, timed; if the whole
/// batch at that pace is less than [`MIN_PARALLEL_WORK_NS`] of work, or rayon has one thread,
/// the rest on the calling thread too (so a small batch is never slower than [`run`] by more
/// than one clock read), else the rest in chunks of whole packs, each filled by one task.
/// Which thread computes a state changes no result: each state's is its own call's.
#[cfg(feature = "parallel")]
pub fn run_par<S: BatchScalar, O: Lanewise<S> + Send>(
    inputs: &[(&str, usize)],
    out: &mut [O],
    lanes: impl Fn(usize) -> O::Packed + Sync,
    one: impl Fn(usize) -> O + Sync,
) -> Result<(), Error> {
    check_lengths(inputs, out.len())?;
    fill_par(MIN_PARALLEL_WORK_NS, out, &lanes, &one);
    Ok(())
}

/// [`run_par`]'s filling of `out`, threaded when the batch holds at least `min_work_ns` of lane
/// work.
#[cfg(feature = "parallel")]
fn fill_par<S: BatchScalar, O: Lanewise<S> + Send>(
    min_work_ns: u128,
    out: &mut [O],
    lanes: &(impl Fn(usize) -> O::Packed + Sync),
    one: &(impl Fn(usize) -> O + Sync),
) {
    use rayon::prelude::*;
    let width = S::Lanes::LANES;
    let threads = rayon::current_num_threads();
    if threads < 2 || out.len() < 2 * width {
        return fill(0, out, lanes, one);
    }
    let start = std::time::Instant::now();
    let (first, rest) = out.split_at_mut(width);
    fill(0, first, lanes, one);
    let packs = rest.len().div_ceil(width);
    if start.elapsed().as_nanos() * (packs as u128 + 1) < min_work_ns {
        return fill(width, rest, lanes, one);
    }
    let chunk = packs
        .div_ceil(threads * TASKS_PER_THREAD)
        .max(MIN_PACKS_PER_TASK)
        * width;
    rest.par_chunks_mut(chunk)
        .enumerate()
        .for_each(|(c, o)| fill(width + c * chunk, o, lanes, one));
}

#[cfg(all(test, feature = "parallel"))]
mod tests {
    use super::*;
    use crate::nalgebra::SVector;
    use crate::Lanes;

    /// Both ways of a threaded batch write every state's result, the pack and the tail ones:
    /// below the work threshold on the calling thread alone, above it on more than one thread.
    #[test]
    fn threaded_fill_is_every_state_either_way() {
        type L = <f64 as BatchScalar>::Lanes;
        let value = |i: usize| SVector::<f64, 3>::from_fn(|r, _| (10 * i + r) as f64);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        for (min_work_ns, threaded) in [(u128::MAX, false), (0, true)] {
            for len in [0, 1, L::LANES, 2 * L::LANES + 1, 999] {
                let seen = std::sync::Mutex::new(std::collections::HashSet::new());
                let lanes = |i: usize| {
                    seen.lock().unwrap().insert(std::thread::current().id());
                    // long enough that the idle thread steals a share
                    std::thread::sleep(std::time::Duration::from_micros(20));
                    SVector::<L, 3>::from_fn(|r, _| L::from_fn(|k| value(i + k)[r]))
                };
                let mut out = vec![SVector::repeat(-1.0); len];
                pool.install(|| fill_par(min_work_ns, &mut out, &lanes, &value));
                for (i, o) in out.iter().enumerate() {
                    assert_eq!(*o, value(i), "len {len}, state {i}");
                }
                let threads = seen.lock().unwrap().len();
                if len == 999 {
                    assert_eq!(threads > 1, threaded, "threads used: {threads}");
                }
            }
        }
    }
}
