//! A start's derivatives: forward differences from a batch of neighbours,
//! or the problem's own, formed with each point or (lazily) only where the
//! solver asks for them.

use crate::problem::EvaluationResult;
use crate::run::LocalStop;

use super::super::unit_box::from_unit_coordinate;
use super::Tracker;

impl Tracker<'_> {
    /// In `points`, after the point `x` (`u` in the unit box), one
    /// forward-difference neighbour per coordinate; each neighbour's
    /// actual step in the unit box, after the map back to the problem's
    /// coordinates rounded it.
    pub(super) fn push_neighbours(&mut self, u: &[f64], x: &[f64]) -> Vec<f64> {
        let n = x.len();
        let b = self.problem.bounds();
        let mut du = vec![0.0; n];
        for j in 0..n {
            let h = self.settings.step;
            let uj = u[j].clamp(0.0, 1.0);
            let target = if uj + h <= 1.0 { uj + h } else { uj - h };
            let (lo, hi) = (b.lower()[j], b.upper()[j]);
            let xj = from_unit_coordinate(target, lo, hi);
            du[j] = (xj - x[j]) / (hi - lo);
            self.points.extend_from_slice(x);
            let row = self.points.len() - n;
            self.points[row + j] = xj;
        }
        du
    }

    /// The gradient and Jacobian at the point `x`, whose row is
    /// `rows[0]`: from the problem's derivatives, or from the neighbours'
    /// rows after it and their steps `du`. `false`, with the start ended,
    /// when they cannot be formed.
    pub(super) fn derivatives(
        &mut self,
        x: &[f64],
        rows: &[(EvaluationResult, Vec<f64>)],
        du: &[f64],
    ) -> bool {
        let n = x.len();
        if self.exact.is_some() {
            if !self.exact_gradients(x, &rows[0]) {
                self.freeze(LocalStop::NonFiniteGradient);
                return false;
            }
        } else if self.gradients {
            for j in 0..n {
                let Some((fj, cj)) = self.solver_values(&rows[j + 1]) else {
                    self.freeze(LocalStop::NonFiniteGradient);
                    return false;
                };
                let d = du[j];
                if d == 0.0 {
                    self.freeze(LocalStop::NonFiniteGradient);
                    return false;
                }
                self.gradient[j] = (fj - self.f) / d;
                for (i, (a, b)) in cj.iter().zip(&self.c).enumerate() {
                    self.jacobian[i * n + j] = (a - b) / d;
                }
            }
            let finite = self
                .gradient
                .iter()
                .chain(&self.jacobian)
                .all(|v| v.is_finite());
            if !finite {
                self.freeze(LocalStop::NonFiniteGradient);
                return false;
            }
        }
        true
    }

    /// A lazy start's derivatives at the last point, when the solver first
    /// asks for them there: the neighbours evaluated (or the problem's
    /// derivatives called) and counted then.
    pub(super) fn derive(&mut self) {
        let Some(base) = self.base_row.take() else {
            return;
        };
        if self.stop.is_some() || !self.have {
            return;
        }
        let extra = self.step_cost() - 1;
        if self.budget.saturating_sub(self.spent) < extra {
            self.freeze(LocalStop::BudgetExhausted);
            return;
        }
        let n = self.problem.dimension();
        let x = self.points[..n].to_vec();
        self.points.truncate(n);
        let u = self.at.clone();
        let mut rows = vec![base];
        let mut du = Vec::new();
        if self.exact.is_none() {
            du = self.push_neighbours(&u, &x);
            rows.extend(self.evaluate(1, n + 1));
            for (x, (result, _)) in self.points[n..].chunks(n).zip(&rows[1..]) {
                self.sink.record(x, result);
            }
            self.spent += n as u64;
            if self.rank(&rows) {
                self.since_progress = 0;
            }
        }
        self.derivatives(&x, &rows, &du);
    }

    /// The solver's gradient and Jacobian at `x` (the problem's point of
    /// the unit-box point) from the problem's own derivatives, the call
    /// counted as its cost in evaluations; `false` when they fail or are
    /// not finite.
    fn exact_gradients(&mut self, x: &[f64], row: &(EvaluationResult, Vec<f64>)) -> bool {
        let (result, raw) = row;
        let Some((pattern, cost)) = &self.exact else {
            return false;
        };
        let n = x.len();
        let mut gradient = vec![0.0; n];
        let mut values = vec![0.0; pattern.len()];
        let ok = crate::derivatives::derivatives_at(
            self.problem,
            pattern,
            x,
            &mut gradient,
            &mut values,
        )
        .is_ok();
        for _ in 0..*cost {
            self.sink.count(result);
        }
        self.spent += cost;
        if !ok {
            return false;
        }
        let b = self.problem.bounds();
        let width = |j: usize| b.upper()[j] - b.lower()[j];
        for (j, (out, g)) in self.gradient.iter_mut().zip(&gradient).enumerate() {
            *out = g * width(j) / self.objective_scale;
        }
        // The problem's rows in the unit box: inequalities as they are
        // (the margin shifts them only), each equality twice, + and -.
        let mut dense = vec![0.0; pattern.rows() * n];
        for (&(r, c), &v) in pattern.entries().iter().zip(&values) {
            dense[r * n + c] = v * width(c) / self.scales[r];
        }
        let mut rows: Vec<&[f64]> =
            Vec::with_capacity(self.counts.inequality + 2 * self.counts.equality);
        let negated: Vec<Vec<f64>> = (self.counts.inequality..pattern.rows())
            .map(|r| dense[r * n..(r + 1) * n].iter().map(|v| -v).collect())
            .collect();
        for r in 0..self.counts.inequality {
            rows.push(&dense[r * n..(r + 1) * n]);
        }
        for (e, r) in (self.counts.inequality..pattern.rows()).enumerate() {
            rows.push(&dense[r * n..(r + 1) * n]);
            rows.push(&negated[e]);
        }
        let jacobian = match &self.screen {
            None => rows.concat(),
            Some(screen) => {
                // The merged column's slope is that of the row attaining
                // the maximum here.
                let all = self.solver_rows(raw);
                let top = screen
                    .merged
                    .iter()
                    .copied()
                    .fold(screen.merged[0], |t, i| if all[i] > all[t] { i } else { t });
                screen
                    .kept
                    .iter()
                    .chain(std::iter::once(&top))
                    .flat_map(|&i| rows[i].iter().copied())
                    .collect()
            }
        };
        self.jacobian = jacobian;
        true
    }
}
