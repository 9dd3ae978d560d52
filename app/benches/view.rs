//! Benchmarks of the 3D view (`cargo bench -p teleassist --bench view`): the home scene drawn and
//! read back at 1280×720, the 10 000-point scene, building a frame's geometry on the CPU, and one
//! pick among 10 000 elements. The adapter is named in the output and in BENCHMARKS.md.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark: failures abort it

mod common;

use common::{H, W};
use criterion::{Criterion, criterion_group, criterion_main};
use teleassist::memory::SpaceMemory;
use teleassist::robot::ArmModel;
use teleassist_render::frame::Frame;
use teleassist_render::{Gpu, OFFSCREEN_FORMAT, Offscreen, PickIndex, Renderer, Scene};

fn scene(model: &ArmModel, memory: &SpaceMemory) -> Scene {
    common::scene_at(model, memory, model.home)
}

fn many_points(model: &ArmModel) -> SpaceMemory {
    common::many_points(model, 9_999)
}

fn view(c: &mut Criterion) {
    let model = ArmModel::rv80().unwrap();
    let home = scene(&model, &SpaceMemory::new(model.gripper_centre_in_ra * 1e3));
    let crowd = scene(&model, &many_points(&model));
    let gpu = Gpu::headless().unwrap();
    println!("adapter: {}", gpu.describe());
    let mut renderer =
        Renderer::new(&gpu.device, &gpu.queue, OFFSCREEN_FORMAT, if gpu.msaa { 4 } else { 1 });
    let target = Offscreen::new(&gpu, &renderer, W, H).unwrap();
    let mut group = c.benchmark_group("render 1280x720");
    group.sample_size(20);
    group.bench_function("home scene, drawn and read back", |b| {
        b.iter(|| target.render(&gpu, &mut renderer, &home).unwrap());
    });
    // And 1 000 trihedra (3 000 arrows) among them.
    let mut both = crowd.clone();
    common::add_trihedra(&mut both, 1000);
    group.bench_function("10 000 points and 1 000 trihedra, drawn and read back", |b| {
        b.iter(|| target.render(&gpu, &mut renderer, &both).unwrap());
    });
    group.bench_function("10 000 points, drawn and read back", |b| {
        b.iter(|| target.render(&gpu, &mut renderer, &crowd).unwrap());
    });
    group.finish();
    c.bench_function("frame geometry on the CPU, 10 000 points", |b| {
        b.iter(|| Frame::build(&crowd, W, H));
    });
    let index = PickIndex::build(&crowd, W, H);
    println!("pick index: {} shapes", index.len());
    let mut i = 0u32;
    c.bench_function("one pick among 10 000 elements", |b| {
        b.iter(|| {
            i = (i + 37) % (W * H);
            index.pick((i % W) as f32, (i / W) as f32)
        });
    });
}

/// The pick index as a motion uses it: kept for the memory's markers, following the arm, and
/// with 100 000 points (more than the memory's tables hold, as a scene could carry).
fn picking(c: &mut Criterion) {
    let model = ArmModel::rv80().unwrap();
    let crowd = scene(&model, &many_points(&model));
    // The memory's markers kept, the arm moved: what a frame of a motion pays for picking.
    let moved = |scene: &Scene, k: u32| {
        let mut joints = model.home;
        joints[0] += 0.001 * f64::from(k % 500);
        joints[1] -= 0.0007 * f64::from(k % 500);
        let mut moved = scene.clone();
        let arm =
            common::scene_at(&model, &SpaceMemory::new(model.gripper_centre_in_ra * 1e3), joints);
        moved.instances = arm.instances;
        moved
    };
    // 100 000 points: more than the memory's tables hold (10 000 each), as a scene could carry.
    let mut huge = crowd.clone();
    let template = crowd.points[5].clone();
    huge.points = (0..100_000u32)
        .map(|i| {
            let (a, r) = (i as f32 * 0.0137, 0.5 + (i % 120) as f32 * 0.011);
            let mut p = template.clone();
            p.position = glam::Vec3::new(r * a.cos(), r * a.sin(), 0.1 + (i % 91) as f32 * 0.018);
            p.label = Some(format!("P{i}"));
            p
        })
        .collect();
    for (count, scene) in [("10 000", &crowd), ("100 000", &huge)] {
        let poses: Vec<Scene> = (0..8).map(|k| moved(scene, k * 60)).collect();
        let mut followed = PickIndex::build(scene, W, H);
        let mut k = 0;
        c.bench_function(&format!("pick index following the arm, {count} points kept"), |b| {
            b.iter(|| {
                k = (k + 1) % poses.len();
                followed.follow_arm(&poses[k]);
            });
        });
        c.bench_function(&format!("pick index built, {count} points"), |b| {
            b.iter(|| PickIndex::build(scene, W, H));
        });
    }
    c.bench_function("frame geometry on the CPU, 100 000 points", |b| {
        b.iter(|| Frame::build(&huge, W, H));
    });
}

criterion_group!(benches, view, picking);
criterion_main!(benches);
