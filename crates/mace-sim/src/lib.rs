//! mace-sim
