//! [`batched!`]: declares a model function of a trait once and derives from it the function's
//! batch forms, so that every function has them and none is written by hand.

/// Declares, inside a trait, each listed function `name` (generic over the scalar
/// `T: Real`, its state arguments by reference) and its provided batch forms:
///
/// - `name_batch::<T: BatchScalar>(…slices…, out)`: the same function of many states, packed
///   into lanes ([`batch::run`](crate::batch::run));
/// - `name_batch_par` (feature `parallel`): the same over rayon's threads, each thread packing
///   lanes ([`batch::run_par`](crate::batch::run_par)).
///
/// A row is `fn name, name_batch, name_batch_par(&self, consts; states) -> Return;` (or a default
/// body instead of `;`): `consts` (such as a `FrameId`) are the same for every state and
/// passed by value, `states` are `SVector`s of `T`, sliced in the batch forms; the `consts;`
/// part may be left out. (`&self` is written out so that a default body may use `self`.)
macro_rules! batched {
    () => {};
    ($(#[$doc:meta])* fn $name:ident, $batch:ident, $par:ident
        (&$self:ident, $($c:ident: $cty:ty),+; $($a:ident: $aty:ty),+ $(,)?) -> $ret:ty; $($rest:tt)*) => {
        batched!(@one [$(#[$doc])*] $self $name $batch $par [$($c: $cty),+] [$($a: $aty),+] $ret [;]);
        batched!($($rest)*);
    };
    ($(#[$doc:meta])* fn $name:ident, $batch:ident, $par:ident
        (&$self:ident, $($c:ident: $cty:ty),+; $($a:ident: $aty:ty),+ $(,)?) -> $ret:ty $body:block $($rest:tt)*) => {
        batched!(@one [$(#[$doc])*] $self $name $batch $par [$($c: $cty),+] [$($a: $aty),+] $ret [$body]);
        batched!($($rest)*);
    };
    ($(#[$doc:meta])* fn $name:ident, $batch:ident, $par:ident
        (&$self:ident, $($a:ident: $aty:ty),+ $(,)?) -> $ret:ty; $($rest:tt)*) => {
        batched!(@one [$(#[$doc])*] $self $name $batch $par [] [$($a: $aty),+] $ret [;]);
        batched!($($rest)*);
    };
    ($(#[$doc:meta])* fn $name:ident, $batch:ident, $par:ident
        (&$self:ident, $($a:ident: $aty:ty),+ $(,)?) -> $ret:ty $body:block $($rest:tt)*) => {
        batched!(@one [$(#[$doc])*] $self $name $batch $par [] [$($a: $aty),+] $ret [$body]);
        batched!($($rest)*);
    };
    (@one [$($doc:tt)*] $self:ident $name:ident $batch:ident $par:ident [$($c:ident: $cty:ty),*]
        [$($a:ident: $aty:ty),+] $ret:ty [$($body:tt)*]) => {
        $($doc)*
        fn $name<T: $crate::Real>(&$self, $($c: $cty,)* $($a: &$aty),+) -> $ret $($body)*

        #[doc = concat!(
            "[`", stringify!($name), "`](Self::", stringify!($name), ") of many states: ",
            "state `i` is entry `i` of each of the slices `", stringify!($($a),+), "`, ",
            "and its result goes into `out[i]`.\n\n",
            "Packs [`BatchScalar::Lanes`](crate::BatchScalar::Lanes) consecutive states into ",
            "the lanes of a lane scalar and runs the same code once per pack, the states left ",
            "over at the end one by one; without allocating. Results equal the one-state ",
            "calls' (for `f64`, bit for bit).\n\n",
            "# Errors\n\n",
            "[`ErrorKind::Batch`](crate::ErrorKind::Batch) when the slices and `out` hold ",
            "different numbers of states (nothing is written)."
        )]
        fn $batch<T: $crate::BatchScalar>(
            &$self,
            $($c: $cty,)*
            $($a: &[$aty],)+
            out: &mut [$ret],
        ) -> Result<(), $crate::Error> {
            $crate::batch::run::<T, $ret>(
                &[$((stringify!($a), $a.len())),+],
                out,
                |i| $self.$name::<T::Lanes>($($c,)* $(&$crate::batch::gather(&$a[i..])),+),
                |i| $self.$name::<T>($($c,)* $(&$a[i]),+),
            )
        }

        #[cfg(feature = "parallel")]
        #[doc = concat!(
            "[`", stringify!($batch), "`](Self::", stringify!($batch), ") over rayon's ",
            "threads (feature `parallel`): `out` in chunks of whole packs, each thread running ",
            "lanes. A batch with less lane work than ",
            "[`MIN_PARALLEL_WORK_NS`](crate::batch::MIN_PARALLEL_WORK_NS) (timed on its first ",
            "pack) runs on the calling thread alone, where threads cannot pay. Allocates only ",
            "what rayon's scheduling does.\n\n",
            "# Errors\n\n",
            "As [`", stringify!($batch), "`](Self::", stringify!($batch), ")."
        )]
        fn $par<T: $crate::BatchScalar>(
            &$self,
            $($c: $cty,)*
            $($a: &[$aty],)+
            out: &mut [$ret],
        ) -> Result<(), $crate::Error>
        where
            Self: Sync,
        {
            $crate::batch::run_par::<T, $ret>(
                &[$((stringify!($a), $a.len())),+],
                out,
                |i| $self.$name::<T::Lanes>($($c,)* $(&$crate::batch::gather(&$a[i..])),+),
                |i| $self.$name::<T>($($c,)* $(&$a[i]),+),
            )
        }
    };
}

pub(crate) use batched;

#[cfg(test)]
mod tests {
    use crate::registry::Function;

    /// The trait files that declare model functions in `batched!` rows. A trait file added
    /// without being listed here leaves its functions unfound, and the test below fails.
    const TRAIT_SOURCES: [(&str, &str); 6] = [
        ("robot.rs", include_str!("robot.rs")),
        ("floating.rs", include_str!("floating.rs")),
        ("frames.rs", include_str!("frames.rs")),
        ("centroidal.rs", include_str!("centroidal.rs")),
        ("regressor.rs", include_str!("regressor.rs")),
        ("derivatives.rs", include_str!("derivatives.rs")),
    ];

    /// Every `fn a, b, c(` row of the trait files (rustfmt may break a row over lines):
    /// `(file, a, b, c)`.
    fn rows() -> Vec<(&'static str, String, String, String)> {
        let is_name = |n: &str| {
            !n.is_empty()
                && n.bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
        };
        let mut rows = Vec::new();
        for (file, text) in TRAIT_SOURCES {
            for item in text.split("fn ").skip(1) {
                let head = item.split('(').next().unwrap_or_default();
                let names: Vec<String> = head.split(',').map(|n| n.trim().into()).collect();
                if let [a, b, c] = &names[..] {
                    if [a, b, c].iter().all(|n| is_name(n)) {
                        rows.push((file, a.clone(), b.clone(), c.clone()));
                    }
                }
            }
        }
        rows
    }

    /// The batch names typed in each row are the function's name with `_batch` and
    /// `_batch_par`, and every registry function is declared in a row.
    #[test]
    fn every_function_has_its_batch_forms_by_name() {
        let rows = rows();
        assert!(rows.len() >= Function::ALL.len(), "{} rows", rows.len());
        for (file, name, batch, par) in &rows {
            assert_eq!(*batch, format!("{name}_batch"), "{file}: row of {name}");
            assert_eq!(*par, format!("{name}_batch_par"), "{file}: row of {name}");
        }
        for f in Function::ALL {
            assert!(
                rows.iter().any(|(_, name, _, _)| name == f.name()),
                "{}: in no batched! row of {:?}",
                f.name(),
                TRAIT_SOURCES.map(|(file, _)| file)
            );
        }
    }
}
