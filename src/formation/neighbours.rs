//! Finite-difference neighbours of a decision, flown from where they
//! depart from it.
//!
//! A local solver's gradient step evaluates a decision and, for each
//! coordinate, the decision with that coordinate moved. In the flat
//! decision vector of eq. (21) a control coordinate belongs to one vehicle
//! and one interval, and the vehicles' dynamics (eqs. 29-34) do not act on
//! each other: the moved decision flies exactly as the base until that
//! interval, and its other vehicles fly the base's track all the way. So
//! the base is flown once, recorded, and each neighbour integrates only
//! its own vehicle from its own interval on, the others following the
//! record, with every pair distance, envelope value and sum formed as a
//! full flight forms it: the same bits, at a fraction of the work (eight
//! neighbours of one vehicle share a batch of SIMD lanes).
//!
//! Neighbours that move the interval length, more than one coordinate or
//! none, neighbours whose own flight stops early, and every neighbour of a
//! base that stops early, fly in full.

use nalgebra::SVector;

use crate::lanes::{Lanes, Real};
use crate::problem::EvaluationResult;

use super::batch::IntervalSink;
use super::problem::FormationProblem;
use super::simulate::Buffers;
use super::vehicle::Vehicle;

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// The vehicle and interval of the one control coordinate in which
    /// `x` differs from `base` (bit for bit: -0 and 0 differ), or `None`
    /// when it differs in the interval length, in more than one
    /// coordinate or in none.
    fn departure(&self, base: &[f64], x: &[f64]) -> Option<(usize, usize)> {
        let mut moved = None;
        for (j, (a, b)) in base.iter().zip(x).enumerate() {
            if a.to_bits() != b.to_bits() {
                if moved.is_some() {
                    return None;
                }
                moved = Some(j);
            }
        }
        let (vehicle, interval, _) = self.layout.locate(moved?)?;
        Some((vehicle, interval))
    }

    /// Evaluates the rows of `points`, each with its constraint vector
    /// (`width` a row), as [`evaluate_lanes`](Self::evaluate_lanes) does,
    /// flying each row that departs from `base` in one control
    /// coordinate from there (see the module's documentation). `base` is
    /// a decision within bounds.
    #[inline(always)]
    pub(super) fn neighbour_lanes<const W: usize>(
        &self,
        base: &[f64],
        points: &[f64],
        constraints: &mut [f64],
        out: &mut [EvaluationResult],
    ) {
        let dim = self.layout.len();
        let width = self.constraint_layout().len();
        let rows = out.len();
        let Some(flight) = self.fly_base(base) else {
            return self.evaluate_lanes::<W>(points, Some(constraints), out);
        };
        // Rows that resume, by vehicle and then interval, so that a batch
        // holds one vehicle's neighbours and starts at its earliest
        // interval; the others fly in full.
        let mut resumed: Vec<(usize, usize, usize)> = Vec::with_capacity(rows);
        let mut full: Vec<usize> = Vec::new();
        for r in 0..rows {
            match self.departure(base, &points[r * dim..(r + 1) * dim]) {
                Some((vehicle, interval)) => resumed.push((vehicle, interval, r)),
                None => full.push(r),
            }
        }
        resumed.sort_unstable();

        let zero = Lanes::<W>::splat(0.0);
        let unused = self.scenario.vehicles[0].prepare(&SVector::from([zero; C]));
        let mut buffers = Buffers::<Lanes<W>, _, S, C>::new(self.scenario.vehicles.len(), unused);
        let mut w = buffers.scratch();
        let mut sink = IntervalSink::<V, Lanes<W>>::new(self);
        let row = |r: usize| &points[r * dim..(r + 1) * dim];
        for same in resumed.chunk_by(|a, b| a.0 == b.0) {
            for batch in same.chunks(W) {
                let (vehicle, interval, _) = batch[0];
                // A short batch repeats its last row in the spare lanes.
                let lanes: [&[f64]; W] =
                    std::array::from_fn(|l| row(batch[l.min(batch.len() - 1)].2));
                self.resume_lanes(
                    &flight,
                    (vehicle, interval),
                    &lanes,
                    &mut w,
                    &mut sink,
                    |lane, o, sink| {
                        let Some(&(_, _, r)) = batch.get(lane) else {
                            return;
                        };
                        if o.aborted_at.is_some() {
                            // The other vehicles' measures were restored as
                            // the base ended them, not as they stood at the
                            // stop.
                            full.push(r);
                            return;
                        }
                        self.fill_constraints(
                            sink,
                            o,
                            lane,
                            &mut constraints[r * width..(r + 1) * width],
                        );
                        out[r] = Ok(self.evaluation(row(r), o));
                    },
                );
            }
        }

        if full.is_empty() {
            return;
        }
        let mut full_points = Vec::with_capacity(full.len() * dim);
        for &r in &full {
            full_points.extend_from_slice(row(r));
        }
        let mut full_constraints = vec![0.0; full.len() * width];
        let mut full_out = vec![Ok(crate::Evaluation::WORST); full.len()];
        self.evaluate_lanes::<W>(&full_points, Some(&mut full_constraints), &mut full_out);
        for (i, (&r, result)) in full.iter().zip(full_out).enumerate() {
            constraints[r * width..(r + 1) * width]
                .copy_from_slice(&full_constraints[i * width..(i + 1) * width]);
            out[r] = result;
        }
    }
}
