//! Ranks that agree: before their first evaluation, the ranks of one
//! archipelago compare a fingerprint of everything that decides its
//! result, so that a rank started with another seed, population or
//! number of islands is refused instead of computing another answer.

use crate::engine::Engine;
use crate::error::{Error, Result};
use crate::fingerprint::Fingerprint;
use crate::problem::Problem;

use super::archipelago::Archipelago;
use super::transport::Transport;

impl<E> Archipelago<E>
where
    E: Engine + Clone + Send + Sync,
    E::State: Send,
{
    /// Everything the result depends on, a part each; not the
    /// parallelism, which changes no result.
    pub(crate) fn settings_fingerprint(&self, problem: &dyn Problem) -> Fingerprint {
        let o = &self.options;
        let mut f = Fingerprint::new("archipelago")
            .with_u64s("number of islands", &[self.islands() as u64])
            .with_u64s("seed", &[o.seed])
            .with_text("termination", &format!("{:?}", o.termination))
            .with_text("ranking", &format!("{:?}", o.ranking))
            .with_text("initial population", &format!("{:?}", o.initial_population))
            .with_text("local stage", &format!("{:?}", o.stage))
            .with_text("migration", &format!("{:?}", self.migration()))
            .with_text("topology", &self.topology().description())
            .with_text("local placement", &format!("{:?}", self.placement()));
        for (i, e) in self.engines().iter().enumerate() {
            let text = format!("{} {} {}", e.name(), e.population_size(), e.description());
            f = f.with_text(format!("engine of island {i}"), &text);
        }
        let b = problem.bounds();
        f = f.with_f64s("problem bounds", &[b.lower(), b.upper()].concat());
        if let Some(p) = problem.fingerprint() {
            f = f.with_parts_of("problem", &p);
        }
        f
    }

    /// `Ok` on every rank when every rank's settings are rank 0's;
    /// otherwise the same [`Error::RanksDisagree`] on every rank, naming
    /// the first rank that differs and the first setting in which it does.
    /// One gather and one broadcast: ranks that disagree on everything
    /// (even on the number of islands) still meet in them.
    pub(crate) fn check_ranks_agree(
        &self,
        problem: &dyn Problem,
        transport: &dyn Transport,
    ) -> Result<()> {
        if transport.ranks() <= 1 {
            return Ok(());
        }
        let mine = self.settings_fingerprint(problem).to_bytes();
        // Rank 0's verdict: empty, or the rank (u64 LE) and the part.
        let verdict = match transport.gather_bytes(&mine)? {
            None => Vec::new(),
            Some(all) => match first_disagreement(&all) {
                None => Vec::new(),
                Some((rank, part)) => {
                    let mut v = (rank as u64).to_le_bytes().to_vec();
                    v.extend_from_slice(part.as_bytes());
                    v
                }
            },
        };
        let verdict = transport.broadcast_bytes(&verdict)?;
        match verdict.split_first_chunk::<8>() {
            None => Ok(()),
            Some((rank, part)) => Err(Error::RanksDisagree {
                rank: u64::from_le_bytes(*rank) as usize,
                part: String::from_utf8_lossy(part).into_owned(),
            }),
        }
    }
}

/// The first rank whose fingerprint is not rank 0's, and the first part
/// in which it differs.
fn first_disagreement(all: &[Vec<u8>]) -> Option<(usize, String)> {
    let root = Fingerprint::from_bytes(all.first()?)?;
    all.iter().enumerate().skip(1).find_map(|(rank, bytes)| {
        let part = match Fingerprint::from_bytes(bytes) {
            Some(theirs) => root.first_difference(&theirs),
            None => Some("settings (unreadable)".to_string()),
        };
        part.map(|p| (rank, p))
    })
}
