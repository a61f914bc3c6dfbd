//! What each robot believes its teammates intend: per teammate `j`, the plan
//! `p_j = (next frontier f̂_j, region q̂_j, timestamp t_j)`, merged by newest timestamp
//! whenever robots exchange (paper Sec. III), so knowledge travels through indirect
//! encounters too.

use crate::grid::Cell;

/// One robot's intention as known to someone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Plan {
    /// Step at which this information was current.
    pub stamp: u64,
    /// The region the robot was assigned, if any.
    pub region: Option<Cell>,
    /// The frontier it was heading to, if any.
    pub frontier: Option<Cell>,
}

/// Plans for every robot of the team (index = robot id), `None` when nothing is known.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct PlanTable {
    plans: Vec<Option<Plan>>,
}

impl PlanTable {
    /// An empty table for `n` robots.
    pub fn new(n: usize) -> Self {
        Self { plans: vec![None; n] }
    }

    /// The plan known for robot `j`.
    #[inline]
    pub fn get(&self, j: usize) -> Option<&Plan> {
        self.plans[j].as_ref()
    }

    /// Records a plan for robot `j` if it is newer than the one held (see [`Self::merge`]).
    pub fn offer(&mut self, j: usize, plan: Plan) {
        if self.plans[j].is_none_or(|p| plan > p) {
            self.plans[j] = Some(plan);
        }
    }

    /// Overwrites robot `j`'s plan unconditionally (a robot's own plan, or an auction result).
    pub fn set(&mut self, j: usize, plan: Plan) {
        self.plans[j] = Some(plan);
    }

    /// Keeps, for every robot, the newer of the two entries. Equal timestamps are resolved by
    /// comparing the whole entry, so merging is commutative: after two robots merge each
    /// other's tables they hold identical tables.
    ///
    /// # Complexity
    /// `O(team size)`.
    pub fn merge(&mut self, other: &PlanTable) {
        for (j, p) in other.plans.iter().enumerate() {
            if let Some(p) = p {
                self.offer(j, *p);
            }
        }
    }

    /// Number of robots.
    pub fn len(&self) -> usize {
        self.plans.len()
    }

    /// Whether the team is empty.
    pub fn is_empty(&self) -> bool {
        self.plans.is_empty()
    }

    /// Region points claimed by robots other than `me`.
    pub fn claimed_regions(&self, me: usize, out: &mut Vec<Cell>) {
        out.clear();
        out.extend(
            self.plans
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != me)
                .filter_map(|(_, p)| p.and_then(|p| p.region)),
        );
    }

    /// Frontiers claimed by robots other than `me`.
    pub fn claimed_frontiers(&self, me: usize, out: &mut Vec<Cell>) {
        out.clear();
        out.extend(
            self.plans
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != me)
                .filter_map(|(_, p)| p.and_then(|p| p.frontier)),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(stamp: u64, x: i32) -> Plan {
        Plan { stamp, region: Some(Cell::new(x, 0)), frontier: None }
    }

    #[test]
    fn merge_keeps_the_newest_entry() {
        let mut a = PlanTable::new(3);
        let mut b = PlanTable::new(3);
        a.set(0, plan(5, 1));
        a.set(2, plan(1, 7));
        b.set(0, plan(3, 2));
        b.set(1, plan(4, 3));
        b.set(2, plan(9, 8));
        let (mut ab, mut ba) = (a.clone(), b.clone());
        ab.merge(&b);
        ba.merge(&a);
        assert_eq!(ab, ba, "merging is commutative");
        assert_eq!(ab.get(0), Some(&plan(5, 1)));
        assert_eq!(ab.get(1), Some(&plan(4, 3)));
        assert_eq!(ab.get(2), Some(&plan(9, 8)));
        let mut claimed = Vec::new();
        ab.claimed_regions(0, &mut claimed);
        assert_eq!(claimed, vec![Cell::new(3, 0), Cell::new(8, 0)]);
    }
}
