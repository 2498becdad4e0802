//! An engine written outside the crate, held by `AnyEngine`, joins a mixed
//! archipelago beside the crate's engines, checkpoints and resumes to the
//! bits of the uninterrupted run; and one wrapped without a codec says so
//! when asked for a checkpoint instead of writing a broken one.

use hpsoga::islands::{Archipelago, InProcess, Migration, MigrationTopology};
use hpsoga::testfns::Rastrigin;
use hpsoga::{
    AnyEngine, Checkpointing, Context, Control, De, Engine, Evaluation, Population, PopulationView,
    Problem, Progress, Pso, Result, Run, RunOptions, Termination,
};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// A user's engine: each member moves towards a random other member by a
/// random fraction and keeps the move if better (a tiny, greedy
/// differential step). It takes migrants, so islands may use it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Drift {
    population: usize,
    #[serde(default)]
    label: Label,
}

/// A setting that refuses to encode when `unencodable` (as a type serde
/// cannot write would).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
struct Label {
    unencodable: bool,
}

impl Serialize for Label {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        if self.unencodable {
            Err(serde::ser::Error::custom("this label does not encode"))
        } else {
            s.serialize_bool(false)
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct DriftState {
    points: Vec<f64>,
    evals: Vec<Evaluation>,
    trial: Vec<f64>,
}

impl Engine for Drift {
    type State = DriftState;

    fn name(&self) -> &str {
        "drift"
    }

    fn validate(&self, _: &Termination) -> Result<()> {
        if self.population >= 2 {
            Ok(())
        } else {
            Err(hpsoga::Error::setting(
                "population",
                self.population,
                "at least 2",
            ))
        }
    }

    fn population_size(&self) -> usize {
        self.population
    }

    fn start(&self, _: &mut Context<'_>, initial: &Population) -> DriftState {
        DriftState {
            points: initial.points().to_vec(),
            evals: initial.evaluations().to_vec(),
            trial: initial.points().to_vec(),
        }
    }

    fn ask(&self, s: &mut DriftState, ctx: &mut Context<'_>) {
        let dim = ctx.bounds.dimension();
        for i in 0..self.population {
            let j = ctx.rng.random_range(0..self.population);
            let t: f64 = ctx.rng.random();
            for k in 0..dim {
                let (a, b) = (s.points[i * dim + k], s.points[j * dim + k]);
                // A convex combination of two points inside the box is inside.
                s.trial[i * dim + k] = a + t * (b - a);
            }
        }
    }

    fn candidates<'s>(&self, s: &'s DriftState) -> &'s [f64] {
        &s.trial
    }

    fn tell(&self, s: &mut DriftState, ctx: &mut Context<'_>, evaluations: &[Evaluation]) {
        let dim = ctx.bounds.dimension();
        for (i, e) in evaluations.iter().enumerate() {
            if ctx.ranking.is_better(e, &s.evals[i]) {
                s.points[i * dim..(i + 1) * dim].copy_from_slice(&s.trial[i * dim..(i + 1) * dim]);
                s.evals[i] = *e;
            }
        }
    }

    fn population<'s>(&self, s: &'s DriftState) -> PopulationView<'s> {
        PopulationView::new(s.trial.len() / self.population, &s.points, &s.evals)
    }

    fn takes_migrants(&self) -> bool {
        true
    }

    fn replace(&self, s: &mut DriftState, slot: usize, point: &[f64], evaluation: Evaluation) {
        let dim = point.len();
        s.points[slot * dim..(slot + 1) * dim].copy_from_slice(point);
        s.evals[slot] = evaluation;
    }
}

fn islands(drift: AnyEngine) -> Archipelago<AnyEngine> {
    let engines = vec![
        Pso::new().population(10).into(),
        drift,
        De::new().population(10).into(),
    ];
    let options = RunOptions::new(Termination::new().max_iterations(40), 5);
    Archipelago::new(
        engines,
        MigrationTopology::Ring,
        Migration::new(5, 2).unwrap(),
        options,
    )
    .unwrap()
}

#[test]
fn a_users_engine_joins_a_mixed_archipelago_and_resumes_to_the_same_bits() {
    let problem = Rastrigin::new(4).unwrap();
    let drift = || {
        AnyEngine::checkpointable(Drift {
            population: 10,
            label: Label::default(),
        })
        .unwrap()
    };
    let whole = islands(drift())
        .minimize(&problem, &mut hpsoga::NoObserver)
        .unwrap();
    // Its island moved: the user's engine ran among the others.
    assert!(whole.islands[1].evaluations > 10);

    let dir = std::env::temp_dir().join(format!("hpsoga-user-engine-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("islands.ckpt");
    let snapshot = dir.join("after-3.ckpt");
    let every = Checkpointing::every(1, &path).unwrap();
    let mut count = 0;
    let mut observer = |_: &Progress| {
        count += 1;
        if count == 4 {
            std::fs::copy(&path, &snapshot).unwrap();
        }
        Control::Continue
    };
    let written = islands(drift())
        .minimize_checkpointed(&problem, &mut observer, &InProcess, &every)
        .unwrap();
    assert!(whole.same_outcome(&written));
    std::fs::rename(&snapshot, &path).unwrap();
    let resumed = islands(drift())
        .minimize_checkpointed(&problem, &mut hpsoga::NoObserver, &InProcess, &every)
        .unwrap();
    assert!(whole.same_outcome(&resumed));

    // Another setting of the user's engine is another archipelago.
    let other = islands(
        AnyEngine::checkpointable(Drift {
            population: 11,
            label: Label::default(),
        })
        .unwrap(),
    )
    .minimize_checkpointed(&problem, &mut hpsoga::NoObserver, &InProcess, &every);
    assert!(
        other
            .unwrap_err()
            .to_string()
            .contains("another archipelago")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_users_engine_runs_alone_the_same_as_unwrapped_and_without_a_codec_refuses_to_checkpoint() {
    let problem = Rastrigin::new(3).unwrap();
    let options = RunOptions::new(Termination::new().max_evaluations(600), 9);
    let bare = Drift {
        population: 6,
        label: Label::default(),
    };
    let direct = Run::new(bare.clone(), problem.bounds(), options.clone())
        .unwrap()
        .minimize(&problem, &mut hpsoga::NoObserver)
        .unwrap();
    let mut run = Run::new(AnyEngine::new(bare), problem.bounds(), options).unwrap();
    let through = run.minimize(&problem, &mut hpsoga::NoObserver).unwrap();
    assert!(direct.same_outcome(&through));
    let refused = run.to_checkpoint_bytes().unwrap_err().to_string();
    assert!(refused.contains("AnyEngine::checkpointable"), "{refused}");
}

/// Settings that do not encode cannot be told apart in a checkpoint: the
/// wrapper refuses them, naming the engine, rather than key them as empty.
#[test]
fn an_engine_whose_settings_do_not_encode_is_refused_as_checkpointable() {
    let bad = Drift {
        population: 6,
        label: Label { unencodable: true },
    };
    let e = AnyEngine::checkpointable(bad).unwrap_err().to_string();
    assert!(
        e.contains("engine = drift") && e.contains("settings that serialize"),
        "{e}"
    );
}
