//! The settings each algorithm runs with: the paper's; a second set found
//! to make HPSOGA solve the reference scenario in most seeds; and that set
//! followed by a local refinement, the default.

use hpsoga::formation::Penalties;
use hpsoga::operators::{AccelerationMutation, Selection};
use hpsoga::{
    BreedFrom, De, Ga, GeneticStep, Hpsoga, HybridSchedule, Inertia, LocalSearch, LocalSolver, Pso,
    Ranking, SwarmMove,
};
use serde_json::{Value, json};

/// A named set of settings for the three algorithms and the problem.
#[derive(Debug, Clone)]
pub struct Preset {
    pub name: &'static str,
    pub population: usize,
    pub iterations: usize,
    pub hybrid_probability: f64,
    pub c: f64,
    pub inertia: Inertia,
    pub crossover_probability: f64,
    pub mutation_probability: f64,
    pub mutation: AccelerationMutation,
    pub selection: Selection,
    pub penalties: Penalties,
    /// RMS slot error up to which the terminal constraint counts as met
    /// during the search, m (a solution needs at most 100).
    pub terminal_tolerance: f64,
    /// The local stage that follows each engine, if any.
    pub local: Option<LocalSearch>,
    /// How evaluations compare unless `--ranking` says otherwise.
    pub ranking: Ranking,
    /// Run the library's default hybrid (`Hpsoga::new()` with the preset's
    /// population) instead of the paper's with the preset's settings.
    pub library_hybrid: bool,
}

impl Preset {
    /// The paper's Section VI: M = 400, 370 iterations, P = 0.5,
    /// c1 = c2 = 2.01, w from 0.8 (falling to 0.4), Pr = 0.9, Pm = 0.05,
    /// rho = 1 and beta = 0.2 (Section VI's values, those of the run it
    /// reports; Section V's 0.6 and 0.4 are the library's default), roulette
    /// selection with the reciprocal fitness.
    pub fn paper() -> Self {
        Preset {
            name: "paper",
            population: 400,
            iterations: 370,
            hybrid_probability: 0.5,
            c: 2.01,
            inertia: Inertia::LinearDecreasing {
                start: 0.8,
                end: 0.4,
            },
            crossover_probability: 0.9,
            mutation_probability: 0.05,
            mutation: AccelerationMutation::section_vi(),
            selection: Selection::paper(),
            penalties: Penalties::default(),
            terminal_tolerance: 100.0,
            local: None,
            ranking: Ranking::Penalty,
            library_hybrid: false,
        }
    }

    /// Settings found to make HPSOGA solve the reference scenario in most
    /// seeds (`docs/results.md` tells how): the same budget of 148,400
    /// evaluations spent by 100 particles over 1,483 iterations, Clerc and
    /// Kennedy's constriction (c1 = c2 = 2.05), a binary tournament and
    /// Section V's mutation (rho = 0.6, beta = 0.4), an envelope penalty ten
    /// times the default, and a terminal tolerance of 50 m during the
    /// search, so that the search aims inside the 100 m that a solution
    /// needs instead of at its edge. Either ranking works with them (19 and
    /// 18 solutions in 20 seeds under the penalised sum and the feasibility
    /// rules).
    pub fn tuned() -> Self {
        Preset {
            name: "tuned",
            population: 100,
            iterations: 1483,
            hybrid_probability: 0.5,
            c: 2.05,
            inertia: Inertia::Constriction,
            crossover_probability: 0.9,
            mutation_probability: 0.05,
            mutation: AccelerationMutation::section_v(),
            selection: Selection::Tournament { size: 2 },
            penalties: Penalties {
                envelope: 1e5,
                ..Penalties::default()
            },
            terminal_tolerance: 50.0,
            local: None,
            ranking: Ranking::Penalty,
            library_hybrid: false,
        }
    }

    /// The default: the tuned settings, each engine followed by SLSQP on
    /// the last 40 % of the same budget, from up to three distinct good
    /// points (`docs/local-search.md`). The local stage holds the
    /// constraints to the margin, so the search aims at the solution
    /// tolerance itself (100 m), and Deb's rules rank, so that a feasible
    /// point always beats a nearly feasible one.
    pub fn memetic() -> Self {
        Preset {
            name: "memetic",
            local: Some(LocalSearch::new()),
            terminal_tolerance: 100.0,
            ranking: Ranking::Feasibility,
            ..Preset::tuned()
        }
    }

    /// One line on what the preset is, printed before the results.
    pub fn describe(&self) -> String {
        let what = match self.name {
            "paper" => "Section VI's settings, literally".to_string(),
            "tuned" => "settings tuned to solve the scenario, no local stage".to_string(),
            _ => "the settings that solve best: tuned engines, then a local solver".to_string(),
        };
        let local = match &self.local {
            Some(l) => format!(
                "; {:?} on the last {:.0} % of the budget",
                l.solver(),
                100.0 * l.share()
            ),
            None => String::new(),
        };
        format!(
            "preset {}: {what} ({} evaluations per algorithm{local}; --preset paper|tuned|memetic)",
            self.name,
            self.budget()
        )
    }

    pub fn by_name(name: &str) -> Option<Self> {
        match name {
            "paper" => Some(Preset::paper()),
            "tuned" => Some(Preset::tuned()),
            "memetic" => Some(Preset::memetic()),
            _ => None,
        }
    }

    /// The preset with its local stage replaced: `none`, `slsqp` or
    /// `cobyla` (the default stage's other settings).
    pub fn with_local(mut self, solver: &str) -> Option<Self> {
        let base = self.local.clone().unwrap_or_default();
        self.local = match solver {
            "none" => None,
            "slsqp" => Some(base.solver_kind(LocalSolver::Slsqp)),
            "cobyla" => Some(base.solver_kind(LocalSolver::Cobyla { initial_step: 0.02 })),
            _ => return None,
        };
        Some(self)
    }

    /// Evaluations every algorithm may spend: the initial population and
    /// one population per iteration.
    pub fn budget(&self) -> u64 {
        (self.population * (self.iterations + 1)) as u64
    }

    /// The swarm move both swarm algorithms use.
    pub fn swarm(&self) -> SwarmMove {
        SwarmMove::new().c1(self.c).c2(self.c).inertia(self.inertia)
    }

    /// The genetic step both genetic algorithms use.
    pub fn genetic(&self) -> GeneticStep {
        GeneticStep::new()
            .selection(self.selection)
            .crossover_probability(self.crossover_probability)
            .mutation_probability(self.mutation_probability)
            .mutation(self.mutation)
    }

    /// The paper's hybrid (breeding from the positions, a constant P) with
    /// the preset's settings: the presets keep the hybrid that their
    /// statistics were measured with, not the library's default.
    pub fn hpsoga(&self) -> Hpsoga {
        if self.library_hybrid {
            return Hpsoga::new().population(self.population);
        }
        Hpsoga::new()
            .population(self.population)
            .hybrid_probability(self.hybrid_probability)
            .swarm(self.swarm())
            .genetic(self.genetic())
            .breed_from(BreedFrom::Positions)
            .schedule(HybridSchedule::Constant)
    }

    /// The paper's comparison: a basic PSO with the hybrid's swarm settings.
    pub fn pso(&self) -> Pso {
        Pso::new().population(self.population).swarm(self.swarm())
    }

    /// The paper preset's GA has the hybrid's genetic operators (the
    /// paper's); the tuned preset's is the crate's default GA (Deb's
    /// operators), which, unlike the paper's, does not collapse onto its
    /// first feasible-looking point.
    pub fn ga(&self) -> Ga {
        match self.name {
            "paper" => Ga::paper()
                .population(self.population)
                .genetic(self.genetic()),
            _ => Ga::new().population(self.population),
        }
    }

    /// Differential evolution (jDE) with the preset's population, beyond
    /// the paper.
    pub fn de(&self) -> De {
        De::new().population(self.population)
    }

    pub fn to_json(&self, ranking: Ranking) -> Value {
        let p = &self.penalties;
        json!({
            "preset": self.name,
            "ranking": format!("{ranking:?}").to_lowercase(),
            "population": self.population,
            "iterations": self.iterations,
            "max_evaluations": self.budget(),
            "hybrid_probability": self.hybrid_probability,
            "c1": self.c,
            "c2": self.c,
            "inertia": format!("{:?}", self.inertia),
            "crossover_probability": self.crossover_probability,
            "mutation_probability": self.mutation_probability,
            "rho": self.mutation.rho(),
            "beta": self.mutation.beta(),
            "selection": format!("{:?}", self.selection),
            "ga_genetic_step": format!("{:?}", self.ga().genetic),
            "terminal_tolerance_m": self.terminal_tolerance,
            "local_search": self.local.as_ref().map(|l| format!("{l:?}")),
            "hpsoga": format!("{:?}", self.hpsoga()),
            "penalties": {
                "terminal_per_m2": p.terminal,
                "safety_per_m": p.safety,
                "communication_per_m": p.communication,
                "envelope": p.envelope,
                "alignment": p.alignment,
            },
        })
    }
}
