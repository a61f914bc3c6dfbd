//! Real-data checks against the public benchmark files in `../shared/maps/` beside the
//! checkout: every MovingAI scenario's optimal length is reproduced by our path code on its
//! map, the ROS maps load with the size and geometry their YAML declares, and the planning
//! graphs keep every one of them connected.
//!
//! The folder is not part of the project. When it is absent each test prints why and
//! returns, unless `MACE_REQUIRE_SHARED=1`, which turns the absence into a failure (CI sets
//! it where the data is provisioned).

use mace_core::Truth;
use mace_core::formats::{movingai, ros};
use mace_core::planning_graph::PlanningGraph;
use mace_core::scen;
use std::collections::BTreeMap;
use std::fs;
use std::path::PathBuf;

/// `<repo root>/../shared/maps`, or `None` (after printing why) when it is absent and not
/// required.
fn shared_maps() -> Option<PathBuf> {
    // CARGO_MANIFEST_DIR is <root>/crates/mace-core.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let maps = root.join("../shared/maps");
    if maps.is_dir() {
        return Some(maps);
    }
    if std::env::var("MACE_REQUIRE_SHARED").as_deref() == Ok("1") {
        panic!("MACE_REQUIRE_SHARED=1 but {} is not a directory", maps.display());
    }
    println!("skipped: {} is absent (set MACE_REQUIRE_SHARED=1 to fail instead)", maps.display());
    None
}

fn read(path: &PathBuf) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn movingai_scenarios_match_optimal_lengths() {
    let Some(maps) = shared_maps() else { return };
    let dir = maps.join("movingai");
    let mut scen_files: Vec<PathBuf> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "scen"))
        .collect();
    scen_files.sort();
    assert!(!scen_files.is_empty(), "no .scen files in {}", dir.display());

    let mut total = 0;
    for scen_path in &scen_files {
        let scen = scen::parse(&read(scen_path))
            .unwrap_or_else(|e| panic!("{}: {e}", scen_path.display()));
        assert!(!scen.entries.is_empty(), "{}: no scenarios", scen_path.display());
        // Every line names the map it was made for; these files each serve one map.
        let map_name = &scen.entries[0].map_name;
        assert!(scen.entries.iter().all(|e| &e.map_name == map_name));
        let map_path = dir.join(map_name);
        let truth = movingai::parse(&read(&map_path))
            .unwrap_or_else(|e| panic!("{}: {e}", map_path.display()));
        let checks =
            scen::check(&scen, &truth).unwrap_or_else(|e| panic!("{}: {e}", scen_path.display()));
        let bad: Vec<_> = checks.iter().filter(|c| !c.matches()).collect();
        println!(
            "{}: {} of {} scenarios match",
            scen_path.file_name().unwrap_or_default().to_string_lossy(),
            checks.len() - bad.len(),
            checks.len()
        );
        assert!(
            bad.is_empty(),
            "{}: mismatches {:?}",
            scen_path.display(),
            &bad[..bad.len().min(5)]
        );
        total += checks.len();
    }
    assert!(total > 1000, "only {total} scenarios checked");
}

#[test]
fn ros_maps_load_with_their_geometry() {
    let Some(maps) = shared_maps() else { return };
    let dir = maps.join("ros");
    // (file, width, height, origin) as the YAML and PGM header declare them.
    let expected =
        [("depot.yaml", 604, 307, [0.0, 0.0]), ("tb3_sandbox.yaml", 384, 384, [-10.0, -10.0])];
    for (yaml_name, width, height, origin_m) in expected {
        let yaml_path = dir.join(yaml_name);
        let meta = ros::RosMapMeta::parse(&read(&yaml_path))
            .unwrap_or_else(|e| panic!("{}: {e}", yaml_path.display()));
        let image_path = dir.join(&meta.image);
        let bytes =
            fs::read(&image_path).unwrap_or_else(|e| panic!("{}: {e}", image_path.display()));
        let truth = ros::truth_from_image(&meta, &bytes)
            .unwrap_or_else(|e| panic!("{}: {e}", image_path.display()));
        let geom = truth.geometry();
        assert_eq!((truth.width(), truth.height()), (width, height), "{yaml_name}");
        assert_eq!(geom.resolution_m(), 0.05, "{yaml_name}");
        assert_eq!(geom.origin_m(), origin_m, "{yaml_name}");
        // A real map has both free floor and walls (unknown border counts as wall).
        let free = truth.free_count();
        println!("{yaml_name}: {width} x {height} cells, {free} free");
        assert!(free > truth.len() / 50 && free < truth.len(), "{yaml_name}: {free} free cells");
    }
}

/// Every public map, MovingAI and ROS: `G_move` on the truth has exactly one component per
/// free-space component at the default 5 m spacing and at a fine one, whatever the lattice
/// alone did (issue 14: a 5 m lattice does not pass the 1-cell doors of room-64-64-8).
#[test]
fn planning_graphs_keep_every_public_map_connected() {
    let Some(maps) = shared_maps() else { return };
    let mut truths = Vec::new();
    let dir = maps.join("movingai");
    let mut files: Vec<PathBuf> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "map"))
        .collect();
    files.sort();
    for path in files {
        let truth = movingai::parse(&read(&path)).unwrap_or_else(|e| panic!("{e}"));
        truths.push((path.file_name().unwrap().to_string_lossy().into_owned(), truth));
    }
    for yaml in ["depot.yaml", "tb3_sandbox.yaml"] {
        let path = maps.join("ros").join(yaml);
        let meta = ros::RosMapMeta::parse(&read(&path)).unwrap_or_else(|e| panic!("{e}"));
        let bytes = fs::read(maps.join("ros").join(&meta.image)).expect("ROS image");
        truths.push((yaml.to_string(), ros::truth_from_image(&meta, &bytes).expect("ROS map")));
    }
    assert!(truths.len() >= 7, "only {} maps", truths.len());
    let mut bridged = Vec::new();
    for (name, truth) in &truths {
        let (cell_comp, free_count) = truth.free_components();
        let res = truth.geometry().resolution_m();
        let default = (5.0 / res).round() as u32;
        for spacing in [default, 3] {
            let g = PlanningGraph::build(truth.geometry(), |i| truth.at(i) == Truth::Free, spacing);
            let labels = g.component_labels();
            let mut free_of = BTreeMap::new();
            let mut graph_of = BTreeMap::new();
            for v in 0..g.vertex_count() as u32 {
                let fc = cell_comp[truth.geometry().idx(g.cell(v))];
                let gc = labels[v as usize];
                assert_ne!(fc, u32::MAX, "{name}: vertex {v} on a wall");
                assert_eq!(*free_of.entry(gc).or_insert(fc), fc, "{name} @{spacing}: edge across");
                assert_eq!(*graph_of.entry(fc).or_insert(gc), gc, "{name} @{spacing}: split");
            }
            assert_eq!(graph_of.len(), free_count, "{name} @{spacing}: free area without vertex");
            let b = g.bridging();
            println!(
                "{name} @{spacing} cells: {free_count} free components; lattice {} pieces, \
                 +{} vertices, +{} edges",
                b.lattice_components, b.added_vertices, b.bridge_edges
            );
            if b.was_needed() {
                bridged.push(format!("{name}@{spacing}"));
            }
        }
    }
    assert!(
        bridged.iter().any(|b| b.starts_with("room-64-64-8.map@")),
        "the room map needs bridging at 5 m: {bridged:?}"
    );
}
