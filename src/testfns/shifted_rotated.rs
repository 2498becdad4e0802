//! A test function moved off the origin and off the axes: `f(M (x - o) + x*)`
//! for a random orthogonal `M` and a random shift `o`, as the CEC
//! benchmark suites build their shifted and rotated functions.

use nalgebra::DMatrix;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};

use crate::engine::SearchRng;
use crate::error::{Error, Result};
use crate::problem::{Bounds, EvaluationResult, Problem};

use super::Benchmark;

/// `f(M (x - o) + x*)`: the function `f` with its minimiser `x*` moved to
/// the shift `o` and its axes turned by the orthogonal matrix `M`, both
/// drawn from a seed. Same bounds and minimum as `f`; the minimiser is
/// `o`, drawn uniformly in the middle 80 % of each coordinate's range, so
/// that it is neither the centre of the box nor on a face.
///
/// `M` is the Q factor of a matrix of standard normal draws, with the
/// signs of R's diagonal taken out, which makes it uniformly distributed
/// over the orthogonal group (Mezzadri 2007). A separable function becomes
/// non-separable: each coordinate of `x` moves every coordinate of `z`.
///
/// ```
/// use hpsoga::Problem;
/// use hpsoga::testfns::{Benchmark, Rastrigin, ShiftedRotated};
///
/// let f = ShiftedRotated::new(Rastrigin::new(5)?, 1)?;
/// let o = f.minimizer();
/// assert!(f.evaluate(&o)?.objective.abs() < 1e-9);
/// // Not at the origin, and not on an axis through the minimiser.
/// assert!(f.evaluate(&vec![0.0; 5])?.objective > 1.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ShiftedRotated<F> {
    inner: F,
    shift: Vec<f64>,
    /// Row-major, dimension x dimension.
    rotation: Vec<f64>,
    /// The inner function's minimiser.
    centre: Vec<f64>,
    seed: u64,
    /// Whether `M` is drawn; the identity, not stored, where not.
    rotated: bool,
}

impl<F: Benchmark> ShiftedRotated<F> {
    /// `inner` shifted and rotated by draws from `seed`.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a function whose minimum holds only
    /// inside its box ([`Benchmark::minimum_is_global`], Schwefel 2.26):
    /// rotated, its box's corners would reach values below it.
    pub fn new(inner: F, seed: u64) -> Result<Self> {
        global_minimum("shifted and rotated function", &inner)?;
        let d = inner.dimension();
        let mut rng = SearchRng::seed_from_u64(seed);
        let shift = draw_shift(&inner, &mut rng);
        let draws: Vec<f64> = (0..d * d)
            .map(|_| StandardNormal.sample(&mut rng))
            .collect();
        let qr = DMatrix::from_row_slice(d, d, &draws).qr();
        let (q, r) = (qr.q(), qr.r());
        // Q diag(sign r_jj): column j of Q times the sign of R's diagonal
        // entry (`signum` of 0 is 1).
        let mut rotation = vec![0.0; d * d];
        for i in 0..d {
            for j in 0..d {
                rotation[i * d + j] = q[(i, j)] * r[(j, j)].signum();
            }
        }
        let centre = inner.minimizer();
        Ok(ShiftedRotated {
            inner,
            shift,
            rotation,
            centre,
            seed,
            rotated: true,
        })
    }

    /// `inner` shifted by a draw from `seed` (the same shift as
    /// [`new`](Self::new) draws) and not rotated: `M = I`. Beside the
    /// unshifted function, it tells whether an engine is pulled to the
    /// centre of the box.
    ///
    /// ```
    /// use hpsoga::testfns::{Benchmark, Rastrigin, ShiftedRotated};
    /// let turned = ShiftedRotated::new(Rastrigin::new(3)?, 5)?;
    /// let moved = ShiftedRotated::shifted(Rastrigin::new(3)?, 5)?;
    /// assert_eq!(moved.minimizer(), turned.minimizer());
    /// assert_eq!(moved.rotation()[..], [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn shifted(inner: F, seed: u64) -> Result<Self> {
        global_minimum("shifted and rotated function", &inner)?;
        // The shift is the first thing `new` draws from the seed.
        let shift = draw_shift(&inner, &mut SearchRng::seed_from_u64(seed));
        Ok(Self::unrotated(inner, shift, seed))
    }

    /// `inner` moved so that its minimiser is `minimiser`, and not
    /// rotated: `f(x - o + x*)` with `o = minimiser`. For a shift chosen
    /// rather than drawn: where a drawn shift would change which basins
    /// the box holds, one small enough keeps them.
    ///
    /// ```
    /// use hpsoga::Problem;
    /// use hpsoga::testfns::{Benchmark, Rastrigin, ShiftedRotated};
    ///
    /// let f = ShiftedRotated::moved_to(Rastrigin::new(2)?, vec![1.0, -0.5])?;
    /// assert_eq!(f.minimizer(), vec![1.0, -0.5]);
    /// assert_eq!(f.evaluate(&[1.0, -0.5])?.objective, 0.0);
    /// // Rastrigin's value at (0, 0.5), the same offset from the origin.
    /// let offset = Rastrigin::new(2)?.evaluate(&[0.0, 0.5])?.objective;
    /// assert_eq!(f.evaluate(&[1.0, 0.0])?.objective, offset);
    /// assert!(ShiftedRotated::moved_to(Rastrigin::new(2)?, vec![9.0, 0.0]).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// As [`new`](Self::new), [`Error::LengthMismatch`] for a minimiser of
    /// another dimension than `inner`'s, and [`Error::OutOfBounds`] naming
    /// its first coordinate outside the bounds (or not a number).
    pub fn moved_to(inner: F, minimiser: Vec<f64>) -> Result<Self> {
        if minimiser.len() != inner.dimension() {
            return Err(Error::LengthMismatch {
                what: "minimiser",
                actual: minimiser.len(),
                expected: inner.dimension(),
            });
        }
        inner.bounds().check_rows("minimiser", &minimiser)?;
        global_minimum("moved function", &inner)?;
        Ok(Self::unrotated(inner, minimiser, 0))
    }

    /// `inner` with its minimiser at `shift`, not rotated.
    fn unrotated(inner: F, shift: Vec<f64>, seed: u64) -> Self {
        let centre = inner.minimizer();
        ShiftedRotated {
            inner,
            shift,
            rotation: Vec::new(),
            centre,
            seed,
            rotated: false,
        }
    }

    /// The function shifted and rotated.
    pub fn inner(&self) -> &F {
        &self.inner
    }

    /// The point `z = M (x - o) + x*` at which the inner function is
    /// evaluated.
    pub fn inner_point(&self, x: &[f64]) -> Vec<f64> {
        let d = self.shift.len();
        if !self.rotated {
            // What the identity's rows give, to the bit: the zero terms add
            // nothing to the one that is not.
            return (0..d)
                .map(|i| (x[i] - self.shift[i]) + self.centre[i])
                .collect();
        }
        (0..d)
            .map(|i| {
                let row = &self.rotation[i * d..(i + 1) * d];
                let turned: f64 = row
                    .iter()
                    .zip(x.iter().zip(&self.shift))
                    .map(|(m, (x, o))| m * (x - o))
                    .sum();
                turned + self.centre[i]
            })
            .collect()
    }

    /// The rotation `M`, row after row (the identity where it is not
    /// rotated, built on the call).
    pub fn rotation(&self) -> std::borrow::Cow<'_, [f64]> {
        if self.rotated {
            std::borrow::Cow::Borrowed(&self.rotation)
        } else {
            std::borrow::Cow::Owned(identity(self.shift.len()))
        }
    }
}

/// Nothing, or the error naming `inner` when its minimum holds only inside its
/// box: moved, the box would reach values below it.
fn global_minimum<F: Benchmark>(what: &'static str, inner: &F) -> Result<()> {
    if inner.minimum_is_global() {
        Ok(())
    } else {
        Err(Error::setting(
            what,
            inner.name(),
            "a function whose minimum is the least value on the whole space",
        ))
    }
}

/// The shift `new` draws first from its seed: uniform in the middle 80 %
/// of each coordinate's range.
fn draw_shift<F: Benchmark>(inner: &F, rng: &mut SearchRng) -> Vec<f64> {
    let b = inner.bounds();
    (0..inner.dimension())
        .map(|j| {
            let (lo, hi) = (b.lower()[j], b.upper()[j]);
            lo + (0.1 + 0.8 * rng.random::<f64>()) * (hi - lo)
        })
        .collect()
}

/// The `d x d` identity, row-major.
fn identity(d: usize) -> Vec<f64> {
    (0..d * d)
        .map(|k| if k / d == k % d { 1.0 } else { 0.0 })
        .collect()
}

impl<F: Benchmark> Problem for ShiftedRotated<F> {
    fn bounds(&self) -> &Bounds {
        self.inner.bounds()
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        self.inner.evaluate(&self.inner_point(x))
    }
    fn fingerprint(&self) -> Option<crate::Fingerprint> {
        let mut f = crate::Fingerprint::new("shifted and rotated")
            .with_u64s("seed", &[self.seed, u64::from(self.rotated)])
            .with_f64s("shift", &self.shift);
        if let Some(inner) = self.inner.fingerprint() {
            f = f.with_parts_of("inner", &inner);
        }
        Some(f)
    }
}

impl<F: Benchmark> Benchmark for ShiftedRotated<F> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn minimizer(&self) -> Vec<f64> {
        self.shift.clone()
    }
    fn minimum(&self) -> f64 {
        self.inner.minimum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testfns::{Ackley, Rastrigin, Rosenbrock, Schwefel, Sphere};
    use proptest::prelude::*;

    proptest! {
        /// M is orthogonal (M Mᵀ = I to rounding), the shift lies in the
        /// middle 80 % of the box, and the function's value at the shift
        /// is the inner minimum; a rotation keeps distances, so the sphere
        /// shifted and rotated is |x - o|^2.
        #[test]
        fn a_rotation_keeps_lengths_and_the_minimum_moves_to_the_shift(
            d in 1usize..12,
            seed in any::<u64>(),
            x in proptest::collection::vec(-5.0f64..5.0, 12),
        ) {
            let f = ShiftedRotated::new(Sphere::new(d).unwrap(), seed).unwrap();
            let m = f.rotation();
            for i in 0..d {
                for j in 0..d {
                    let dot: f64 = (0..d).map(|k| m[i * d + k] * m[j * d + k]).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    prop_assert!((dot - want).abs() < 1e-12, "{i} {j}: {dot}");
                }
            }
            let o = f.minimizer();
            for v in &o {
                prop_assert!((-5.12 * 0.8 - 1e-12..=5.12 * 0.8 + 1e-12).contains(v));
            }
            prop_assert!(f.evaluate(&o).unwrap().objective < 1e-20);
            let x = &x[..d];
            let direct: f64 = x.iter().zip(&o).map(|(a, b)| (a - b).powi(2)).sum();
            let value = f.evaluate(x).unwrap().objective;
            prop_assert!((value - direct).abs() <= 1e-12 * direct.max(1.0));
            // The same seed draws the same function.
            prop_assert_eq!(&ShiftedRotated::new(Sphere::new(d).unwrap(), seed).unwrap(), &f);
        }
    }

    proptest! {
        /// Moved to a given point, a function's value at `x` is its value
        /// at `x` minus the move, to the bit, and its minimiser is the point.
        #[test]
        fn a_function_moved_to_a_point_is_the_function_at_the_offset(
            d in 1usize..8,
            o in proptest::collection::vec(-400.0f64..400.0, 8),
            x in proptest::collection::vec(-500.0f64..500.0, 8),
        ) {
            use crate::testfns::ModifiedSchwefel;
            let (o, x) = (o[..d].to_vec(), &x[..d]);
            let f = ShiftedRotated::moved_to(ModifiedSchwefel::new(d).unwrap(), o.clone()).unwrap();
            prop_assert_eq!(f.minimizer(), o.clone());
            let z: Vec<f64> = x.iter().zip(&o).map(|(v, s)| v - s).collect();
            let plain = ModifiedSchwefel::new(d).unwrap().evaluate(&z).unwrap().objective;
            prop_assert_eq!(f.evaluate(x).unwrap().objective.to_bits(), plain.to_bits());
        }
    }

    proptest! {
        /// Unrotated, the inner point is what the identity's rows give,
        /// to the bit, and the shift is the rotated function's.
        #[test]
        fn an_unrotated_shift_is_the_identity_rotation(
            d in 1usize..10,
            seed in any::<u64>(),
            x in proptest::collection::vec(-5.12f64..5.12, 10),
        ) {
            let moved = ShiftedRotated::shifted(Rastrigin::new(d).unwrap(), seed).unwrap();
            let turned = ShiftedRotated::new(Rastrigin::new(d).unwrap(), seed).unwrap();
            prop_assert_eq!(moved.minimizer(), turned.minimizer());
            let (x, o, m) = (&x[..d], moved.minimizer(), moved.rotation());
            let by_rows: Vec<f64> = (0..d)
                .map(|i| {
                    let s: f64 = (0..d).map(|j| m[i * d + j] * (x[j] - o[j])).sum();
                    s + 0.0
                })
                .collect();
            let fast = moved.inner_point(x);
            for (a, b) in fast.iter().zip(&by_rows) {
                prop_assert_eq!(a.to_bits(), b.to_bits());
            }
        }
    }

    #[test]
    fn a_minimiser_off_the_box_or_of_another_dimension_is_refused() {
        let sphere = || Sphere::new(3).unwrap();
        let e = ShiftedRotated::moved_to(sphere(), vec![0.0; 2]).unwrap_err();
        assert!(
            e.to_string().contains("minimiser has length 2, expected 3"),
            "{e}"
        );
        let e = ShiftedRotated::moved_to(sphere(), vec![0.0, 6.0, 0.0]).unwrap_err();
        assert!(e.to_string().contains("minimiser at index 1 is 6"), "{e}");
        let e = ShiftedRotated::moved_to(sphere(), vec![f64::NAN, 0.0, 0.0]).unwrap_err();
        assert!(e.to_string().contains("minimiser at index 0 is NaN"), "{e}");
        let e = ShiftedRotated::moved_to(Schwefel::new(2).unwrap(), vec![0.0; 2]).unwrap_err();
        assert!(e.to_string().contains("schwefel"), "{e}");
    }

    /// Every function's minimum moves with it, and a separable function
    /// stops being separable: one coordinate's move changes several
    /// coordinates of the inner point.
    #[test]
    fn minima_move_and_separability_goes() {
        let r = ShiftedRotated::new(Rosenbrock::new(4).unwrap(), 3).unwrap();
        assert!(r.evaluate(&r.minimizer()).unwrap().objective < 1e-20);
        let a = ShiftedRotated::new(Ackley::new(4).unwrap(), 3).unwrap();
        assert!(a.evaluate(&a.minimizer()).unwrap().objective.abs() < 1e-12);
        let g = ShiftedRotated::new(Rastrigin::new(4).unwrap(), 3).unwrap();
        let mut x = g.minimizer();
        let before = g.inner_point(&x);
        x[0] += 0.1;
        let after = g.inner_point(&x);
        let moved = before.iter().zip(&after).filter(|(a, b)| a != b).count();
        assert!(moved >= 2, "{moved}");
        // Schwefel's minimum holds in its box only: refused.
        let e = ShiftedRotated::new(Schwefel::new(2).unwrap(), 1).unwrap_err();
        assert!(e.to_string().contains("schwefel"), "{e}");
    }
}
