//! `mace maps`: lists the shipped maps with their size in cells and metres and their number
//! of free cells.

use crate::shipped::{self, ShippedMap};
use anyhow::Context as _;
use std::io::Write;
use std::process::ExitCode;

/// Arguments of `mace maps` (none yet).
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Prints the table of [`shipped::SHIPPED`].
///
/// # Errors
/// Internal failure if a shipped map does not parse or `out` cannot be written.
pub fn run(_args: &Args, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    write_table(shipped::SHIPPED, out)?;
    Ok(ExitCode::SUCCESS)
}

/// Writes one aligned row per map of `table`, after a header row; an empty table gets a note
/// instead of rows.
///
/// # Errors
/// Internal failure if an entry does not parse or `out` cannot be written.
pub fn write_table(table: &[ShippedMap], out: &mut dyn Write) -> anyhow::Result<()> {
    let mut rows = vec![[
        "name".to_string(),
        "cells".to_string(),
        "metres".to_string(),
        "free cells".to_string(),
        "description".to_string(),
    ]];
    for m in table {
        let truth = m.parse().with_context(|| format!("shipped map `{}` is corrupt", m.name))?;
        let [w_m, h_m] = truth.geometry().extent_m();
        rows.push([
            m.name.to_string(),
            format!("{} x {}", truth.width(), truth.height()),
            format!("{w_m:.1} x {h_m:.1}"),
            truth.free_count().to_string(),
            m.description.to_string(),
        ]);
    }
    let mut widths = [0usize; 4];
    for row in &rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    for row in &rows {
        writeln!(
            out,
            "{:<w0$}  {:>w1$}  {:>w2$}  {:>w3$}  {}",
            row[0],
            row[1],
            row[2],
            row[3],
            row[4],
            w0 = widths[0],
            w1 = widths[1],
            w2 = widths[2],
            w3 = widths[3],
        )?;
    }
    if table.is_empty() {
        writeln!(out, "(no maps are shipped in this build; pass `--map` a map file instead)")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_lists_size_and_free_cells() {
        let table = [
            ShippedMap {
                name: "tiny",
                movingai: "type octile\nheight 2\nwidth 3\nmap\n...\n.@.\n",
                description: "a test map",
            },
            ShippedMap {
                name: "long-name",
                movingai: "type octile\nheight 1\nwidth 12\nmap\n@@@@@@@@@@@.\n",
                description: "another",
            },
        ];
        let mut out = Vec::new();
        write_table(&table, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3, "{text}");
        assert!(lines[0].starts_with("name     "), "{text}");
        assert_eq!(lines[1], "tiny        3 x 2   3.0 x 2.0           5  a test map");
        assert_eq!(lines[2], "long-name  12 x 1  12.0 x 1.0           1  another");
    }

    #[test]
    fn empty_table_says_so() {
        let mut out = Vec::new();
        write_table(&[], &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text.lines().count(), 2);
        assert!(text.contains("no maps are shipped"));
    }

    #[test]
    fn corrupt_entry_is_an_error() {
        let table = [ShippedMap { name: "bad", movingai: "nope", description: "" }];
        let err = write_table(&table, &mut Vec::new()).unwrap_err();
        assert!(format!("{err:#}").starts_with("shipped map `bad` is corrupt: line 1"));
    }
}
