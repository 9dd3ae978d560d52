//! The workstation's UI frame on the CPU, with 10 000 points in memory: egui's layout of every
//! panel (the tables draw only their visible rows), the view's scene built from the arm and the
//! memory, and, with the pointer over the view, the pick index (kept, or following the arm in a
//! motion) and a pick. The harness has no
//! GPU renderer, so the software rasteriser is left out; the renderer's own CPU work (the frame
//! geometry) is measured in `app/benches/view.rs`.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark

use criterion::{Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;
use teleassist::console::workstation::Workstation;

fn ui_frame(c: &mut Criterion) {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(|_| Workstation::new(teleassist_tests::many_points()).unwrap());
    h.step();
    h.step();
    assert_eq!(h.state().memory().ma.len(), 10_000);
    let mut group = c.benchmark_group("workstation UI frame, 10 000 points");
    group.bench_function("idle", |b| b.iter(|| h.step()));
    // Over the arm's upper arm in the default view, so that the pick finds something.
    let over_view = egui::pos2(640.0, 200.0);
    h.hover_at(over_view);
    h.step();
    h.step();
    let at = h.state().screen_position((teleassist::memory::TableKind::Ma, 0));
    assert!(h.state().hovered().is_some(), "the pointer is over an element ({at:?} is MA00)");
    group.bench_function("pointer over the view, arm still (pick on the kept index)", |b| {
        b.iter(|| {
            h.hover_at(over_view);
            h.step();
        });
    });
    // The arm moving (a joint move under way): the index follows the arm every frame (its
    // links refitted, the gripper's markers placed again), the memory's markers kept.
    h.state_mut().execute("ARTIC 160 0 0 0 90 0 V 5");
    group.bench_function("pointer over the view, arm moving (index follows the arm, pick)", |b| {
        b.iter(|| {
            h.hover_at(over_view);
            h.step();
        });
    });
    h.state_mut().stop();
    group.finish();
}

criterion_group!(benches, ui_frame);
criterion_main!(benches);
