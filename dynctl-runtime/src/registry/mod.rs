//! The registry of dynamics functions: one description of every function dynctl generates.
//!
//! Each [`Function`] is one row of the table (`table.rs`): its [`Spec`] (its name, argument
//! kinds, return value, doc line, the [`Group`] whose trait it belongs to, and the [`Method`]s
//! that compute it; the types in `schema.rs`), from which the enum, the specs and
//! [`Function::ALL`] all follow. Its run-time composition, [`Function::evaluate`]
//! (`evaluate.rs`), is written once over the scalar and the storage policy. The same
//! composition is what [`GenericModel`](crate::GenericModel) evaluates on `f64` and what
//! `dynctl-codegen` traces on its symbolic scalar to generate code, so generated and generic
//! agree by construction. The tracer, the emitter, `stats`, the tests and the benchmarks
//! iterate [`Function::ALL`].
//!
//! Adding a function: write its algorithm once in [`algorithms`](crate::algorithms), add its
//! row to the table and its arm of [`Function::evaluate`], then the trait method and the
//! generic models' implementation of it (DEVELOPERS.md, "Adding a function").

mod evaluate;
mod schema;
mod table;

pub use schema::{
    Block, Dim, Dims, Group, InputKind, Inputs, Layout, Method, Returns, Spec, TraitId, Value,
};
pub use table::Function;

use crate::model::Model;
use table::SPECS;

/// Where a function is evaluated: the model and its tip frame.
#[derive(Clone, Copy, Debug)]
pub struct Context<'a> {
    /// The model.
    pub model: &'a Model,
    /// The frame the kinematic functions refer to (an index into `model.frames`): the tip for
    /// the [`RobotModel`](crate::RobotModel) ones, the frame being evaluated for the per-frame
    /// ([`Group::per_frame`]) ones.
    pub tip: usize,
    /// The parameter indices of the base parameters, ascending (the independent columns of the
    /// regressor, [`BaseParameters::independent`](crate::BaseParameters::independent)); empty
    /// when the base functions are not evaluated.
    pub base: &'a [usize],
    /// The frames (indices into `model.frames`, [`FrameId`](crate::FrameId) order) of the functions over every
    /// frame ([`Returns::covers_frames`]: [`Function::FramesDynamicsTerms`]); as many as
    /// [`Dims::frames`]. Empty when those are not evaluated.
    pub frames: &'a [usize],
}

impl<'a> Context<'a> {
    /// A context without base parameters or frames.
    pub fn new(model: &'a Model, tip: usize) -> Self {
        Context {
            model,
            tip,
            base: &[],
            frames: &[],
        }
    }
}

impl Function {
    /// Its description.
    pub fn spec(self) -> &'static Spec {
        &SPECS[self as usize]
    }

    /// The trait method's name.
    pub fn name(self) -> &'static str {
        self.spec().name
    }

    /// The function called `name`.
    pub fn from_name(name: &str) -> Option<Function> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Whether the function is a method of the floating-base traits
    /// ([`FloatingModel`](crate::FloatingModel), [`FloatingFramesModel`](crate::FloatingFramesModel)
    /// and the floating forms of the opt-in groups, [`Group::trait_id`]), so generated for a
    /// model on a free-flying base: every function but the single-tip kinematics of
    /// [`RobotModel`](crate::RobotModel) (a floating model's frames are the [`Group::Frames`]
    /// ones).
    pub fn on_floating_base(self) -> bool {
        let tip = [
            Function::ForwardKinematics,
            Function::Jacobian,
            Function::JacobianDotQdot,
            Function::DynamicsTerms,
        ];
        !tip.contains(&self)
    }

    /// Whether the function is evaluated once per frame of [`Dims::frames`], each frame
    /// generated as its own function: a function of a [`Group::per_frame`] group whose result
    /// does not already cover every frame ([`Returns::covers_frames`]).
    pub fn per_frame(self) -> bool {
        let spec = self.spec();
        spec.group.per_frame() && !spec.returns.covers_frames()
    }

    /// The output blocks, in the order of [`evaluate`](Self::evaluate)'s `out`, for a model of
    /// `dims`.
    pub fn blocks(self, dims: &Dims) -> alloc::vec::Vec<Block> {
        let spec = self.spec();
        let mut out = alloc::vec::Vec::new();
        match spec.returns {
            Returns::One(value) => push_blocks(&mut out, spec.name, value, 1, dims),
            Returns::Struct(_, fields) | Returns::Tuple(fields) => fields
                .iter()
                .for_each(|&(f, v)| push_blocks(&mut out, f, v, 1, dims)),
        }
        out
    }
}

/// Appends the blocks of `value` (named `name`), each holding `count` values, to `out`.
fn push_blocks(
    out: &mut alloc::vec::Vec<Block>,
    name: &'static str,
    value: Value,
    count: usize,
    dims: &Dims,
) {
    let block = |name, rows, cols, layout| Block {
        name,
        rows,
        cols,
        layout,
        count,
    };
    match value {
        Value::Pose => {
            out.push(block("translation", 3, 1, Layout::ColMajor));
            out.push(block("rotation", 3, 3, Layout::RowMajor));
        }
        Value::Matrix(r, c) => out.push(block(name, r.eval(dims), c.eval(dims), Layout::ColMajor)),
        Value::PerFrame(v) => push_blocks(out, name, *v, count * dims.frames, dims),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `CamelCase` as `snake_case` (`JacobianDotQdot` → `jacobian_dot_qdot`).
    fn snake_case(camel: &str) -> alloc::string::String {
        let mut s = alloc::string::String::new();
        for (i, c) in camel.chars().enumerate() {
            if c.is_uppercase() && i > 0 {
                s.push('_');
            }
            s.extend(c.to_lowercase());
        }
        s
    }

    #[test]
    fn each_variant_has_its_own_row() {
        for (row, f) in Function::ALL.into_iter().enumerate() {
            assert_eq!(f as usize, row, "{f:?}: `ALL` is in row order");
            let variant = alloc::format!("{f:?}");
            assert_eq!(
                f.name(),
                snake_case(&variant),
                "{f:?}: its spec is another row's"
            );
            assert_eq!(
                Function::from_name(f.name()),
                Some(f),
                "{f:?}: names are unique"
            );
        }
        assert_eq!(SPECS.len(), Function::ALL.len());
    }

    #[test]
    fn input_kinds_are_in_discriminant_order() {
        for (i, k) in InputKind::ALL.into_iter().enumerate() {
            assert_eq!(k as usize, i, "{k:?}");
        }
        let (q, tau) = ([1.0, 2.0], [3.0]);
        let x = Inputs::new(&[InputKind::Q, InputKind::Tau], &[&q, &tau]);
        for k in InputKind::ALL {
            let want: &[f64] = match k {
                InputKind::Q => &q,
                InputKind::Tau => &tau,
                _ => &[],
            };
            assert_eq!(&x[k], want, "{k:?}");
        }
    }

    #[test]
    fn trait_generics_are_sizes_of_the_model() {
        let mut model = crate::model::examples::planar_2r();
        let fixed = Dims::of(&model).with_frames(3).with_base(5);
        model.root = crate::Root::FreeFlyer {
            inertia: crate::spatial::Inertia::zero(),
        };
        let floating = Dims::of(&model).with_frames(3);
        let args = |g: Group, dims: &Dims| -> alloc::vec::Vec<usize> {
            g.trait_id(dims)
                .generics
                .iter()
                .map(|d| d.eval(dims))
                .collect()
        };
        assert_eq!(args(Group::Robot, &fixed), [2]);
        assert_eq!(args(Group::Regressor, &fixed), [2, 20]);
        assert_eq!(args(Group::BaseRegressor, &fixed), [2, 5]);
        assert_eq!(args(Group::Frames, &fixed), [2, 3]);
        assert_eq!(Group::Robot.trait_id(&floating).name, "FloatingModel");
        assert_eq!(args(Group::Robot, &floating), [9, 8]);
        assert_eq!(args(Group::Frames, &floating), [9, 8, 3]);
        assert_eq!(args(Group::Centroidal, &floating), [9, 8]);
        // P = 10 (N + 1): the base body's ten parameters are π's first.
        assert_eq!(args(Group::Regressor, &floating), [9, 8, 30]);
        assert_eq!(args(Group::Parameters, &floating), [9, 8, 30]);
        assert_eq!(
            args(Group::BaseRegressor, &floating.with_base(24)),
            [9, 8, 24]
        );
        assert_eq!(args(Group::Derivatives, &floating), [9, 8]);
        // Every group has its floating form.
        for g in Group::ALL {
            let floating_name = g.trait_id(&floating).name;
            assert_ne!(floating_name, g.trait_id(&fixed).name, "{g:?}");
            assert!(floating_name.starts_with("Floating"), "{g:?}");
        }
    }
}
