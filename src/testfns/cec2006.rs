//! The classic constrained test problems g01 to g13 (Runarsson and Yao
//! 2000), as the CEC 2006 competition defines them (Liang et al.,
//! "Problem definitions and evaluation criteria for the CEC 2006 special
//! session on constrained real-parameter optimization", 2006).

use std::f64::consts::PI;

use crate::constraints::{ConstrainedProblem, VectorConstrained};
use crate::error::{Error, Result};
use crate::problem::{Bounds, ConstraintCounts, EvaluationFailure};

/// One of the problems g01 to g13 of the CEC 2006 constrained suite: its
/// box, inequality constraints `g_i(x) <= 0` and equality constraints
/// `h_j(x) = 0`, best known value and a point attaining it (both from the
/// CEC 2006 report).
///
/// As in the competition, an equality counts as held within 1e-4 (the
/// tolerance of [`ViolationMeasure`](crate::ViolationMeasure)'s default),
/// so the best known values of g03, g05, g11 and g13 lie slightly below
/// those of the exact equalities. [`Cec2006::problem`] gives the problem
/// with that measure, ready for any engine.
///
/// | problem | D | inequalities | equalities | best known |
/// |---|---|---|---|---|
/// | g01 | 13 | 9 | 0 | -15 |
/// | g02 | 20 | 2 | 0 | -0.8036191042 |
/// | g03 | 10 | 0 | 1 | -1.0005001 |
/// | g04 | 5 | 6 | 0 | -30665.53867178 |
/// | g05 | 4 | 2 | 3 | 5126.4967140071 |
/// | g06 | 2 | 2 | 0 | -6961.8138755802 |
/// | g07 | 10 | 8 | 0 | 24.3062090682 |
/// | g08 | 2 | 2 | 0 | -0.0958250414 |
/// | g09 | 7 | 4 | 0 | 680.6300573744 |
/// | g10 | 8 | 6 | 0 | 7049.2480205287 |
/// | g11 | 2 | 0 | 1 | 0.7499 |
/// | g12 | 3 | 1 | 0 | -1 |
/// | g13 | 5 | 0 | 3 | 0.0539415140 |
///
/// ```
/// use hpsoga::testfns::Cec2006;
/// use hpsoga::{Problem, Termination, Optimizer, Lshade};
///
/// let g06 = Cec2006::new(6)?;
/// assert_eq!(g06.name(), "g06");
/// let problem = Cec2006::problem(6)?;
/// let at_best = problem.evaluate(&g06.best_known_point())?;
/// assert!(at_best.is_feasible());
/// assert!((at_best.objective - g06.best_known()).abs() < 1e-6);
/// let report = Lshade::new(2).minimize(&problem, &Termination::new().max_evaluations(20_000), 1)?;
/// assert!(report.best.is_feasible());
/// assert!(report.best.objective - g06.best_known() < 1e-4 * g06.best_known().abs());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Cec2006 {
    number: usize,
    bounds: Bounds,
}

/// The number of problems: g01 to g13.
const COUNT: usize = 13;

impl Cec2006 {
    /// Problem g`number`, for `number` in 1 to 13.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming any other number.
    pub fn new(number: usize) -> Result<Self> {
        let (lower, upper): (Vec<f64>, Vec<f64>) = match number {
            1 => (0..13)
                .map(|i| (0.0, if (9..12).contains(&i) { 100.0 } else { 1.0 }))
                .unzip(),
            2 => (vec![0.0; 20], vec![10.0; 20]),
            3 => (vec![0.0; 10], vec![1.0; 10]),
            4 => (
                vec![78.0, 33.0, 27.0, 27.0, 27.0],
                vec![102.0, 45.0, 45.0, 45.0, 45.0],
            ),
            5 => (
                vec![0.0, 0.0, -0.55, -0.55],
                vec![1200.0, 1200.0, 0.55, 0.55],
            ),
            6 => (vec![13.0, 0.0], vec![100.0, 100.0]),
            7 => (vec![-10.0; 10], vec![10.0; 10]),
            8 => (vec![0.0; 2], vec![10.0; 2]),
            9 => (vec![-10.0; 7], vec![10.0; 7]),
            10 => (
                vec![100.0, 1000.0, 1000.0, 10.0, 10.0, 10.0, 10.0, 10.0],
                vec![
                    10000.0, 10000.0, 10000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0,
                ],
            ),
            11 => (vec![-1.0; 2], vec![1.0; 2]),
            12 => (vec![0.0; 3], vec![10.0; 3]),
            13 => (
                vec![-2.3, -2.3, -3.2, -3.2, -3.2],
                vec![2.3, 2.3, 3.2, 3.2, 3.2],
            ),
            _ => {
                return Err(Error::setting(
                    "CEC 2006 problem",
                    number,
                    "a number from 1 to 13 (g01 to g13)",
                ));
            }
        };
        Ok(Cec2006 {
            number,
            bounds: Bounds::new(lower, upper)?,
        })
    }

    /// All thirteen, g01 first.
    ///
    /// ```
    /// assert_eq!(hpsoga::testfns::Cec2006::all().len(), 13);
    /// ```
    pub fn all() -> Vec<Cec2006> {
        (1..=COUNT).filter_map(|n| Cec2006::new(n).ok()).collect()
    }

    /// Problem g`number` as a [`Problem`](crate::Problem): its violation is
    /// the sum of positive parts, equalities within 1e-4.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn problem(number: usize) -> Result<VectorConstrained<Cec2006>> {
        VectorConstrained::new(Cec2006::new(number)?)
    }

    /// Which problem: 1 for g01.
    pub fn number(&self) -> usize {
        self.number
    }

    /// "g01" to "g13".
    pub fn name(&self) -> String {
        format!("g{:02}", self.number)
    }

    /// The best known value (CEC 2006 report).
    pub fn best_known(&self) -> f64 {
        BEST[self.number - 1].0
    }

    /// A point attaining [`best_known`](Self::best_known) (CEC 2006
    /// report).
    pub fn best_known_point(&self) -> Vec<f64> {
        BEST[self.number - 1].1.to_vec()
    }
}

/// The best known value and point of each problem.
const BEST: [(f64, &[f64]); COUNT] = [
    (
        -15.0,
        &[
            1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 3.0, 3.0, 3.0, 1.0,
        ],
    ),
    (
        -0.8036191042,
        &[
            3.16246061572185,
            3.12833142812967,
            3.09479212988791,
            3.06145059523469,
            3.02792915885555,
            2.9938260670173,
            2.95866871765285,
            2.9218422731245,
            0.49482511456933,
            0.4883571100549,
            0.48231642711865,
            0.47664475092742,
            0.47129550835493,
            0.46623099264167,
            0.46142004984199,
            0.45683664767217,
            0.45245876903267,
            0.44826762241853,
            0.4442470095876,
            0.44038285956317,
        ],
    ),
    (
        -1.0005001000,
        &[
            0.3162435764728307,
            0.31624357741433834,
            0.3162435780123459,
            0.3162435756640179,
            0.31624357820552607,
            0.3162435773885507,
            0.3162435754729495,
            0.31624357716488394,
            0.3162435781559203,
            0.3162435761473749,
        ],
    ),
    (
        -30665.538671783,
        &[78.0, 33.0, 29.9952560256816, 45.0, 36.77581290578821],
    ),
    (
        5126.4967140071,
        &[
            679.9451482970287,
            1026.066976000047,
            0.11887636909441043,
            -0.39623348521517826,
        ],
    ),
    (-6961.8138755802, &[14.095, 0.8429607892154796]),
    (
        24.3062090682,
        &[
            2.17199634142692,
            2.3636830416034,
            8.77392573913157,
            5.09598443745173,
            0.990654756560493,
            1.43057392853463,
            1.32164415364306,
            9.82872576524495,
            8.2800915887356,
            8.3759266477347,
        ],
    ),
    (-0.0958250414, &[1.227971352607526, 4.245373366122749]),
    (
        680.6300573744,
        &[
            2.3304993514740517,
            1.951372368471146,
            -0.4775413995106158,
            4.365726249236259,
            -0.624486959100389,
            1.0381309941096217,
            1.594226678067152,
        ],
    ),
    (
        7049.2480205287,
        &[
            579.3066850179796,
            1359.970678079356,
            5109.970657431333,
            182.01769963061534,
            295.6011737027468,
            217.98230036938463,
            286.4165259278685,
            395.60117370274673,
        ],
    ),
    (0.7499, &[-0.7070360700371706, 0.5000000043336068]),
    (-1.0, &[5.0, 5.0, 5.0]),
    (
        0.0539415140,
        &[
            -1.71714224003,
            1.59572124049468,
            1.8272502406271,
            -0.763659881912867,
            -0.76365986736498,
        ],
    ),
];

impl ConstrainedProblem for Cec2006 {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    fn constraint_counts(&self) -> ConstraintCounts {
        let (inequality, equality) = match self.number {
            1 => (9, 0),
            2 => (2, 0),
            3 => (0, 1),
            4 => (6, 0),
            5 => (2, 3),
            7 => (8, 0),
            9 => (4, 0),
            10 => (6, 0),
            11 => (0, 1),
            12 => (1, 0),
            13 => (0, 3),
            _ => (2, 0),
        };
        ConstraintCounts::new(inequality, equality)
    }

    fn objective_and_constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
        h: &mut [f64],
    ) -> std::result::Result<f64, EvaluationFailure> {
        Ok(match self.number {
            1 => g01(x, g),
            2 => g02(x, g),
            3 => g03(x, h),
            4 => g04(x, g),
            5 => g05(x, g, h),
            6 => g06(x, g),
            7 => g07(x, g),
            8 => g08(x, g),
            9 => g09(x, g),
            10 => g10(x, g),
            11 => {
                h[0] = x[1] - x[0] * x[0];
                x[0] * x[0] + (x[1] - 1.0).powi(2)
            }
            12 => g12(x, g),
            _ => g13(x, h),
        })
    }

    fn fingerprint(&self) -> Option<crate::Fingerprint> {
        Some(crate::Fingerprint::new("CEC 2006").with_u64s("problem", &[self.number as u64]))
    }
}

fn g01(x: &[f64], g: &mut [f64]) -> f64 {
    g[0] = 2.0 * x[0] + 2.0 * x[1] + x[9] + x[10] - 10.0;
    g[1] = 2.0 * x[0] + 2.0 * x[2] + x[9] + x[11] - 10.0;
    g[2] = 2.0 * x[1] + 2.0 * x[2] + x[10] + x[11] - 10.0;
    g[3] = -8.0 * x[0] + x[9];
    g[4] = -8.0 * x[1] + x[10];
    g[5] = -8.0 * x[2] + x[11];
    g[6] = -2.0 * x[3] - x[4] + x[9];
    g[7] = -2.0 * x[5] - x[6] + x[10];
    g[8] = -2.0 * x[7] - x[8] + x[11];
    let first: f64 = x[..4].iter().map(|v| 5.0 * v - 5.0 * v * v).sum();
    first - x[4..].iter().sum::<f64>()
}

fn g02(x: &[f64], g: &mut [f64]) -> f64 {
    let n = x.len() as f64;
    let quartics: f64 = x.iter().map(|v| v.cos().powi(4)).sum();
    let squares: f64 = x.iter().map(|v| v.cos().powi(2)).product();
    let weighted: f64 = x
        .iter()
        .enumerate()
        .map(|(i, v)| (i + 1) as f64 * v * v)
        .sum();
    g[0] = 0.75 - x.iter().product::<f64>();
    g[1] = x.iter().sum::<f64>() - 7.5 * n;
    -((quartics - 2.0 * squares) / weighted.sqrt()).abs()
}

fn g03(x: &[f64], h: &mut [f64]) -> f64 {
    let n = x.len() as f64;
    h[0] = x.iter().map(|v| v * v).sum::<f64>() - 1.0;
    -n.sqrt().powf(n) * x.iter().product::<f64>()
}

fn g04(x: &[f64], g: &mut [f64]) -> f64 {
    let u = 85.334407 + 0.0056858 * x[1] * x[4] + 0.0006262 * x[0] * x[3] - 0.0022053 * x[2] * x[4];
    let v = 80.51249 + 0.0071317 * x[1] * x[4] + 0.0029955 * x[0] * x[1] + 0.0021813 * x[2] * x[2];
    let w = 9.300961 + 0.0047026 * x[2] * x[4] + 0.0012547 * x[0] * x[2] + 0.0019085 * x[2] * x[3];
    g[0] = u - 92.0;
    g[1] = -u;
    g[2] = v - 110.0;
    g[3] = -v + 90.0;
    g[4] = w - 25.0;
    g[5] = -w + 20.0;
    5.3578547 * x[2] * x[2] + 0.8356891 * x[0] * x[4] + 37.293239 * x[0] - 40792.141
}

fn g05(x: &[f64], g: &mut [f64], h: &mut [f64]) -> f64 {
    g[0] = -x[3] + x[2] - 0.55;
    g[1] = -x[2] + x[3] - 0.55;
    h[0] = 1000.0 * (-x[2] - 0.25).sin() + 1000.0 * (-x[3] - 0.25).sin() + 894.8 - x[0];
    h[1] = 1000.0 * (x[2] - 0.25).sin() + 1000.0 * (x[2] - x[3] - 0.25).sin() + 894.8 - x[1];
    h[2] = 1000.0 * (x[3] - 0.25).sin() + 1000.0 * (x[3] - x[2] - 0.25).sin() + 1294.8;
    3.0 * x[0] + 0.000001 * x[0].powi(3) + 2.0 * x[1] + (0.000002 / 3.0) * x[1].powi(3)
}

fn g06(x: &[f64], g: &mut [f64]) -> f64 {
    g[0] = -(x[0] - 5.0).powi(2) - (x[1] - 5.0).powi(2) + 100.0;
    g[1] = (x[0] - 6.0).powi(2) + (x[1] - 5.0).powi(2) - 82.81;
    (x[0] - 10.0).powi(3) + (x[1] - 20.0).powi(3)
}

fn g07(x: &[f64], g: &mut [f64]) -> f64 {
    g[0] = -105.0 + 4.0 * x[0] + 5.0 * x[1] - 3.0 * x[6] + 9.0 * x[7];
    g[1] = 10.0 * x[0] - 8.0 * x[1] - 17.0 * x[6] + 2.0 * x[7];
    g[2] = -8.0 * x[0] + 2.0 * x[1] + 5.0 * x[8] - 2.0 * x[9] - 12.0;
    g[3] = 3.0 * (x[0] - 2.0).powi(2) + 4.0 * (x[1] - 3.0).powi(2) + 2.0 * x[2] * x[2]
        - 7.0 * x[3]
        - 120.0;
    g[4] = 5.0 * x[0] * x[0] + 8.0 * x[1] + (x[2] - 6.0).powi(2) - 2.0 * x[3] - 40.0;
    g[5] = x[0] * x[0] + 2.0 * (x[1] - 2.0).powi(2) - 2.0 * x[0] * x[1] + 14.0 * x[4] - 6.0 * x[5];
    g[6] =
        0.5 * (x[0] - 8.0).powi(2) + 2.0 * (x[1] - 4.0).powi(2) + 3.0 * x[4] * x[4] - x[5] - 30.0;
    g[7] = -3.0 * x[0] + 6.0 * x[1] + 12.0 * (x[8] - 8.0).powi(2) - 7.0 * x[9];
    x[0] * x[0] + x[1] * x[1] + x[0] * x[1] - 14.0 * x[0] - 16.0 * x[1]
        + (x[2] - 10.0).powi(2)
        + 4.0 * (x[3] - 5.0).powi(2)
        + (x[4] - 3.0).powi(2)
        + 2.0 * (x[5] - 1.0).powi(2)
        + 5.0 * x[6] * x[6]
        + 7.0 * (x[7] - 11.0).powi(2)
        + 2.0 * (x[8] - 10.0).powi(2)
        + (x[9] - 7.0).powi(2)
        + 45.0
}

fn g08(x: &[f64], g: &mut [f64]) -> f64 {
    g[0] = x[0] * x[0] - x[1] + 1.0;
    g[1] = 1.0 - x[0] + (x[1] - 4.0).powi(2);
    -(2.0 * PI * x[0]).sin().powi(3) * (2.0 * PI * x[1]).sin() / (x[0].powi(3) * (x[0] + x[1]))
}

fn g09(x: &[f64], g: &mut [f64]) -> f64 {
    g[0] = -127.0 + 2.0 * x[0] * x[0] + 3.0 * x[1].powi(4) + x[2] + 4.0 * x[3] * x[3] + 5.0 * x[4];
    g[1] = -282.0 + 7.0 * x[0] + 3.0 * x[1] + 10.0 * x[2] * x[2] + x[3] - x[4];
    g[2] = -196.0 + 23.0 * x[0] + x[1] * x[1] + 6.0 * x[5] * x[5] - 8.0 * x[6];
    g[3] = 4.0 * x[0] * x[0] + x[1] * x[1] - 3.0 * x[0] * x[1] + 2.0 * x[2] * x[2] + 5.0 * x[5]
        - 11.0 * x[6];
    (x[0] - 10.0).powi(2)
        + 5.0 * (x[1] - 12.0).powi(2)
        + x[2].powi(4)
        + 3.0 * (x[3] - 11.0).powi(2)
        + 10.0 * x[4].powi(6)
        + 7.0 * x[5] * x[5]
        + x[6].powi(4)
        - 4.0 * x[5] * x[6]
        - 10.0 * x[5]
        - 8.0 * x[6]
}

fn g10(x: &[f64], g: &mut [f64]) -> f64 {
    g[0] = -1.0 + 0.0025 * (x[3] + x[5]);
    g[1] = -1.0 + 0.0025 * (x[4] + x[6] - x[3]);
    g[2] = -1.0 + 0.01 * (x[7] - x[4]);
    g[3] = -x[0] * x[5] + 833.33252 * x[3] + 100.0 * x[0] - 83333.333;
    g[4] = -x[1] * x[6] + 1250.0 * x[4] + x[1] * x[3] - 1250.0 * x[3];
    g[5] = -x[2] * x[7] + 1250000.0 + x[2] * x[4] - 2500.0 * x[4];
    x[0] + x[1] + x[2]
}

/// 729 disjoint balls of radius 0.25 centred on the points of
/// {1, ..., 9}^3: the point must lie in one of them.
fn g12(x: &[f64], g: &mut [f64]) -> f64 {
    // The nearest centre is the nearest whole number in 1 to 9 in each
    // coordinate, so the minimum over the 729 balls is found directly.
    let nearest = |v: f64| (v.round().clamp(1.0, 9.0) - v).powi(2);
    g[0] = nearest(x[0]) + nearest(x[1]) + nearest(x[2]) - 0.0625;
    -(100.0 - (x[0] - 5.0).powi(2) - (x[1] - 5.0).powi(2) - (x[2] - 5.0).powi(2)) / 100.0
}

fn g13(x: &[f64], h: &mut [f64]) -> f64 {
    h[0] = x.iter().map(|v| v * v).sum::<f64>() - 10.0;
    h[1] = x[1] * x[2] - 5.0 * x[3] * x[4];
    h[2] = x[0].powi(3) + x[1].powi(3) + 1.0;
    (x[0] * x[1] * x[2] * x[3] * x[4]).exp()
}
