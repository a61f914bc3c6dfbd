//! Communication models: whether two positions can talk (`inComms` in the paper).
//!
//! One [`CommModel`] type covers the three models; every caller passes the `blocked` predicate
//! that fits its question: walls of the true map when the simulation decides whether two
//! robots are linked, "not believed free" when a planner needs a link it can count on (unknown
//! space is assumed to block). Line of sight is [`crate::los::los`], the same function the
//! LiDAR uses.

use crate::grid::Cell;
use crate::los::{count_blocked, los};
use serde::{Deserialize, Serialize};

/// A communication model. Ranges are in metres; [`CommModel::in_comms`] takes the grid
/// resolution to convert.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum CommModel {
    /// Linked when in line of sight and within `range_m`.
    LineOfSight {
        /// Maximum link distance, metres.
        range_m: f64,
    },
    /// Linked when within `range_m`; walls are ignored.
    Disk {
        /// Maximum link distance, metres.
        range_m: f64,
    },
    /// Log-distance path loss with a fixed loss per blocking cell crossed:
    /// `P_rx = tx_power_dbm − ref_loss_db − 10·exponent·log10(max(d, 1 m)) − wall_loss_db·walls`,
    /// linked while `P_rx ≥ threshold_dbm` (and `d ≤ range_m`, a hard cut-off).
    Attenuation {
        /// Transmit power, dBm.
        tx_power_dbm: f64,
        /// Path loss at the 1 m reference distance, dB.
        ref_loss_db: f64,
        /// Path-loss exponent (2 free space, 2.7–4 indoors/urban).
        exponent: f64,
        /// Extra loss per occupied cell the straight segment touches, dB.
        wall_loss_db: f64,
        /// Receiver sensitivity: the link is up at or above this power, dBm.
        threshold_dbm: f64,
        /// Hard maximum link distance, metres.
        range_m: f64,
    },
}

impl Default for CommModel {
    fn default() -> Self {
        CommModel::LineOfSight { range_m: 200.0 }
    }
}

impl CommModel {
    /// Default parameters of the attenuation model: 20 dBm transmit, 40 dB at 1 m, exponent
    /// 3, 6 dB per wall cell, −90 dBm sensitivity, which reaches about 215 m in the open and
    /// loses a link behind about 12 m of wall at 50 m.
    pub fn attenuation_default() -> Self {
        CommModel::Attenuation {
            tx_power_dbm: 20.0,
            ref_loss_db: 40.0,
            exponent: 3.0,
            wall_loss_db: 6.0,
            threshold_dbm: -90.0,
            range_m: 1000.0,
        }
    }

    /// The farthest distance at which any link can exist, metres.
    pub fn max_range_m(&self) -> f64 {
        match *self {
            CommModel::LineOfSight { range_m } | CommModel::Disk { range_m } => range_m,
            CommModel::Attenuation {
                tx_power_dbm,
                ref_loss_db,
                exponent,
                threshold_dbm,
                range_m,
                ..
            } => {
                let budget_db = tx_power_dbm - ref_loss_db - threshold_dbm;
                let open_m = if exponent > 0.0 {
                    10f64.powf(budget_db / (10.0 * exponent))
                } else {
                    f64::INFINITY
                };
                range_m.min(open_m.max(1.0))
            }
        }
    }

    /// Whether the model is line of sight (its links are exactly the visible sets).
    pub fn is_line_of_sight(&self) -> bool {
        matches!(self, CommModel::LineOfSight { .. })
    }

    /// Checks the parameters once, so `in_comms` cannot misbehave later.
    pub fn validate(&self) -> Result<(), String> {
        let finite_pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be positive, got {v}"))
            }
        };
        match *self {
            CommModel::LineOfSight { range_m } | CommModel::Disk { range_m } => {
                finite_pos("range_m", range_m)
            }
            CommModel::Attenuation {
                tx_power_dbm,
                ref_loss_db,
                exponent,
                wall_loss_db,
                threshold_dbm,
                range_m,
            } => {
                finite_pos("range_m", range_m)?;
                finite_pos("exponent", exponent)?;
                for (name, v) in [
                    ("tx_power_dbm", tx_power_dbm),
                    ("ref_loss_db", ref_loss_db),
                    ("threshold_dbm", threshold_dbm),
                ] {
                    if !v.is_finite() {
                        return Err(format!("{name} must be finite, got {v}"));
                    }
                }
                if !(wall_loss_db.is_finite() && wall_loss_db >= 0.0) {
                    return Err(format!("wall_loss_db must be non-negative, got {wall_loss_db}"));
                }
                Ok(())
            }
        }
    }

    /// Whether positions `a` and `b` can communicate. `resolution_m` converts cells to
    /// metres; `blocked` says which cells are walls (see the module docs).
    ///
    /// Symmetric in `a` and `b` for every model.
    ///
    /// # Complexity
    /// `O(1)` for `Disk`; `O(|a − b|)` cells walked otherwise.
    pub fn in_comms(
        &self,
        a: Cell,
        b: Cell,
        resolution_m: f64,
        blocked: impl Fn(Cell) -> bool,
    ) -> bool {
        let d_m = a.dist_cells(b) * resolution_m;
        match *self {
            CommModel::LineOfSight { range_m } => d_m <= range_m && los(a, b, blocked),
            CommModel::Disk { range_m } => d_m <= range_m,
            CommModel::Attenuation {
                tx_power_dbm,
                ref_loss_db,
                exponent,
                wall_loss_db,
                threshold_dbm,
                range_m,
            } => {
                if d_m > range_m {
                    return false;
                }
                let free_space = ref_loss_db + 10.0 * exponent * d_m.max(1.0).log10();
                let budget = tx_power_dbm - free_space - threshold_dbm;
                if budget < 0.0 {
                    return false;
                }
                if wall_loss_db == 0.0 {
                    return true;
                }
                // Stop counting walls once the link is lost anyway.
                let max_walls = (budget / wall_loss_db).floor() as u32;
                let mut walls = 0u32;
                crate::los::for_each_crossed(a, b, |c| {
                    walls += u32::from(blocked(c));
                    walls <= max_walls
                }) && walls <= max_walls
            }
        }
    }

    /// Received power for the attenuation model (dBm), for logs and tests; `None` for the
    /// other models.
    pub fn received_power_dbm(
        &self,
        a: Cell,
        b: Cell,
        resolution_m: f64,
        blocked: impl Fn(Cell) -> bool,
    ) -> Option<f64> {
        match *self {
            CommModel::Attenuation {
                tx_power_dbm, ref_loss_db, exponent, wall_loss_db, ..
            } => {
                let d_m = a.dist_cells(b) * resolution_m;
                let walls = f64::from(count_blocked(a, b, blocked));
                Some(
                    tx_power_dbm
                        - ref_loss_db
                        - 10.0 * exponent * d_m.max(1.0).log10()
                        - wall_loss_db * walls,
                )
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn wall_at_x(x: i32) -> impl Fn(Cell) -> bool {
        move |c: Cell| c.x == x
    }

    #[test]
    fn line_of_sight_needs_range_and_sight() {
        let m = CommModel::LineOfSight { range_m: 10.0 };
        let open = |_: Cell| false;
        assert!(m.in_comms(Cell::new(0, 0), Cell::new(6, 8), 1.0, open));
        assert!(!m.in_comms(Cell::new(0, 0), Cell::new(6, 9), 1.0, open));
        assert!(!m.in_comms(Cell::new(0, 0), Cell::new(6, 0), 1.0, wall_at_x(3)));
        // Resolution scales the range: 8 cells at 2 m/cell is 16 m.
        assert!(!m.in_comms(Cell::new(0, 0), Cell::new(8, 0), 2.0, open));
    }

    #[test]
    fn disk_ignores_walls() {
        let m = CommModel::Disk { range_m: 10.0 };
        assert!(m.in_comms(Cell::new(0, 0), Cell::new(6, 0), 1.0, wall_at_x(3)));
    }

    #[test]
    fn attenuation_loses_links_through_walls() {
        let m = CommModel::attenuation_default();
        let (a, b) = (Cell::new(0, 0), Cell::new(50, 0));
        assert!(m.in_comms(a, b, 1.0, |_| false));
        // 20 − 40 − 30·log10(50) ≈ −71 dBm: 19 dB of margin, so three wall cells (18 dB) pass
        // and four (24 dB) do not.
        let walls = |n: i32| move |c: Cell| (10..10 + n).contains(&c.x);
        assert!(m.in_comms(a, b, 1.0, walls(3)));
        assert!(!m.in_comms(a, b, 1.0, walls(4)));
        let p = m.received_power_dbm(a, b, 1.0, walls(3)).unwrap();
        assert!((p - (20.0 - 40.0 - 30.0 * 50f64.log10() - 18.0)).abs() < 1e-9);
        assert!((m.max_range_m() - 10f64.powf(70.0 / 30.0)).abs() < 1e-9);
    }

    #[test]
    fn validation_names_the_field() {
        assert!(CommModel::Disk { range_m: -1.0 }.validate().unwrap_err().contains("range_m"));
        assert!(CommModel::default().validate().is_ok());
    }

    proptest! {
        #[test]
        fn every_model_is_symmetric(ax in 0i32..30, ay in 0i32..30, bx in 0i32..30, by in 0i32..30, k in 0u64..3, seed in any::<u64>()) {
            let blocked = |c: Cell| (c.x as u64 * 31 + c.y as u64 * 17).wrapping_add(seed).is_multiple_of(7);
            let m = match k {
                0 => CommModel::LineOfSight { range_m: 25.0 },
                1 => CommModel::Disk { range_m: 25.0 },
                _ => CommModel::Attenuation { tx_power_dbm: 20.0, ref_loss_db: 40.0, exponent: 2.0, wall_loss_db: 5.0, threshold_dbm: -80.0, range_m: 40.0 },
            };
            let (a, b) = (Cell::new(ax, ay), Cell::new(bx, by));
            prop_assert_eq!(m.in_comms(a, b, 1.0, blocked), m.in_comms(b, a, 1.0, blocked));
        }
    }
}
