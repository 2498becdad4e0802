//! What each island tells every rank at a migration, as a fixed-length
//! row of `f64`: its counters, its best point and its emigrants.
//!
//! Fixed lengths let one all-gather carry every island's record; counts
//! are split into two 32-bit halves so that each is an exact `f64`.

use crate::population::Population;
use crate::problem::Evaluation;
use crate::termination::StopReason;

/// One island's state as the others see it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct IslandRecord {
    pub(crate) finished: bool,
    pub(crate) stop_reason: Option<StopReason>,
    pub(crate) evaluations: u64,
    pub(crate) iterations: u64,
    pub(crate) migrants_taken: u64,
    pub(crate) best: Evaluation,
    /// Empty before the first evaluation.
    pub(crate) best_point: Vec<f64>,
    pub(crate) emigrants: Population,
}

const HEAD: usize = 8;

/// The length of a record of `dim` coordinates and up to `migrants`
/// emigrants.
pub(crate) fn record_len(dim: usize, migrants: usize) -> usize {
    HEAD + 2 + dim + migrants * (2 + dim)
}

fn split(n: u64) -> [f64; 2] {
    [(n >> 32) as f64, (n & 0xffff_ffff) as f64]
}

fn join(hi: f64, lo: f64) -> u64 {
    ((hi as u64) << 32) | (lo as u64)
}

fn stop_code(reason: Option<StopReason>) -> f64 {
    match reason {
        None => 0.0,
        Some(StopReason::MaxIterations) => 1.0,
        Some(StopReason::MaxEvaluations) => 2.0,
        Some(StopReason::TargetReached) => 3.0,
        Some(StopReason::Stalled) => 4.0,
        Some(StopReason::ObserverStop) => 5.0,
        Some(StopReason::StageEnded) => 6.0,
    }
}

fn stop_of(code: f64) -> Option<StopReason> {
    match code as u8 {
        1 => Some(StopReason::MaxIterations),
        2 => Some(StopReason::MaxEvaluations),
        3 => Some(StopReason::TargetReached),
        4 => Some(StopReason::Stalled),
        5 => Some(StopReason::ObserverStop),
        6 => Some(StopReason::StageEnded),
        _ => None,
    }
}

impl IslandRecord {
    /// Appends the record to `out`: exactly [`record_len`] values, unused
    /// emigrant rows and a missing best point as NaN (no point of a run is
    /// ever NaN).
    pub(crate) fn encode(&self, dim: usize, migrants: usize, out: &mut Vec<f64>) {
        let start = out.len();
        out.push(f64::from(u8::from(self.finished)));
        out.push(stop_code(self.stop_reason));
        out.extend(split(self.evaluations));
        out.extend(split(self.iterations));
        out.extend(split(self.migrants_taken));
        out.push(self.best.objective);
        out.push(self.best.violation);
        if self.best_point.len() == dim {
            out.extend_from_slice(&self.best_point);
        } else {
            out.extend(std::iter::repeat_n(f64::NAN, dim));
        }
        let sent = self.emigrants.len().min(migrants);
        for i in 0..sent {
            let e = self.emigrants.evaluations()[i];
            out.push(e.objective);
            out.push(e.violation);
            out.extend_from_slice(self.emigrants.point(i));
        }
        out.resize(start + record_len(dim, migrants), f64::NAN);
    }

    /// The record written by [`encode`](Self::encode) at the start of
    /// `row`.
    pub(crate) fn decode(row: &[f64], dim: usize, migrants: usize) -> Self {
        let best_point = &row[HEAD + 2..HEAD + 2 + dim];
        let mut points = Vec::new();
        let mut evaluations = Vec::new();
        for m in row[HEAD + 2 + dim..].chunks_exact(2 + dim).take(migrants) {
            if m[2].is_nan() {
                break;
            }
            evaluations.push(Evaluation {
                objective: m[0],
                violation: m[1],
            });
            points.extend_from_slice(&m[2..]);
        }
        IslandRecord {
            finished: row[0] != 0.0,
            stop_reason: stop_of(row[1]),
            evaluations: join(row[2], row[3]),
            iterations: join(row[4], row[5]),
            migrants_taken: join(row[6], row[7]),
            best: Evaluation {
                objective: row[HEAD],
                violation: row[HEAD + 1],
            },
            best_point: if best_point[0].is_nan() {
                Vec::new()
            } else {
                best_point.to_vec()
            },
            emigrants: Population::from_parts(dim, points, evaluations),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// A record survives its encoding bit for bit, whatever its counts
        /// (up to u64::MAX), its evaluations (infinities included) and the
        /// number of emigrants it has.
        #[test]
        fn records_round_trip_exactly(
            dim in 1usize..6, migrants in 0usize..4, sent in 0usize..4,
            counts in any::<[u64; 3]>(), finished: bool, code in 0u8..6,
            values in proptest::collection::vec(-1e300f64..1e300, 40),
            worst: bool,
        ) {
            let sent = sent.min(migrants);
            let best = if worst { Evaluation::WORST } else {
                Evaluation { objective: values[0], violation: values[1].abs() }
            };
            let points: Vec<f64> = values[2..2 + sent * dim].to_vec();
            let evaluations: Vec<Evaluation> = (0..sent)
                .map(|i| Evaluation { objective: values[30 + i], violation: 0.0 })
                .collect();
            let record = IslandRecord {
                finished,
                stop_reason: stop_of(f64::from(code)),
                evaluations: counts[0],
                iterations: counts[1],
                migrants_taken: counts[2],
                best,
                best_point: if worst { Vec::new() } else { values[20..20 + dim].to_vec() },
                emigrants: Population::from_parts(dim, points, evaluations),
            };
            let mut row = vec![7.0];
            record.encode(dim, migrants, &mut row);
            prop_assert_eq!(row.len(), 1 + record_len(dim, migrants));
            let back = IslandRecord::decode(&row[1..], dim, migrants);
            prop_assert_eq!(stop_code(back.stop_reason), f64::from(code));
            prop_assert_eq!(back, record);
        }
    }
}
