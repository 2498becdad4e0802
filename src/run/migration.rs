//! Migration: the best members a run sends to other islands
//! ([`Run::emigrants`]) and the ones it takes in ([`Run::immigrate`]).

use crate::engine::Engine;
use crate::error::{Error, Result};
use crate::population::Population;
use crate::ranking::{admit, offer, ranked_rows};

use super::{Phase, Run};

impl<E: Engine> Run<E> {
    /// The `count` best members of the engine's
    /// [`memory`](Engine::memory) (a swarm's personal bests, a population),
    /// best first under the run's ranking, the lower row first among
    /// equals: what an island sends its neighbours. Fewer when the memory
    /// is smaller; none before the initial population is evaluated.
    ///
    /// ```
    /// use hpsoga::{NoObserver, Problem, Pso, Run, RunOptions, Termination, testfns::Sphere};
    ///
    /// let sphere = Sphere::new(2)?;
    /// let mut run = Run::new(Pso::new().population(10), sphere.bounds(),
    ///     RunOptions::new(Termination::new().max_iterations(5), 1))?;
    /// run.minimize(&sphere, &mut NoObserver)?;
    /// let best = run.emigrants(3);
    /// assert_eq!(best.len(), 3);
    /// assert_eq!(best.evaluations()[0], run.best());
    /// assert!(best.evaluations()[0].objective <= best.evaluations()[2].objective);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn emigrants(&self, count: usize) -> Population {
        let dim = self.bounds.dimension();
        let Phase::Running(state) = &self.phase else {
            return Population::from_parts(dim, Vec::new(), Vec::new());
        };
        let memory = self.engine.memory(state);
        let order = ranked_rows(self.options.ranking, memory.evaluations());
        let mut points = Vec::with_capacity(count.min(order.len()) * dim);
        let mut evaluations = Vec::with_capacity(count.min(order.len()));
        for &i in order.iter().take(count) {
            points.extend_from_slice(memory.point(i));
            evaluations.push(memory.evaluations()[i]);
        }
        Population::from_parts(dim, points, evaluations)
    }

    /// Takes in evaluated points from elsewhere (migrants from another
    /// island): the best migrant is offered the worst member of the
    /// engine's [`memory`](Engine::memory), the second best the second
    /// worst, and so on; each replaces its member only if strictly better
    /// under the run's ranking ([`Engine::replace`]). A migrant better than
    /// the run's best becomes its best. Migrants cost no evaluation here:
    /// they were evaluated where they came from. Returns how many were
    /// taken in.
    ///
    /// ```
    /// use hpsoga::{Evaluation, Population, Problem, Pso, Run, RunOptions,
    ///              Termination, testfns::Sphere};
    ///
    /// let sphere = Sphere::new(2)?;
    /// let mut run = Run::new(Pso::new().population(10), sphere.bounds(),
    ///     RunOptions::new(Termination::new().max_iterations(100), 1))?;
    /// for _ in 0..3 {
    ///     let results: Vec<_> = run.ask().chunks(2).map(|x| sphere.evaluate(x)).collect();
    ///     run.tell(&results)?;
    /// }
    /// let origin = Population::with_evaluations(2, vec![0.0, 0.0], vec![Evaluation::feasible(0.0)])?;
    /// assert_eq!(run.immigrate(&origin)?, 1);
    /// assert_eq!(run.best_point(), &[0.0, 0.0]);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::OutOfOrder`] before the initial population is evaluated,
    /// between an [`ask`](Self::ask) and its [`tell`](Self::tell), or after
    /// the run has ended; [`Error::InvalidSetting`] when the engine does
    /// not [take migrants](Engine::takes_migrants) or the migrants are not
    /// evaluated; the errors of [`Population::check_within`] for migrants
    /// of another dimension or outside the bounds. The run is unchanged by
    /// any of them.
    pub fn immigrate(&mut self, migrants: &Population) -> Result<usize> {
        if self.stop.is_some() {
            return Err(Error::OutOfOrder("immigrate after the run has ended"));
        }
        if self.pending.is_some() {
            return Err(Error::OutOfOrder("immigrate between an ask and its tell"));
        }
        if !self.engine.takes_migrants() {
            return Err(Error::setting(
                "engine",
                self.engine.name().to_string(),
                "an engine that takes migrants (Engine::takes_migrants)",
            ));
        }
        if !migrants.is_empty() && !migrants.is_evaluated() {
            return Err(Error::setting(
                "migrants",
                "points without evaluations",
                "evaluated points",
            ));
        }
        migrants.check_within(&self.bounds)?;
        let ranking = self.options.ranking;
        let Phase::Running(state) = &mut self.phase else {
            return Err(Error::OutOfOrder(
                "immigrate before the initial population is evaluated",
            ));
        };
        let incoming = ranked_rows(ranking, migrants.evaluations());
        let memory = self.engine.memory(state);
        let mut worst_first = ranked_rows(ranking, memory.evaluations());
        worst_first.reverse();
        let mut taken = 0;
        for (&m, slot) in incoming.iter().zip(worst_first) {
            // Invalid results are WORST inside a run; a migrant is held to
            // the same rule as an evaluation.
            let e = admit(&Ok(migrants.evaluations()[m]), &mut 0);
            let member = self.engine.memory(state).evaluations()[slot];
            if ranking.is_better(&e, &member) {
                self.engine.replace(state, slot, migrants.point(m), e);
                offer(
                    ranking,
                    (&mut self.best, &mut self.best_point),
                    e,
                    migrants.point(m),
                );
                taken += 1;
            }
        }
        Ok(taken)
    }
}
