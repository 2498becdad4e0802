//! Which instruction set a batch of decisions runs on: the batch's work
//! ([`Batch`]), and one copy of the simulation compiled for each of
//! AVX-512 and AVX2, chosen at run time.

use crate::lanes::Simd;
use crate::problem::EvaluationResult;

use super::problem::{FormationProblem, MAX_BATCH_STATES};
use super::vehicle::Vehicle;

/// Decisions per batch: eight lanes fill one AVX-512 register, two AVX2
/// ones, four SSE2 ones (more independent work for the portable path too).
const BATCH_LANES: usize = 8;

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// Evaluates a batch eight rows at a time on the instruction set of
    /// [`simd`](FormationProblem::simd).
    pub(super) fn batch(&self, work: Batch<'_>) {
        // One row alone costs less on `f64` than in lanes it would
        // repeat in (69 against 120 us for the reference scenario): a
        // local solver's line search asks for its points one at a time.
        if S > MAX_BATCH_STATES || work.rows() == 1 {
            let (points, constraints, out) = work.into_rows();
            return self.one_by_one(points, constraints, out);
        }
        match self.simd {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `with_simd` and `Simd::detected` admit a level only
            // when the CPU has its features.
            Simd::Avx512 => unsafe { batch_avx512(self, work) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            Simd::Avx2 => unsafe { batch_avx2(self, work) },
            _ => self.lanes::<BATCH_LANES>(work),
        }
    }

    /// A batch in [`Lanes<W>`](crate::lanes::Lanes), inlined into each
    /// instruction set's copy.
    #[inline(always)]
    fn lanes<const W: usize>(&self, work: Batch<'_>) {
        match work {
            Batch::Rows {
                points,
                constraints,
                out,
            } => self.evaluate_lanes::<W>(points, constraints, out),
            Batch::Neighbours {
                base,
                points,
                constraints,
                out,
            } => self.neighbour_lanes::<W>(base, points, constraints, out),
        }
    }
}

/// What a batch evaluates: rows (with their constraint vectors when
/// asked), or rows near a base decision
/// ([`evaluate_neighbours_with_constraints`](Problem::evaluate_neighbours_with_constraints)).
pub(super) enum Batch<'a> {
    Rows {
        points: &'a [f64],
        constraints: Option<&'a mut [f64]>,
        out: &'a mut [EvaluationResult],
    },
    Neighbours {
        base: &'a [f64],
        points: &'a [f64],
        constraints: &'a mut [f64],
        out: &'a mut [EvaluationResult],
    },
}

impl<'a> Batch<'a> {
    pub(super) fn rows(&self) -> usize {
        match self {
            Batch::Rows { out, .. } | Batch::Neighbours { out, .. } => out.len(),
        }
    }

    /// The rows, their constraint buffer if any, and their results.
    pub(super) fn into_rows(
        self,
    ) -> (&'a [f64], Option<&'a mut [f64]>, &'a mut [EvaluationResult]) {
        match self {
            Batch::Rows {
                points,
                constraints,
                out,
            } => (points, constraints, out),
            Batch::Neighbours {
                points,
                constraints,
                out,
                ..
            } => (points, Some(constraints), out),
        }
    }
}

/// The batch compiled for AVX-512: the simulation is inlined here, so the
/// lane loops become 512-bit instructions whatever the build's target.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx2,avx")]
unsafe fn batch_avx512<V: Vehicle<S, C>, const S: usize, const C: usize>(
    problem: &FormationProblem<V, S, C>,
    work: Batch<'_>,
) {
    problem.lanes::<BATCH_LANES>(work)
}

/// The batch compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx")]
unsafe fn batch_avx2<V: Vehicle<S, C>, const S: usize, const C: usize>(
    problem: &FormationProblem<V, S, C>,
    work: Batch<'_>,
) {
    problem.lanes::<BATCH_LANES>(work)
}
