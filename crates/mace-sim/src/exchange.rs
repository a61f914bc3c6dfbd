//! Links, subteams and information exchange (SPEC §2): who can talk this step, and the
//! fusion of maps and plans within each subteam.
//!
//! Maps are exchanged incrementally: each robot's journal lists the cells it learned, in
//! order, and `synced[j]` says how much of robot `j`'s journal a robot has already fused, so
//! an exchange costs only the cells that are new to the receiver.

use crate::metrics::Coverage;
use crate::robot::Robot;
use mace_core::comm::CommModel;
use mace_core::fusion::fuse_cells;
use mace_core::grid::TruthGrid;

/// Who a trial links: the config's communication model, or one of the two reference
/// conditions that bound what communication can be worth (the strategies `perfect-comm` and
/// `no-comm`, `StrategyHooks::link_rule`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LinkRule {
    /// Links from the config's `comm` model on the true map (every strategy of the paper).
    #[default]
    Model,
    /// Every robot linked to every other at every step: perfect communication.
    Always,
    /// Every robot linked at the first step (the team starts together and agrees on its
    /// first regions), none after: no communication once the team has left the start.
    StartOnly,
}

/// The link graph of one step: `linked(a, b)` for every pair, and subteams.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Links {
    n: usize,
    adj: Vec<bool>,
    /// Subteam id per robot (the lowest robot id in its component).
    pub subteam: Vec<usize>,
}

impl Links {
    /// No links among `n` robots.
    pub fn none(n: usize) -> Self {
        Self { n, adj: vec![false; n * n], subteam: (0..n).collect() }
    }

    /// Every robot linked to every other (one subteam).
    pub fn all(n: usize) -> Self {
        let mut adj = vec![true; n * n];
        for a in 0..n {
            adj[a * n + a] = false;
        }
        Self { n, adj, subteam: vec![0; n] }
    }

    /// The links of step `t` under `rule`: the config's `model` on the true map, everyone,
    /// or everyone at step 0 and no one after.
    pub fn for_step(
        rule: LinkRule,
        t: u64,
        truth: &TruthGrid,
        robots: &[Robot],
        model: &CommModel,
    ) -> Self {
        let n = robots.len();
        match rule {
            LinkRule::Model => Self::compute(truth, robots, model),
            LinkRule::Always => Self::all(n),
            LinkRule::StartOnly if t == 0 => Self::all(n),
            LinkRule::StartOnly => Self::none(n),
        }
    }

    /// Links on the true map under `model`, and their components.
    ///
    /// # Complexity
    /// `O(n² · distance)` line-of-sight walks for `n` robots.
    pub fn compute(truth: &TruthGrid, robots: &[Robot], model: &CommModel) -> Self {
        let n = robots.len();
        let mut links = Links::none(n);
        let res = truth.geometry().resolution_m();
        for a in 0..n {
            for b in a + 1..n {
                if model.in_comms(robots[a].pos, robots[b].pos, res, |c| truth.is_blocked(c)) {
                    links.adj[a * n + b] = true;
                    links.adj[b * n + a] = true;
                }
            }
        }
        // Components by repeated relaxation to the smallest id (n is small).
        let mut changed = true;
        while changed {
            changed = false;
            for a in 0..n {
                for b in 0..n {
                    if links.adj[a * n + b] && links.subteam[b] < links.subteam[a] {
                        links.subteam[a] = links.subteam[b];
                        changed = true;
                    }
                }
            }
        }
        links
    }

    /// Whether `a` and `b` are directly linked.
    #[inline]
    pub fn linked(&self, a: usize, b: usize) -> bool {
        self.adj[a * self.n + b]
    }

    /// Whether `a` and `b` are in the same subteam (connected through relays).
    #[inline]
    pub fn connected(&self, a: usize, b: usize) -> bool {
        self.subteam[a] == self.subteam[b]
    }

    /// The subteams with at least two members, each ascending, ordered by their lowest id.
    pub fn groups(&self) -> Vec<Vec<usize>> {
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for r in 0..self.n {
            if self.subteam[r] == r {
                let g: Vec<usize> = (0..self.n).filter(|&k| self.subteam[k] == r).collect();
                if g.len() >= 2 {
                    groups.push(g);
                }
            }
        }
        groups
    }

    /// Number of robots.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no robots.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
}

/// Two distinct robots, mutably.
pub(crate) fn pair_mut(robots: &mut [Robot], a: usize, b: usize) -> (&mut Robot, &mut Robot) {
    assert_ne!(a, b);
    if a < b {
        let (lo, hi) = robots.split_at_mut(b);
        (&mut lo[a], &mut hi[0])
    } else {
        let (lo, hi) = robots.split_at_mut(a);
        (&mut hi[0], &mut lo[b])
    }
}

/// Fuses the part of `src`'s journal up to `src_len` that `dst` has not seen into `dst`,
/// updating `dst`'s journal, frontiers, gain cache and the team's coverage. Returns the
/// number of cells that changed.
fn pull(dst: &mut Robot, src: &Robot, src_len: usize, coverage: &mut Coverage) -> usize {
    let from = dst.synced[src.id].min(src_len);
    let before = dst.journal.len();
    let journal = &mut dst.journal;
    let n = fuse_cells(&mut dst.belief, &src.belief, &src.journal[from..src_len], |i, _| {
        journal.push(i as u32)
    });
    dst.synced[src.id] = src_len;
    let id = dst.id;
    dst.absorb_journal_tail(before, |i| {
        coverage.on_known_free(id, i);
    });
    n
}

/// Exchanges maps and plans within every subteam. With `multi_hop`, a subteam pools
/// everything through its lowest-id member; without it, only directly linked pairs exchange,
/// each giving what it knew at the start of the phase (so nothing is relayed within a step).
/// Returns `(members, cells changed)` per subteam that exchanged.
pub fn exchange(
    robots: &mut [Robot],
    links: &Links,
    multi_hop: bool,
    coverage: &mut Coverage,
) -> Vec<(Vec<usize>, usize)> {
    let mut out = Vec::new();
    if multi_hop {
        for group in links.groups() {
            let leader = group[0];
            let mut changed = 0;
            for &m in &group[1..] {
                let (l, r) = pair_mut(robots, leader, m);
                let len = r.journal.len();
                changed += pull(l, r, len, coverage);
                let plans = r.plans.clone();
                l.plans.merge(&plans);
            }
            for &m in &group[1..] {
                let (l, r) = pair_mut(robots, leader, m);
                let len = l.journal.len();
                changed += pull(r, l, len, coverage);
                r.plans = l.plans.clone();
            }
            out.push((group, changed));
        }
    } else {
        let lens: Vec<usize> = robots.iter().map(|r| r.journal.len()).collect();
        let plans: Vec<_> = robots.iter().map(|r| r.plans.clone()).collect();
        for group in links.groups() {
            let mut changed = 0;
            for (ia, &a) in group.iter().enumerate() {
                for &b in &group[ia + 1..] {
                    if !links.linked(a, b) {
                        continue;
                    }
                    let (ra, rb) = pair_mut(robots, a, b);
                    changed += pull(ra, rb, lens[b], coverage);
                    changed += pull(rb, ra, lens[a], coverage);
                    ra.plans.merge(&plans[b]);
                    rb.plans.merge(&plans[a]);
                }
            }
            out.push((group, changed));
        }
    }
    out
}
