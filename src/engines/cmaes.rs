//! The covariance matrix adaptation evolution strategy, with IPOP or
//! BIPOP restarts. Written on the engine core alone.

use std::collections::VecDeque;

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::RngExt;
use rand_distr::{Distribution, StandardNormal};

use crate::engine::{Context, Engine};
use crate::error::{Error, Result};
use crate::population::{Population, PopulationView};
use crate::problem::{Bounds, Evaluation};
use crate::ranking::ranked_rows;
use crate::termination::Termination;

/// How a [`Cmaes`] run starts again once a search has converged or
/// stalled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Restarts {
    /// One search for the whole run: it goes on where it converged.
    Never,
    /// IPOP (Auger and Hansen, IEEE CEC 2005): each restart doubles the
    /// population, from a new random mean.
    Ipop,
    /// BIPOP (Hansen, GECCO BBOB workshop 2009): restarts alternate
    /// between IPOP's doubling populations and small populations with
    /// small steps, `lambda_s = lambda (lambda_large / (2 lambda))^(U^2)`
    /// and `sigma_s = sigma_0 10^(-2 U)` with `U` uniform in [0, 1],
    /// whichever regime has spent fewer evaluations so far going next.
    Bipop,
}

/// CMA-ES (Hansen and Ostermeier 2001; the settings and update of
/// Hansen's "The CMA evolution strategy: a tutorial", 2016) with IPOP
/// restarts by default.
///
/// Each generation draws `lambda` points `x = m + sigma B D z` from a
/// normal distribution whose covariance `C = B D^2 B^T` it learns: the
/// mean moves to the weighted mean of the best `mu = lambda / 2`, the
/// evolution paths `p_c` and `p_sigma` accumulate its steps, `C` takes a
/// rank-one update from `p_c` and a rank-`mu` update from the selected
/// steps, and the step size `sigma` grows or shrinks as `p_sigma` is
/// longer or shorter than a random walk's (cumulative step-size
/// adaptation). `C` is decomposed with nalgebra's symmetric
/// eigendecomposition every `lambda / (10 n (c_1 + c_mu))` generations.
///
/// **Coordinates.** The search runs in the unit cube, each coordinate
/// scaled by its bound's width, so that a box of very different widths
/// (100 to 10,000 beside 10 to 1,000) starts round; `initial_step` is in
/// those units.
///
/// **Bounds.** A sample outside the box is evaluated at its projection on
/// the box, and the projected point is what the update learns from, its
/// step clipped to a Mahalanobis length of `sqrt(n) + 2n/(n+2)` (Hansen,
/// "Injecting external solutions into CMA-ES", 2011): the strategy sees
/// the values it was given, and a repaired point cannot inflate the
/// covariance. Optima on a face of the box are reached without the
/// penalty weights a penalty method must tune.
///
/// **Restarts.** A search ends when its values stall (`tol_fun` over the
/// last `10 + 30 n / lambda` generations), its steps vanish (`tol_x`), an
/// axis or coordinate of `C` no longer moves the mean, `C`'s condition
/// number passes 1e14, or it reaches `100 + 150 (n+3)^2 / sqrt(lambda)`
/// generations; then [`Restarts`] says what follows. The first search
/// starts from the best of the initial population (a warm start gives
/// it), later ones from uniform random means.
///
/// Constraints are handled by the run's ranking, which orders each
/// generation before selection.
///
/// ```
/// use hpsoga::{Cmaes, Optimizer, Termination, testfns::{Rosenbrock, ShiftedRotated}};
///
/// let f = ShiftedRotated::new(Rosenbrock::new(10)?, 1)?;
/// let report = Cmaes::new(10).minimize(&f, &Termination::new().max_evaluations(40_000), 2)?;
/// assert!(report.best.objective < 1e-8);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct Cmaes {
    /// The default population `lambda` (at least 4): `4 + floor(3 ln n)`
    /// from [`Cmaes::new`]; restarts scale it.
    pub population: usize,
    /// The first step size, as a share of each coordinate's width, in
    /// (0, 1]: 0.25.
    pub initial_step: f64,
    /// What follows a converged search.
    pub restarts: Restarts,
    /// Most doublings of the population by IPOP restarts (BIPOP's large
    /// regime): 10 (1024 times the default).
    pub max_doublings: u32,
    /// A search has stalled when its values vary by less than this over
    /// its recent generations: 1e-12.
    pub tol_fun: f64,
    /// A search has converged when every step is below this, in the unit
    /// cube's coordinates: 1e-12.
    pub tol_x: f64,
}

impl Cmaes {
    /// The default settings for dimension `dimension`: `lambda = 4 +
    /// floor(3 ln n)`, IPOP restarts.
    ///
    /// IPOP rather than BIPOP, measured at budgets of 10^4 n evaluations,
    /// where BIPOP's small-population searches take half the budget from
    /// the doubling ones: on the rotated 30-D suite IPOP's medians are
    /// lower on Rastrigin (2.5 against 9.0), the modified Schwefel (171
    /// against 388) and Weierstrass (8 of 10 seeds solved against 4) and
    /// solve the same elsewhere, and with the modified Schwefel's
    /// minimiser moved off the box's centre 20 of 30 runs reach its basin
    /// against BIPOP's 7; BIPOP does better on two CEC 2006 problems
    /// under the epsilon ranking (`docs/measurements/benchmarks.md`).
    /// [`Restarts::Bipop`] stays one setting away.
    ///
    /// ```
    /// assert_eq!(hpsoga::Cmaes::new(10).population, 10);
    /// assert_eq!(hpsoga::Cmaes::new(30).population, 14);
    /// ```
    pub fn new(dimension: usize) -> Self {
        let n = dimension.max(1) as f64;
        Cmaes {
            population: 4 + (3.0 * n.ln()).floor() as usize,
            initial_step: 0.25,
            restarts: Restarts::Ipop,
            max_doublings: 10,
            tol_fun: 1e-12,
            tol_x: 1e-12,
        }
    }

    /// The default population.
    pub fn population(mut self, lambda: usize) -> Self {
        self.population = lambda;
        self
    }

    /// What follows a converged search.
    pub fn restarts(mut self, restarts: Restarts) -> Self {
        self.restarts = restarts;
        self
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the first bad setting.
    pub fn validate(&self) -> Result<()> {
        super::check_population(self.population, 4)?;
        if !(self.initial_step > 0.0 && self.initial_step <= 1.0) {
            return Err(Error::setting(
                "initial_step",
                self.initial_step,
                "a share of the box's width in (0, 1]",
            ));
        }
        if self.max_doublings > 20 {
            return Err(Error::setting(
                "max_doublings",
                self.max_doublings,
                "at most 20 (a million times the population)",
            ));
        }
        for (name, v) in [("tol_fun", self.tol_fun), ("tol_x", self.tol_x)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::setting(name, v, "a finite tolerance >= 0"));
            }
        }
        Ok(())
    }
}

/// The strategy parameters of one population size (Hansen 2016, table 1).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Strategy {
    lambda: usize,
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    chi_n: f64,
}

impl Strategy {
    fn new(n: usize, lambda: usize) -> Self {
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu =
            (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        Strategy {
            lambda,
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
        }
    }
}

/// The map between the problem's box and the unit cube.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct UnitBox {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl UnitBox {
    fn of(bounds: &Bounds) -> Self {
        UnitBox {
            lower: bounds.lower().to_vec(),
            upper: bounds.upper().to_vec(),
        }
    }

    fn to_unit(&self, x: &[f64]) -> DVector<f64> {
        DVector::from_iterator(
            x.len(),
            (0..x.len()).map(|j| {
                let width = self.upper[j] - self.lower[j];
                if width > 0.0 {
                    ((x[j] - self.lower[j]) / width).clamp(0.0, 1.0)
                } else {
                    0.5
                }
            }),
        )
    }

    /// The coordinate `j` of a unit-cube value, inside the box.
    fn coordinate(&self, j: usize, u: f64) -> f64 {
        let (lo, hi) = (self.lower[j], self.upper[j]);
        (lo + u * (hi - lo)).clamp(lo, hi)
    }
}

/// The state of a [`Cmaes`] run.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CmaesState {
    n: usize,
    box_: UnitBox,
    strategy: Strategy,
    /// Mean, paths and covariance, in the unit cube's coordinates.
    mean: DVector<f64>,
    sigma: f64,
    p_c: DVector<f64>,
    p_sigma: DVector<f64>,
    cov: DMatrix<f64>,
    /// `C = B diag(d)^2 B^T`.
    basis: DMatrix<f64>,
    scales: DVector<f64>,
    generation: usize,
    decomposed_at: usize,
    /// The best value of each recent generation, for the stall test.
    recent: VecDeque<f64>,
    /// Restart bookkeeping: doublings so far, the last large population,
    /// evaluations spent in each regime, and the regime running now.
    doublings: u32,
    large_lambda: usize,
    spent_large: u64,
    spent_small: u64,
    small_now: bool,
    /// Searches begun so far (1 for the first).
    searches: usize,
    /// This generation's steps `(x - m) / sigma` (unit cube), row after
    /// row, and its candidates in the problem's coordinates.
    steps: Vec<f64>,
    candidates: Vec<f64>,
    /// The last generation told, for observers and local starts.
    members: Vec<f64>,
    member_evals: Vec<Evaluation>,
}

impl CmaesState {
    /// The number of searches begun so far.
    pub fn searches(&self) -> usize {
        self.searches
    }

    /// The present step size, in the unit cube's coordinates.
    pub fn step_size(&self) -> f64 {
        self.sigma
    }
}

impl Engine for Cmaes {
    type State = CmaesState;

    fn name(&self) -> &str {
        "CMA-ES"
    }

    /// The `Debug` form: every setting.
    fn description(&self) -> String {
        format!("{self:?}")
    }

    fn validate(&self, _: &Termination) -> Result<()> {
        Cmaes::validate(self)
    }

    fn population_size(&self) -> usize {
        self.population
    }

    fn start(&self, ctx: &mut Context<'_>, initial: &Population) -> CmaesState {
        let n = ctx.bounds.dimension();
        let best = ranked_rows(ctx.ranking, initial.evaluations())[0];
        let box_ = UnitBox::of(ctx.bounds);
        let start = box_.to_unit(&initial.points()[best * n..(best + 1) * n]);
        let mut s = CmaesState {
            n,
            box_,
            strategy: Strategy::new(n, self.population),
            mean: start,
            sigma: self.initial_step,
            p_c: DVector::zeros(n),
            p_sigma: DVector::zeros(n),
            cov: DMatrix::identity(n, n),
            basis: DMatrix::identity(n, n),
            scales: DVector::from_element(n, 1.0),
            generation: 0,
            decomposed_at: 0,
            recent: VecDeque::new(),
            doublings: 0,
            large_lambda: self.population,
            spent_large: initial.len() as u64,
            spent_small: 0,
            small_now: false,
            searches: 1,
            steps: Vec::new(),
            candidates: Vec::new(),
            members: initial.points().to_vec(),
            member_evals: initial.evaluations().to_vec(),
        };
        s.reset(self.population, self.initial_step);
        s
    }

    fn ask(&self, s: &mut CmaesState, ctx: &mut Context<'_>) {
        let (n, lambda) = (s.n, s.strategy.lambda);
        s.steps.resize(lambda * n, 0.0);
        s.candidates.resize(lambda * n, 0.0);
        let mut z = DVector::zeros(n);
        for k in 0..lambda {
            for v in z.iter_mut() {
                *v = StandardNormal.sample(&mut *ctx.rng);
            }
            let y = &s.basis * z.component_mul(&s.scales);
            let step = &mut s.steps[k * n..(k + 1) * n];
            let x = &mut s.candidates[k * n..(k + 1) * n];
            for j in 0..n {
                let u = (s.mean[j] + s.sigma * y[j]).clamp(0.0, 1.0);
                let u = if u.is_nan() { s.mean[j] } else { u };
                // The step of the repaired point is what the update sees.
                step[j] = (u - s.mean[j]) / s.sigma;
                x[j] = s.box_.coordinate(j, u);
            }
        }
    }

    fn candidates<'s>(&self, s: &'s CmaesState) -> &'s [f64] {
        &s.candidates
    }

    fn tell(&self, s: &mut CmaesState, ctx: &mut Context<'_>, evaluations: &[Evaluation]) {
        let order = ranked_rows(ctx.ranking, evaluations);
        s.members.clone_from(&s.candidates);
        s.member_evals.clear();
        s.member_evals.extend_from_slice(evaluations);
        if s.small_now {
            s.spent_small += evaluations.len() as u64;
        } else {
            s.spent_large += evaluations.len() as u64;
        }
        s.update(&order);
        let values: Vec<f64> = evaluations.iter().map(Evaluation::penalized).collect();
        if s.finished(self, &order, &values) {
            self.restart(s, ctx);
        }
    }

    fn population<'s>(&self, s: &'s CmaesState) -> PopulationView<'s> {
        PopulationView::new(s.n, &s.members, &s.member_evals)
    }

    fn state_fits(&self, s: &CmaesState, bounds: &Bounds) -> bool {
        let n = bounds.dimension();
        let lambda = s.strategy.lambda;
        let finite = |m: &DMatrix<f64>| m.iter().all(|v| v.is_finite());
        // The population is bounded before the strategy is rebuilt from
        // it: a forged one must not allocate.
        s.n == n
            && n > 0
            && s.box_ == UnitBox::of(bounds)
            && (4..=self.largest_population(n)).contains(&lambda)
            && s.strategy == Strategy::new(n, lambda)
            && [s.mean.len(), s.p_c.len(), s.p_sigma.len(), s.scales.len()] == [n; 4]
            && s.cov.shape() == (n, n)
            && s.basis.shape() == (n, n)
            && finite(&s.cov)
            && finite(&s.basis)
            && (s.mean.iter().chain(&s.p_c).chain(&s.p_sigma)).all(|v| v.is_finite())
            && s.scales.iter().all(|v| v.is_finite() && *v > 0.0)
            && s.sigma.is_finite()
            && s.sigma > 0.0
            && s.doublings <= self.max_doublings
            && [s.steps.len(), s.candidates.len()]
                .iter()
                .all(|&l| l == 0 || l == lambda * n)
            && s.members.len() == s.member_evals.len() * n
            && Population::rows_within(bounds, &s.candidates)
            && Population::rows_within(bounds, &s.members)
    }

    fn takes_migrants(&self) -> bool {
        true
    }

    /// The migrant takes the row of the last generation; a migrant better
    /// than all of that generation moves the mean to itself, with the
    /// step size and covariance kept.
    /// Better is judged by Deb's rules, the order every ranking ends in.
    fn replace(&self, s: &mut CmaesState, slot: usize, point: &[f64], evaluation: Evaluation) {
        let n = s.n;
        let better = (s.member_evals.iter())
            .all(|e| crate::ranking::Ranking::Feasibility.is_better(&evaluation, e));
        s.members[slot * n..(slot + 1) * n].copy_from_slice(point);
        s.member_evals[slot] = evaluation;
        if better {
            s.mean = s.box_.to_unit(point);
        }
    }
}

impl CmaesState {
    /// A new search of population `lambda` and step `sigma`, from the
    /// present mean.
    fn reset(&mut self, lambda: usize, sigma: f64) {
        let n = self.n;
        self.strategy = Strategy::new(n, lambda);
        self.sigma = sigma;
        self.p_c = DVector::zeros(n);
        self.p_sigma = DVector::zeros(n);
        self.cov = DMatrix::identity(n, n);
        self.basis = DMatrix::identity(n, n);
        self.scales = DVector::from_element(n, 1.0);
        self.generation = 0;
        self.decomposed_at = 0;
        self.recent.clear();
        self.steps.clear();
        self.candidates.clear();
    }

    /// The update of mean, paths, covariance and step size from the
    /// generation ranked by `order` (Hansen 2016, eqs. 41 to 47).
    fn update(&mut self, order: &[usize]) {
        let n = self.n;
        let st = &self.strategy;
        // Steps clipped to a Mahalanobis length a normal step rarely
        // exceeds: repaired points cannot stretch the covariance.
        let limit = (n as f64).sqrt() + 2.0 * n as f64 / (n as f64 + 2.0);
        let mut selected: Vec<DVector<f64>> = Vec::with_capacity(st.weights.len());
        for &k in order.iter().take(st.weights.len()) {
            let mut y = DVector::from_column_slice(&self.steps[k * n..(k + 1) * n]);
            let length = self.whiten(&y).norm();
            if length > limit {
                y *= limit / length;
            }
            selected.push(y);
        }
        let mut y_w = DVector::zeros(n);
        for (w, y) in st.weights.iter().zip(&selected) {
            y_w.axpy(*w, y, 1.0);
        }
        self.mean.axpy(self.sigma, &y_w, 1.0);
        let whitened = self.whiten(&y_w);
        let cs = st.c_sigma;
        self.p_sigma *= 1.0 - cs;
        self.p_sigma
            .axpy((cs * (2.0 - cs) * st.mu_eff).sqrt(), &whitened, 1.0);
        self.generation += 1;
        let norm = self.p_sigma.norm();
        let decay = 1.0 - (1.0 - cs).powi(2 * self.generation as i32);
        let h_sigma =
            norm / decay.max(f64::MIN_POSITIVE).sqrt() < (1.4 + 2.0 / (n as f64 + 1.0)) * st.chi_n;
        let cc = st.c_c;
        self.p_c *= 1.0 - cc;
        if h_sigma {
            self.p_c
                .axpy((cc * (2.0 - cc) * st.mu_eff).sqrt(), &y_w, 1.0);
        }
        let lost = if h_sigma { 0.0 } else { cc * (2.0 - cc) };
        self.cov *= 1.0 + st.c_1 * lost - st.c_1 - st.c_mu;
        self.cov.ger(st.c_1, &self.p_c, &self.p_c, 1.0);
        for (w, y) in st.weights.iter().zip(&selected) {
            self.cov.ger(st.c_mu * w, y, y, 1.0);
        }
        self.sigma *= ((cs / st.d_sigma) * (norm / st.chi_n - 1.0)).min(1.0).exp();
        let every = st.lambda as f64 / ((st.c_1 + st.c_mu) * n as f64 * 10.0);
        if (self.generation - self.decomposed_at) as f64 >= every {
            self.decompose();
        }
    }

    /// `C^(-1/2) y = B diag(1/d) B^T y`.
    fn whiten(&self, y: &DVector<f64>) -> DVector<f64> {
        let inner = self.basis.tr_mul(y).component_div(&self.scales);
        &self.basis * inner
    }

    fn decompose(&mut self) {
        self.decomposed_at = self.generation;
        // Symmetric by construction up to rounding: average it so.
        let symmetric = (&self.cov + self.cov.transpose()) * 0.5;
        let eigen = SymmetricEigen::new(symmetric.clone());
        if eigen.eigenvalues.iter().all(|v| v.is_finite() && *v > 0.0) {
            self.cov = symmetric;
            self.basis = eigen.eigenvectors;
            self.scales = eigen.eigenvalues.map(f64::sqrt);
        }
    }

    /// Whether the search has ended and a new one should start. Without
    /// restarts, a broken or ill-conditioned search starts over in place.
    fn finished(&mut self, settings: &Cmaes, order: &[usize], values: &[f64]) -> bool {
        let n = self.n;
        let st = &self.strategy;
        let best = values[order[0]];
        let worst = order.iter().map(|&k| values[k]).rfind(|v| v.is_finite());
        self.recent.push_back(best);
        let window = 10 + (30 * n).div_ceil(st.lambda);
        while self.recent.len() > window {
            self.recent.pop_front();
        }
        let range = |it: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = it.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
            hi - lo
        };
        let flat = self.recent.len() == window
            && range(&mut self.recent.iter().copied()) <= settings.tol_fun
            && worst.is_some_and(|w| w - best <= settings.tol_fun);
        let largest_c = self.cov.diagonal().max();
        let tiny = self.sigma * self.p_c.amax().max(largest_c.sqrt()) < settings.tol_x;
        let (dmax, dmin) = (self.scales.max(), self.scales.min());
        let ill = dmax * dmax > 1e14 * dmin * dmin;
        let axis = self.generation % n;
        let along = self.basis.column(axis) * (0.1 * self.sigma * self.scales[axis]);
        let no_axis = (0..n).all(|j| self.mean[j] + along[j] == self.mean[j]);
        let no_coordinate = (0..n)
            .any(|j| self.mean[j] + 0.2 * self.sigma * self.cov[(j, j)].sqrt() == self.mean[j]);
        let too_long = self.generation as f64
            >= 100.0 + 150.0 * ((n + 3) as f64).powi(2) / (st.lambda as f64).sqrt();
        let broken = !(self.sigma.is_finite() && self.mean.iter().all(|v| v.is_finite()));
        let ended = flat || tiny || ill || no_axis || no_coordinate || too_long || broken;
        match (ended, settings.restarts) {
            (false, _) => false,
            (true, Restarts::Never) => {
                if broken || ill {
                    // Start the same search over rather than sample from
                    // a broken distribution.
                    if broken {
                        self.mean = DVector::from_element(n, 0.5);
                    }
                    self.reset(st.lambda, settings.initial_step);
                }
                false
            }
            (true, _) => true,
        }
    }
}

impl Cmaes {
    /// The largest population a restart may reach: `max_doublings`
    /// doublings, and no more points than a run may hold
    /// ([`MAX_POPULATION_VALUES`](crate::MAX_POPULATION_VALUES)).
    fn largest_population(&self, n: usize) -> usize {
        let doubled = self.population.saturating_mul(1 << self.max_doublings);
        doubled.min(crate::population::MAX_POPULATION_VALUES / n.max(1))
    }

    /// A new search from a uniform random mean, its population and step
    /// as the restart strategy says.
    fn restart(&self, s: &mut CmaesState, ctx: &mut Context<'_>) {
        let rng = &mut *ctx.rng;
        for v in s.mean.iter_mut() {
            *v = rng.random::<f64>();
        }
        s.searches += 1;
        let largest = self.largest_population(s.n);
        let large = |s: &mut CmaesState| {
            if s.doublings < self.max_doublings && self.population << (s.doublings + 1) <= largest {
                s.doublings += 1;
            }
            let lambda = self.population << s.doublings;
            s.large_lambda = lambda;
            s.small_now = false;
            (lambda, self.initial_step)
        };
        let (lambda, sigma) = match self.restarts {
            Restarts::Bipop if s.spent_small < s.spent_large => {
                let u: f64 = rng.random();
                let ratio = 0.5 * s.large_lambda as f64 / self.population as f64;
                let lambda = (self.population as f64 * ratio.powf(u * u)).floor() as usize;
                let v: f64 = rng.random();
                s.small_now = true;
                (
                    lambda.max(self.population),
                    self.initial_step * 10f64.powf(-2.0 * v),
                )
            }
            _ => large(s),
        };
        s.reset(lambda, sigma);
    }
}
