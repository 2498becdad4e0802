//! Which islands send migrants to which: the [`MigrationGraph`] trait an
//! archipelago asks, and [`MigrationTopology`], the crate's three (a ring,
//! everyone to everyone, a seeded random regular graph) as values of it.

use std::any::Any;
use std::fmt;

use rand::{RngExt, SeedableRng};

use crate::engine::SearchRng;
use crate::error::{Error, Result};
use crate::slot::{Recorded, Slot};

/// Most islands an archipelago may have. Every island's record travels to
/// every rank at each migration, so the exchange grows as the number of
/// islands; 4096 islands of the reference scenario's 151 coordinates and
/// 2 migrants exchange about 15 MB per migration.
pub const MAX_ISLANDS: usize = 4096;

/// Along which links migrants travel.
///
/// ```
/// use hpsoga::islands::MigrationTopology;
///
/// // A ring: island i sends to island i + 1, the last to the first.
/// let ring = MigrationTopology::Ring.senders(4, 0)?;
/// assert_eq!(ring, vec![vec![3], vec![0], vec![1], vec![2]]);
/// // Everyone to everyone.
/// assert_eq!(MigrationTopology::Full.senders(3, 0)?[1], vec![0, 2]);
/// // A random 3-regular graph on 8 islands, the same for the same seed.
/// let graph = MigrationTopology::RandomRegular { degree: 3 };
/// let a = graph.senders(8, 42)?;
/// assert!(a.iter().all(|s| s.len() == 3));
/// assert_eq!(a, graph.senders(8, 42)?);
/// // A perfect matching leaves islands cut off: refused.
/// assert!(MigrationTopology::RandomRegular { degree: 1 }.senders(8, 42).is_err());
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum MigrationTopology {
    /// A one-way ring: island `i` sends to island `i + 1`, the last to the
    /// first. The slowest spread of good points (K - 1 migrations to
    /// cross the ring), which keeps the islands diverse longest.
    #[default]
    Ring,
    /// Every island sends to every other: the fastest spread, and the
    /// islands soon search the same basin.
    Full,
    /// An undirected graph in which every island has `degree` neighbours,
    /// drawn from the archipelago's seed (a circulant graph mixed by random
    /// degree-preserving edge swaps, the standard Markov chain whose
    /// stationary law is uniform over regular graphs, kept only if
    /// connected); migrants travel both ways along each link.
    RandomRegular {
        /// Neighbours of each island: at least 1, below the number of
        /// islands, and with the number of islands not both odd.
        degree: usize,
    },
}

/// Rounds of edge swaps before a random regular graph that stays cut in
/// pieces is given up on. A connected one is almost certain after one
/// round for a degree of 3 or more; a degree of 2 (a ring of rings) may
/// take a few.
const MAX_SWAP_ROUNDS: usize = 100;

impl MigrationTopology {
    /// For each of `islands` islands, the islands it receives migrants
    /// from, in increasing order. `seed` draws the random regular graph;
    /// the other topologies do not use it. One island has no sender.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for no island or more than
    /// [`MAX_ISLANDS`], a degree of 0 or not below the number of islands, a
    /// degree and a number of islands both odd (no such graph exists),
    /// and a graph that leaves an island cut off from the others (a degree
    /// of 1 on more than two islands, or still cut in pieces after
    /// 100 rounds of random swaps).
    pub fn senders(&self, islands: usize, seed: u64) -> Result<Vec<Vec<usize>>> {
        if islands == 0 || islands > MAX_ISLANDS {
            return Err(Error::setting(
                "islands",
                islands,
                "1 to MAX_ISLANDS (4096) islands",
            ));
        }
        if islands == 1 {
            return Ok(vec![Vec::new()]);
        }
        Ok(match *self {
            MigrationTopology::Ring => (0..islands)
                .map(|i| vec![(i + islands - 1) % islands])
                .collect(),
            MigrationTopology::Full => (0..islands)
                .map(|i| (0..islands).filter(|&j| j != i).collect())
                .collect(),
            MigrationTopology::RandomRegular { degree } => random_regular(islands, degree, seed)?,
        })
    }
}

/// A migration topology: for each island, the islands it receives
/// migrants from.
///
/// [`MigrationTopology`] is the crate's three; a topology of one's own is
/// a type implementing this trait, handed to
/// [`Archipelago::new`](super::Archipelago::new), which checks what it
/// returns: one list per island, each of other islands, none twice. It
/// is asked once, when the archipelago is built, with a seed derived from
/// the run's.
///
/// ```
/// use hpsoga::islands::{Archipelago, Migration, MigrationGraph};
/// use hpsoga::{Pso, RunOptions, Termination};
///
/// /// A star: island 0 hears from every island, every island from 0.
/// #[derive(Debug)]
/// struct Star;
///
/// impl MigrationGraph for Star {
///     fn senders(&self, islands: usize, _seed: u64) -> hpsoga::Result<Vec<Vec<usize>>> {
///         Ok((0..islands)
///             .map(|i| if i == 0 { (1..islands).collect() } else { vec![0] })
///             .collect())
///     }
/// }
///
/// let options = RunOptions::new(Termination::new().max_iterations(20), 1);
/// let islands = Archipelago::new(vec![Pso::new().population(8); 4], Star, Migration::new(5, 1)?, options)?;
/// assert_eq!(islands.senders()[0], vec![1, 2, 3]);
/// assert_eq!(islands.senders()[2], vec![0]);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait MigrationGraph: Any + fmt::Debug + Send + Sync {
    /// For each of `islands` islands, the islands it receives migrants
    /// from. `seed` is for a topology that draws.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] when the topology cannot be built on
    /// that many islands.
    fn senders(&self, islands: usize, seed: u64) -> Result<Vec<Vec<usize>>>;

    /// What identifies the topology (in a checkpoint, in a comparison of
    /// two archipelagos); the `Debug` form by default.
    fn description(&self) -> String {
        format!("{self:?}")
    }
}

impl MigrationGraph for MigrationTopology {
    fn senders(&self, islands: usize, seed: u64) -> Result<Vec<Vec<usize>>> {
        MigrationTopology::senders(self, islands, seed)
    }
}

crate::slot::family!(
    TopologyFamily,
    dyn MigrationGraph,
    MigrationTopology,
    "topology"
);

/// The topology an archipelago holds.
pub(crate) type TopologyBox = Slot<TopologyFamily>;

/// A topology read back from a file cannot be asked for its graph (an
/// archipelago read from a file keeps the graph it was built with).
impl MigrationGraph for Recorded {
    fn senders(&self, _: usize, _: u64) -> Result<Vec<Vec<usize>>> {
        Err(self.refusal())
    }
    fn description(&self) -> String {
        self.description.clone()
    }
}

/// The senders `topology` gives `islands` islands, checked: one list per
/// island, each of other islands below `islands`, sorted, none twice.
pub(crate) fn checked_senders(
    topology: &dyn MigrationGraph,
    islands: usize,
    seed: u64,
) -> Result<Vec<Vec<usize>>> {
    if islands == 0 || islands > MAX_ISLANDS {
        return Err(Error::setting(
            "islands",
            islands,
            "1 to MAX_ISLANDS (4096) islands",
        ));
    }
    let mut senders = topology.senders(islands, seed)?;
    if senders.len() != islands {
        return Err(Error::setting(
            "topology",
            format!(
                "{} sender lists for {islands} islands from {topology:?}",
                senders.len()
            ),
            "one list per island",
        ));
    }
    for (i, list) in senders.iter_mut().enumerate() {
        list.sort_unstable();
        let bad = list.iter().find(|&&j| j >= islands || j == i);
        if let Some(&j) = bad {
            return Err(Error::setting(
                "topology",
                format!("island {i} of {islands} receiving from island {j} ({topology:?})"),
                "senders among the other islands",
            ));
        }
        if list.windows(2).any(|w| w[0] == w[1]) {
            return Err(Error::setting(
                "topology",
                format!("island {i} receiving twice from one island ({topology:?})"),
                "each sender once",
            ));
        }
    }
    Ok(senders)
}

/// A connected simple `degree`-regular graph on `n` vertices, as sorted
/// neighbour lists.
fn random_regular(n: usize, degree: usize, seed: u64) -> Result<Vec<Vec<usize>>> {
    if degree == 0 || degree >= n {
        return Err(Error::setting(
            "degree",
            degree,
            "at least 1 and below the number of islands",
        ));
    }
    if n % 2 == 1 && degree % 2 == 1 {
        return Err(Error::setting(
            "degree",
            format!("{degree} on {n} islands"),
            "an even degree or an even number of islands (the degrees must sum to an even number)",
        ));
    }
    if degree == 1 && n > 2 {
        return Err(Error::setting(
            "degree",
            format!("1 on {n} islands"),
            "a degree that connects every island (1 pairs them off, cut off from the rest)",
        ));
    }
    let mut rng = SearchRng::seed_from_u64(seed);
    // The complement of a sparse regular graph is a dense one: swap in the
    // sparser of the two, where a swap is rejected far less often.
    let complement = degree > (n - 1) / 2;
    let drawn = if complement { n - 1 - degree } else { degree };
    let mut edges = circulant(n, drawn);
    let mut adjacency = vec![Vec::with_capacity(drawn); n];
    for &(a, b) in &edges {
        adjacency[a].push(b);
        adjacency[b].push(a);
    }
    for _ in 0..MAX_SWAP_ROUNDS {
        for _ in 0..10 * edges.len() {
            swap_edges(&mut edges, &mut adjacency, &mut rng);
        }
        let mut graph = adjacency.clone();
        if complement {
            graph = (0..n)
                .map(|i| {
                    (0..n)
                        .filter(|&j| j != i && !adjacency[i].contains(&j))
                        .collect()
                })
                .collect();
        }
        for list in &mut graph {
            list.sort_unstable();
        }
        if connected(&graph) {
            return Ok(graph);
        }
    }
    Err(Error::setting(
        "degree",
        format!("{degree} on {n} islands"),
        "a degree for which a connected random regular graph is found in MAX_SWAP_ROUNDS rounds",
    ))
}

/// The circulant `d`-regular graph on `n` vertices: `i` linked to `i +- 1`
/// to `i +- d / 2`, and to `i + n / 2` for an odd `d` (then `n` is even).
fn circulant(n: usize, d: usize) -> Vec<(usize, usize)> {
    let mut edges = Vec::with_capacity(n * d / 2);
    for i in 0..n {
        for o in 1..=d / 2 {
            edges.push((i, (i + o) % n));
        }
        if d % 2 == 1 && i < n / 2 {
            edges.push((i, i + n / 2));
        }
    }
    edges
}

/// One degree-preserving swap: edges `(a, b)` and `(c, d)` become `(a, c)`
/// and `(b, d)`, or `(a, d)` and `(b, c)`, unless that makes a loop or
/// repeats an edge.
fn swap_edges(edges: &mut [(usize, usize)], adjacency: &mut [Vec<usize>], rng: &mut SearchRng) {
    if edges.len() < 2 {
        return;
    }
    let (i, j) = (
        rng.random_range(0..edges.len()),
        rng.random_range(0..edges.len()),
    );
    let ((a, b), (c, d)) = (edges[i], edges[j]);
    let (p, q) = if rng.random::<bool>() {
        ((a, c), (b, d))
    } else {
        ((a, d), (b, c))
    };
    let fresh =
        |(u, v): (usize, usize), adjacency: &[Vec<usize>]| u != v && !adjacency[u].contains(&v);
    if i == j || !fresh(p, adjacency) || !fresh(q, adjacency) || p == (q.1, q.0) || p == q {
        return;
    }
    let unlink = |adjacency: &mut [Vec<usize>], (u, v): (usize, usize)| {
        adjacency[u].retain(|&w| w != v);
        adjacency[v].retain(|&w| w != u);
    };
    unlink(adjacency, (a, b));
    unlink(adjacency, (c, d));
    for (u, v) in [p, q] {
        adjacency[u].push(v);
        adjacency[v].push(u);
    }
    edges[i] = p;
    edges[j] = q;
}

/// Whether every vertex is reached from vertex 0.
fn connected(adjacency: &[Vec<usize>]) -> bool {
    let mut seen = vec![false; adjacency.len()];
    let mut stack = vec![0];
    seen[0] = true;
    while let Some(v) = stack.pop() {
        for &w in &adjacency[v] {
            if !seen[w] {
                seen[w] = true;
                stack.push(w);
            }
        }
    }
    seen.iter().all(|&s| s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Every random regular graph the topology gives is simple,
        /// undirected, of the asked degree, connected, and the same for the
        /// same seed; a degree that cannot be is refused, never drawn.
        #[test]
        fn random_regular_graphs_are_regular_simple_and_connected(
            n in 2usize..40, degree in 1usize..40, seed in any::<u64>(),
        ) {
            let topology = MigrationTopology::RandomRegular { degree };
            match topology.senders(n, seed) {
                Ok(graph) => {
                    prop_assert!(degree < n && (n * degree) % 2 == 0);
                    for (i, s) in graph.iter().enumerate() {
                        prop_assert_eq!(s.len(), degree);
                        prop_assert!(!s.contains(&i));
                        prop_assert!(s.windows(2).all(|w| w[0] < w[1]));
                        for &j in s {
                            prop_assert!(graph[j].contains(&i));
                        }
                    }
                    prop_assert!(connected(&graph));
                    prop_assert_eq!(graph, topology.senders(n, seed).unwrap());
                }
                Err(_) => prop_assert!(
                    degree >= n || (n * degree) % 2 == 1 || (degree == 1 && n > 2)
                ),
            }
        }
    }

    #[test]
    fn ring_and_full_reach_every_island() {
        for n in 2..10 {
            for t in [MigrationTopology::Ring, MigrationTopology::Full] {
                let s = t.senders(n, 0).unwrap();
                let out: Vec<Vec<usize>> = (0..n)
                    .map(|i| (0..n).filter(|&j| s[j].contains(&i)).collect())
                    .collect();
                assert!(connected(&out), "{t:?} on {n}");
            }
        }
        assert!(MigrationTopology::Ring.senders(0, 0).is_err());
        assert!(MigrationTopology::Full.senders(MAX_ISLANDS + 1, 0).is_err());
        assert_eq!(
            MigrationTopology::Full.senders(1, 0).unwrap(),
            vec![Vec::<usize>::new()]
        );
    }
}
