//! Property tests of the operators and the ranking.

use hpsoga::operators::{
    AccelerationMutation, FitnessTransform, Repair, arithmetic_crossover, blend_crossover,
    polynomial_mutation, roulette_pick, roulette_weights, simulated_binary_crossover,
};
use hpsoga::{Evaluation, Ranking};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};

/// A box and two points inside it.
fn box_and_two_points() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)> {
    (1usize..12).prop_flat_map(|n| {
        prop::collection::vec((-1e6f64..1e6, 1e-9f64..1e6), n).prop_flat_map(move |lw| {
            let lo: Vec<f64> = lw.iter().map(|p| p.0).collect();
            let hi: Vec<f64> = lw.iter().map(|p| p.0 + p.1).collect();
            let point = |lo: Vec<f64>, hi: Vec<f64>| {
                prop::collection::vec(0.0f64..=1.0, lo.len()).prop_map(move |u| {
                    u.iter()
                        .zip(lo.iter().zip(&hi))
                        .map(|(t, (l, h))| (l + t * (h - l)).clamp(*l, *h))
                        .collect::<Vec<f64>>()
                })
            };
            (
                Just(lo.clone()),
                Just(hi.clone()),
                point(lo.clone(), hi.clone()),
                point(lo, hi),
            )
        })
    })
}

fn inside(x: &[f64], lo: &[f64], hi: &[f64]) -> bool {
    x.iter()
        .zip(lo.iter().zip(hi))
        .all(|(v, (l, h))| l <= v && v <= h)
}

fn any_eval() -> impl Strategy<Value = Evaluation> {
    let value = prop_oneof![
        8 => -1e6f64..1e6,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
    ];
    let violation = prop_oneof![
        4 => Just(0.0),
        4 => 0.0f64..1e3,
        1 => Just(f64::NAN),
        1 => Just(-1.0),
    ];
    (value, violation).prop_map(|(o, v)| Evaluation::new(o, v))
}

proptest! {
    #[test]
    fn arithmetic_children_lie_between_their_parents((lo, hi, a, b) in box_and_two_points(), w in 0.0f64..=1.0) {
        let (mut c1, mut c2) = (vec![0.0; a.len()], vec![0.0; a.len()]);
        arithmetic_crossover(&a, &b, w, &mut c1, &mut c2);
        for j in 0..a.len() {
            let (l, h) = (a[j].min(b[j]), a[j].max(b[j]));
            prop_assert!(l <= c1[j] && c1[j] <= h, "c1[{}] = {} outside [{}, {}]", j, c1[j], l, h);
            prop_assert!(l <= c2[j] && c2[j] <= h);
        }
        prop_assert!(inside(&c1, &lo, &hi) && inside(&c2, &lo, &hi));
    }

    #[test]
    fn arithmetic_crossover_at_the_ends_copies_the_parents((_lo, _hi, a, b) in box_and_two_points()) {
        let (mut c1, mut c2) = (vec![0.0; a.len()], vec![0.0; a.len()]);
        arithmetic_crossover(&a, &b, 1.0, &mut c1, &mut c2);
        prop_assert_eq!(&c1, &a);
        prop_assert_eq!(&c2, &b);
    }

    #[test]
    fn blend_children_after_repair_are_inside_the_bounds(
        (lo, hi, a, b) in box_and_two_points(),
        alpha in 0.0f64..2.0,
        seed in any::<u64>(),
        reflect in any::<bool>(),
    ) {
        let n = a.len();
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let u: Vec<f64> = (0..2 * n).map(|_| rng.random::<f64>()).collect();
        let (mut c1, mut c2) = (vec![0.0; n], vec![0.0; n]);
        blend_crossover(&a, &b, alpha, &u, &mut c1, &mut c2);
        for j in 0..n {
            let d = (a[j] - b[j]).abs();
            let (l, h) = (a[j].min(b[j]) - alpha * d, a[j].max(b[j]) + alpha * d);
            prop_assert!(l - 1e-9 * d.max(1.0) <= c1[j] && c1[j] <= h + 1e-9 * d.max(1.0));
        }
        let repair = if reflect { Repair::Reflect } else { Repair::Clamp };
        repair.apply_all(&mut c1, &lo, &hi);
        repair.apply_all(&mut c2, &lo, &hi);
        prop_assert!(inside(&c1, &lo, &hi) && inside(&c2, &lo, &hi));
    }

    #[test]
    fn mutation_then_repair_stays_inside_the_bounds(
        (lo, hi, x, best) in box_and_two_points(),
        memory_scale in 0.0f64..1e7,
        rho in 0.0f64..2.0,
        beta in 0.0f64..2.0,
        seed in any::<u64>(),
        reflect in any::<bool>(),
    ) {
        let n = x.len();
        let m = AccelerationMutation::new(rho, beta).unwrap();
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let memory: Vec<f64> = (0..n).map(|_| memory_scale * (2.0 * rng.random::<f64>() - 1.0)).collect();
        let mut y = x.clone();
        let mut delta = vec![0.0; n];
        m.mutate(&mut y, &best, &memory, &mut delta, &mut rng);
        // Eq. (27) exactly, before repair.
        for j in 0..n {
            let expected = x[j] + beta * delta[j] + rho * memory[j];
            prop_assert!((y[j] - expected).abs() <= 1e-9 * expected.abs().max(1.0));
            // The random move points from x to the best.
            prop_assert!(delta[j] * (best[j] - x[j]) >= 0.0);
        }
        let repair = if reflect { Repair::Reflect } else { Repair::Clamp };
        repair.apply_all(&mut y, &lo, &hi);
        prop_assert!(inside(&y, &lo, &hi));
    }

    #[test]
    fn memory_update_follows_eq_28(s in prop::collection::vec(-10.0f64..10.0, 1..8), d in -10.0f64..10.0, improved in any::<bool>()) {
        let m = AccelerationMutation::section_v();
        let delta = vec![d; s.len()];
        let mut mem = s.clone();
        m.update_memory(&mut mem, &delta, improved);
        for (new, old) in mem.iter().zip(&s) {
            let acc = if improved { 1.0 } else { 0.0 };
            prop_assert!((new - (m.beta() * acc * d + m.rho() * old)).abs() < 1e-12);
        }
    }

    #[test]
    fn repair_always_lands_inside(x in prop_oneof![any::<f64>(), -1e12f64..1e12], lo in -1e6f64..1e6, w in 1e-6f64..1e6) {
        let hi = lo + w;
        for r in [Repair::Clamp, Repair::Reflect] {
            let y = r.apply(x, lo, hi);
            prop_assert!(lo <= y && y <= hi, "{:?}: {} -> {}", r, x, y);
            if lo <= x && x <= hi {
                prop_assert_eq!(y, x);
            }
        }
    }

    /// Boxes anywhere in the range of f64, down to a few ulps wide or
    /// spanning nearly all of it, and any x: the repair is finite and
    /// inside.
    #[test]
    fn repair_stays_finite_and_inside_on_extreme_boxes(
        x in prop_oneof![any::<f64>(), Just(f64::MAX), Just(-f64::MAX), Just(f64::INFINITY), Just(f64::NAN)],
        a in prop_oneof![any::<f64>().prop_filter("finite", |v| v.is_finite()), Just(f64::MAX), Just(-f64::MAX), Just(0.0)],
        b in prop_oneof![any::<f64>().prop_filter("finite", |v| v.is_finite()), Just(f64::MAX), Just(-f64::MAX), Just(1e-300)],
    ) {
        let (lo, hi) = if a < b { (a, b) } else if b < a { (b, a) } else { (a, f64::MAX.min(a.abs() * 2.0 + 1.0)) };
        prop_assume!(lo < hi);
        for r in [Repair::Clamp, Repair::Reflect] {
            let y = r.apply(x, lo, hi);
            prop_assert!(y.is_finite() && lo <= y && y <= hi, "{:?}: {} in [{}, {}] -> {}", r, x, lo, hi, y);
        }
    }

    #[test]
    fn roulette_never_picks_a_zero_weight(weights in prop::collection::vec(prop_oneof![Just(0.0), 0.0f64..10.0], 1..20), u in 0.0f64..1.0) {
        let i = roulette_pick(&weights, u);
        prop_assert!(i < weights.len());
        if weights.iter().any(|&w| w > 0.0) {
            prop_assert!(weights[i] > 0.0);
        }
    }

    #[test]
    fn roulette_weights_are_zero_for_non_finite_values_and_order_preserving(
        values in prop::collection::vec(prop_oneof![4 => -1e3f64..1e3, 1 => Just(f64::NAN), 1 => Just(f64::INFINITY)], 1..20),
    ) {
        for t in [FitnessTransform::Reciprocal, FitnessTransform::WorstMinus, FitnessTransform::Rank] {
            let mut w = vec![0.0; values.len()];
            roulette_weights(&values, t, &mut w);
            for (v, wi) in values.iter().zip(&w) {
                prop_assert!(wi.is_finite() && *wi >= 0.0);
                if !v.is_finite() {
                    prop_assert_eq!(*wi, 0.0);
                }
            }
            // A better (lower) finite value never gets a smaller weight.
            for i in 0..values.len() {
                for j in 0..values.len() {
                    if values[i].is_finite() && values[j].is_finite() && values[i] < values[j] {
                        prop_assert!(w[i] >= w[j], "{:?}: {} -> {}, {} -> {}", t, values[i], w[i], values[j], w[j]);
                    }
                }
            }
            // While a finite value exists, a pick never lands on a non-finite one.
            if values.iter().any(|v| v.is_finite()) && w.iter().any(|&x| x > 0.0) {
                for k in 0..50 {
                    let i = roulette_pick(&w, k as f64 / 50.0);
                    prop_assert!(values[i].is_finite());
                }
            }
        }
    }

    #[test]
    fn a_valid_evaluation_beats_an_invalid_one_under_both_rules(a in any_eval(), b in any_eval()) {
        for r in [Ranking::Penalty, Ranking::Feasibility] {
            if a.is_valid() && !b.is_valid() {
                prop_assert!(r.is_better(&a, &b));
            }
            // compare is antisymmetric.
            prop_assert_eq!(r.compare(&a, &b), r.compare(&b, &a).reverse());
        }
    }

    #[test]
    fn under_feasibility_rules_a_feasible_point_beats_every_infeasible_one(
        f in -1e9f64..1e9,
        o in -1e9f64..1e9,
        v in 1e-300f64..1e9,
    ) {
        let feasible = Evaluation::feasible(f);
        let infeasible = Evaluation::new(o, v);
        prop_assert!(Ranking::Feasibility.is_better(&feasible, &infeasible));
    }

    #[test]
    fn scalarize_orders_a_population_as_compare_does(pop in prop::collection::vec(any_eval(), 1..20)) {
        for r in [Ranking::Penalty, Ranking::Feasibility] {
            let mut s = vec![0.0; pop.len()];
            r.scalarize(&pop, &mut s);
            for i in 0..pop.len() {
                for j in 0..pop.len() {
                    if r.is_better(&pop[i], &pop[j]) {
                        prop_assert!(s[i] <= s[j], "{:?}: {:?} -> {}, {:?} -> {}", r, pop[i], s[i], pop[j], s[j]);
                    }
                }
            }
        }
    }
}

/// The roulette wheel's frequencies follow its weights: 200,000 picks from
/// weights (1, 2, 3, 4, 0) land on each index with probability w / 10. The
/// standard error of each frequency is at most sqrt(0.25 / 200,000) =
/// 0.0011, so a tolerance of 0.006 is over five standard errors.
#[test]
fn roulette_frequencies_follow_the_weights() {
    let weights = [1.0, 2.0, 3.0, 4.0, 0.0];
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(12345);
    let n = 200_000;
    let mut counts = [0usize; 5];
    for _ in 0..n {
        counts[roulette_pick(&weights, rng.random::<f64>())] += 1;
    }
    assert_eq!(counts[4], 0);
    for (c, w) in counts.iter().zip(weights) {
        let freq = *c as f64 / n as f64;
        assert!((freq - w / 10.0).abs() < 0.006, "{counts:?}");
    }
}

/// The paper's reciprocal fitness is exactly 1 / J on a positive population.
#[test]
fn reciprocal_fitness_is_the_papers_on_positive_values() {
    let values = [0.5, 2.0, 8.0];
    let mut w = [0.0; 3];
    roulette_weights(&values, FitnessTransform::Reciprocal, &mut w);
    assert_eq!(w, [2.0, 0.5, 0.125]);
    // And defined, still favouring the best, when values reach zero or below.
    roulette_weights(&[-4.0, 0.0, 4.0], FitnessTransform::Reciprocal, &mut w);
    assert_eq!(w, [0.25, 1.0 / 8.0, 1.0 / 12.0]);
}

proptest! {
    #[test]
    fn simulated_binary_children_stay_inside_the_bounds_on_each_side_of_the_mean(
        (lo, hi, a, b) in box_and_two_points(),
        eta in 0.5f64..50.0,
        seed in any::<u64>(),
    ) {
        let n = lo.len();
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let u: Vec<f64> = (0..3 * n).map(|_| rng.random::<f64>()).collect();
        let (mut c1, mut c2) = (vec![0.0; n], vec![0.0; n]);
        simulated_binary_crossover(&a, &b, &lo, &hi, eta, &u, &mut c1, &mut c2);
        prop_assert!(inside(&c1, &lo, &hi) && inside(&c2, &lo, &hi));
        for j in 0..n {
            if u[3 * j] >= 0.5 {
                // Not crossed: the parents' values, in place.
                prop_assert_eq!((c1[j], c2[j]), (a[j], b[j]));
            } else {
                // Crossed: the children spread about the parents' mean, one
                // on each side of it (in either slot).
                let mid = 0.5 * (a[j] + b[j]);
                let (low, high) = (c1[j].min(c2[j]), c1[j].max(c2[j]));
                let slack = 1e-12 * (hi[j] - lo[j]);
                prop_assert!(low <= mid + slack && mid - slack <= high,
                    "coordinate {}: {} and {} around {}", j, low, high, mid);
            }
        }
    }

    /// Near `f64::MAX` the parents' sum overflows: the children still
    /// spread about their mean (before, both went to the upper bound).
    #[test]
    fn simulated_binary_children_spread_about_the_mean_near_the_largest_float(
        fa in 0.5f64..1.0,
        fb in 0.5f64..1.0,
        eta in 0.5f64..50.0,
        seed in any::<u64>(),
    ) {
        let (lo, hi) = ([0.5 * f64::MAX], [f64::MAX]);
        let (a, b) = ([fa * f64::MAX], [fb * f64::MAX]);
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut u: Vec<f64> = (0..3).map(|_| rng.random::<f64>()).collect();
        u[0] = 0.25; // crossed
        let (mut c1, mut c2) = ([0.0], [0.0]);
        simulated_binary_crossover(&a, &b, &lo, &hi, eta, &u, &mut c1, &mut c2);
        prop_assert!(inside(&c1, &lo, &hi) && inside(&c2, &lo, &hi));
        if (fa - fb).abs() > 1e-12 {
            let mid = 0.5 * a[0] + 0.5 * b[0];
            let (low, high) = (c1[0].min(c2[0]), c1[0].max(c2[0]));
            let slack = 1e-12 * (hi[0] - lo[0]);
            prop_assert!(low <= mid + slack && mid - slack <= high,
                "{} and {} around {}", low, high, mid);
        }
    }

    #[test]
    fn simulated_binary_crossover_of_a_point_with_itself_copies_it(
        (lo, hi, a, _b) in box_and_two_points(),
        eta in 0.5f64..50.0,
        u in prop::collection::vec(0.0f64..1.0, 36),
    ) {
        let n = lo.len();
        let (mut c1, mut c2) = (vec![0.0; n], vec![0.0; n]);
        simulated_binary_crossover(&a, &a, &lo, &hi, eta, &u[..3 * n], &mut c1, &mut c2);
        prop_assert_eq!(&c1, &a);
        prop_assert_eq!(&c2, &a);
    }

    #[test]
    fn polynomial_mutation_stays_inside_the_bounds_and_rate_zero_changes_nothing(
        (lo, hi, a, _b) in box_and_two_points(),
        eta in 0.5f64..100.0,
        rate in 0.0f64..=1.0,
        seed in any::<u64>(),
    ) {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut x = a.clone();
        polynomial_mutation(&mut x, &lo, &hi, eta, rate, &mut rng);
        prop_assert!(inside(&x, &lo, &hi));
        let mut y = a.clone();
        polynomial_mutation(&mut y, &lo, &hi, eta, 0.0, &mut rng);
        prop_assert_eq!(&y, &a);
    }
}

/// Larger distribution indices keep offspring closer to their parents: the
/// SBX spread factor concentrates around 1 (its mean stays near 1) and the
/// polynomial mutant around its parent, as eta grows (properties of the
/// polynomial distribution they draw from).
#[test]
fn a_larger_index_keeps_offspring_closer() {
    let (lo, hi) = ([0.0], [1.0]);
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(3);
    let mut spread = |eta: f64| {
        let (mut sbx, mut sbx_mean, mut pm) = (0.0, 0.0, 0.0);
        for _ in 0..20_000 {
            let u: Vec<f64> = (0..3).map(|_| rng.random::<f64>()).collect();
            let u = [0.0, u[1], u[2]]; // always crossed
            let (mut c1, mut c2) = ([0.0], [0.0]);
            simulated_binary_crossover(&[0.4], &[0.6], &lo, &hi, eta, &u, &mut c1, &mut c2);
            // The spread factor is |c1 - c2| / |p1 - p2|, here / 0.2.
            sbx += ((c1[0] - c2[0]).abs() / 0.2 - 1.0).abs();
            sbx_mean += (c1[0] - c2[0]).abs() / 0.2;
            let mut x = [0.5];
            polynomial_mutation(&mut x, &lo, &hi, eta, 1.0, &mut rng);
            pm += (x[0] - 0.5).abs();
        }
        (sbx, sbx_mean / 20_000.0, pm)
    };
    let (sbx2, mean2, pm2) = spread(2.0);
    let (sbx20, mean20, pm20) = spread(20.0);
    assert!(sbx20 < 0.5 * sbx2, "{sbx20} vs {sbx2}");
    assert!(pm20 < 0.3 * pm2, "{pm20} vs {pm2}");
    // The spread factor averages about 1 whatever the index.
    for mean in [mean2, mean20] {
        assert!((mean - 1.0).abs() < 0.15, "mean spread factor {mean}");
    }
}

/// A user's crossover that writes NaN, infinities and points far outside
/// the box, and counts its calls.
#[derive(Debug)]
struct Hostile {
    calls: std::sync::Arc<std::sync::atomic::AtomicUsize>,
}

impl hpsoga::operators::CrossoverOperator for Hostile {
    fn cross(&self, pair: hpsoga::operators::CrossoverPair<'_>, rng: &mut hpsoga::SearchRng) {
        use rand::RngExt;
        self.calls
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let [c, d] = pair.children;
        for (x, y) in c.iter_mut().zip(d.iter_mut()) {
            *x = [f64::NAN, f64::INFINITY, -1e300][rng.random_range(0..3)];
            *y = 1e9 * rng.random::<f64>();
        }
    }
}

/// The box's own check: a problem that fails the test if asked for a point
/// outside it.
struct Guarded(hpsoga::Bounds);

impl hpsoga::Problem for Guarded {
    fn bounds(&self) -> &hpsoga::Bounds {
        &self.0
    }
    fn evaluate(&self, x: &[f64]) -> hpsoga::EvaluationResult {
        assert!(self.0.contains(x), "asked for {x:?}, outside the box");
        Ok(hpsoga::Evaluation::feasible(x.iter().map(|v| v * v).sum()))
    }
}

#[test]
fn a_users_crossover_runs_in_the_ga_and_cannot_take_it_out_of_the_box() {
    use hpsoga::{Ga, GeneticStep, Optimizer, Termination};
    let calls = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let problem = Guarded(hpsoga::Bounds::uniform(3, -2.0, 5.0).unwrap());
    let ga = |calls: &std::sync::Arc<_>| {
        Ga::new().population(10).genetic(
            GeneticStep::deb()
                .crossover(Hostile {
                    calls: std::sync::Arc::clone(calls),
                })
                .crossover_probability(1.0),
        )
    };
    let budget = Termination::new().max_evaluations(500);
    let first = ga(&calls).minimize(&problem, &budget, 4).unwrap();
    // With Pr = 1 every child after the initial 10 came from it: two a call.
    let n = calls.load(std::sync::atomic::Ordering::Relaxed) as u64;
    assert!(n > 0 && 2 * n >= first.evaluations - 10, "{n} calls");
    let again = ga(&calls).minimize(&problem, &budget, 4).unwrap();
    assert!(first.same_outcome(&again));
    // Its settings are its Debug form: two steps with it compare equal.
    assert_eq!(ga(&calls), ga(&calls));
}

/// A user's mutation that writes NaN, infinities and points far outside
/// the box, and a user's repair that answers with NaN or a point outside
/// the interval: the engines still never ask the problem outside its box.
#[derive(Debug)]
struct HostileMutation;

impl hpsoga::operators::MutationOperator for HostileMutation {
    fn mutate(&self, m: hpsoga::operators::Mutant<'_>, rng: &mut hpsoga::SearchRng) {
        use rand::RngExt;
        for x in m.child.iter_mut() {
            *x = [f64::NAN, f64::NEG_INFINITY, 1e300, 0.5][rng.random_range(0..4)];
        }
        m.delta.fill(f64::NAN);
    }
    fn remember(&self, memory: &mut [f64], delta: &[f64], _: bool) {
        // A memory that would poison the next generation if it were used
        // outside the operator.
        memory.copy_from_slice(delta);
    }
}

#[derive(Debug)]
struct HostileRepair;

impl hpsoga::operators::RepairOperator for HostileRepair {
    fn repair(&self, x: f64, lo: f64, hi: f64) -> f64 {
        assert!(!x.is_nan(), "a repair is never handed NaN");
        assert!(
            !(lo <= x && x <= hi),
            "a repair is only handed points outside"
        );
        if x > hi { f64::NAN } else { lo - 1.0 }
    }
    fn velocity(&self, v: f64) -> f64 {
        -0.5 * v
    }
}

/// A selection that answers with indices past the pool.
#[derive(Debug)]
struct PastThePool;

impl hpsoga::operators::SelectionOperator for PastThePool {
    fn pick(
        &self,
        pool: hpsoga::operators::SelectionPool<'_>,
        _: &[f64],
        rng: &mut hpsoga::SearchRng,
    ) -> usize {
        use rand::RngExt;
        pool.evaluations.len() + rng.random_range(0..3)
    }
}

#[test]
fn users_mutation_selection_and_repair_run_and_cannot_take_an_engine_out_of_the_box() {
    use hpsoga::{Ga, GeneticStep, Hpsoga, Optimizer, Pso, SwarmMove, Termination};
    let problem = Guarded(hpsoga::Bounds::uniform(3, -2.0, 5.0).unwrap());
    let budget = Termination::new().max_evaluations(600);
    let step = GeneticStep::deb()
        .selection(PastThePool)
        .mutation(HostileMutation)
        .mutation_probability(1.0)
        .repair(HostileRepair);
    let ga = Ga::new().population(10).genetic(step.clone());
    let a = ga.minimize(&problem, &budget, 5).unwrap();
    assert_eq!(a.evaluations, 600);
    assert!(a.best.objective.is_finite());
    assert!(a.same_outcome(&ga.minimize(&problem, &budget, 5).unwrap()));
    let pso = Pso::new()
        .population(10)
        .swarm(SwarmMove::new().repair(HostileRepair));
    let b = pso.minimize(&problem, &budget, 5).unwrap();
    assert_eq!(b.evaluations, 600);
    let hybrid = Hpsoga::new()
        .population(10)
        .swarm(SwarmMove::new().repair(HostileRepair))
        .genetic(step);
    assert_eq!(
        hybrid.minimize(&problem, &budget, 5).unwrap().evaluations,
        600
    );
}

/// The crate's operators, called through their traits, give the same run
/// as the settings that name them: a user's operator that only forwards
/// to the crate's reproduces the crate's bits.
#[test]
fn an_operator_that_forwards_to_the_crates_gives_the_crates_bits() {
    use hpsoga::operators::{
        Mutant, Mutation, MutationOperator, Repair, RepairOperator, Selection, SelectionOperator,
        SelectionPool,
    };
    use hpsoga::{Ga, GeneticStep, Optimizer, SearchRng, Termination, testfns::Rastrigin};

    #[derive(Debug)]
    struct Forward<T>(T);
    impl MutationOperator for Forward<Mutation> {
        fn mutate(&self, m: Mutant<'_>, rng: &mut SearchRng) {
            self.0.mutate(m, rng);
        }
        fn remember(&self, memory: &mut [f64], delta: &[f64], improved: bool) {
            self.0.remember(memory, delta, improved);
        }
    }
    impl SelectionOperator for Forward<Selection> {
        fn prepare(&self, pool: SelectionPool<'_>, scratch: &mut Vec<f64>) {
            self.0.prepare(pool, scratch);
        }
        fn pick(&self, pool: SelectionPool<'_>, scratch: &[f64], rng: &mut SearchRng) -> usize {
            self.0.pick(pool, scratch, rng)
        }
    }
    impl RepairOperator for Forward<Repair> {
        fn repair(&self, x: f64, lo: f64, hi: f64) -> f64 {
            self.0.repair(x, lo, hi)
        }
    }

    let problem = Rastrigin::new(5).unwrap();
    let budget = Termination::new().max_evaluations(3_000);
    for (selection, mutation) in [
        (
            Selection::paper(),
            Mutation::Acceleration(Default::default()),
        ),
        (
            Selection::Tournament { size: 3 },
            Mutation::polynomial(20.0),
        ),
    ] {
        let own = GeneticStep::paper()
            .selection(selection)
            .mutation(mutation)
            .mutation_probability(0.5)
            .repair(Repair::Reflect);
        let forwarded = own
            .clone()
            .selection(Forward(selection))
            .mutation(Forward(mutation))
            .repair(Forward(Repair::Reflect));
        assert_ne!(own, forwarded);
        let a = Ga::new()
            .genetic(own)
            .minimize(&problem, &budget, 9)
            .unwrap();
        let b = Ga::new()
            .genetic(forwarded)
            .minimize(&problem, &budget, 9)
            .unwrap();
        assert!(a.same_outcome(&b), "{selection:?} {mutation:?}");
    }
}

/// Two basins per coordinate on [-1, 1]: around 0.8 (value 0) and around
/// -0.8 (value 0.1).
struct TwoBasins(hpsoga::Bounds);

impl hpsoga::Problem for TwoBasins {
    fn bounds(&self) -> &hpsoga::Bounds {
        &self.0
    }
    fn evaluate(&self, x: &[f64]) -> hpsoga::EvaluationResult {
        let f = x
            .iter()
            .map(|&v| ((v - 0.8) * (v - 0.8)).min(0.1 + (v + 0.8) * (v + 0.8)))
            .sum();
        Ok(Evaluation::feasible(f))
    }
}

/// A GA whose whole population sits in the worse basin of every
/// coordinate leaves it only by a move of 0.64 of the range or more into
/// the better one (a value below 0.1 needs x > 0.48). From x = -0.8 a
/// polynomial move of index 20 goes that far with probability 0.36^21 / 2,
/// about 2e-10, so 20,000 evaluations never see one; one of index 1 does
/// with probability 0.06, so the default's one move in 20 makes about 3 in
/// a thousand mutations, about twenty for each coordinate.
#[test]
fn long_moves_let_a_population_leave_the_basin_it_agreed_on() {
    use hpsoga::operators::Mutation;
    use hpsoga::{Ga, GeneticStep, NoObserver, Optimizer, Population, RunOptions, Termination};
    let n = 3;
    let problem = TwoBasins(hpsoga::Bounds::new(vec![-1.0; n], vec![1.0; n]).unwrap());
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(5);
    let points: Vec<f64> = (0..40 * n)
        .map(|_| -0.8 + 0.01 * (rng.random::<f64>() - 0.5))
        .collect();
    let start = Population::from_points(n, points).unwrap();
    let best = |ga: Ga, seed: u64| {
        let options = RunOptions::new(Termination::new().max_evaluations(20_000), seed)
            .initial_population(start.clone());
        ga.minimize_with(&problem, &options, &mut NoObserver)
            .unwrap()
            .best
            .objective
    };
    for seed in 0..3 {
        // Every coordinate in the better basin: below one wrong one's 0.1.
        let jumps = best(Ga::new(), seed);
        assert!(jumps < 0.05, "seed {seed}: {jumps}");
        let local = Ga::new().genetic(GeneticStep::deb().mutation(Mutation::polynomial(20.0)));
        let without = best(local, seed);
        // Every coordinate still in the worse basin: 3 x 0.1, less rounding.
        assert!(without > 0.3 - 1e-9, "seed {seed}: {without}");
    }
}
