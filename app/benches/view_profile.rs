//! Where a drawn frame of the 3D view goes (`cargo bench -p teleassist --bench view_profile`):
//! the busy scene of the `view` bench (10 000 points, 1 000 trihedra) drawn with one part taken
//! away at a time, and the CPU's share (the frame's geometry and the labels' shaping) timed apart
//! from the GPU's. Not criterion: it prints one median per row, each of 15 frames, so that the
//! rows can be compared within one run. First the empty pass at 4× MSAA taken apart (clear,
//! resolve, depth), in the offscreen format and in an sRGB one (`PROFILE_EMPTY_ONLY=1` stops
//! there). `PROFILE_ONLY="the busy scene"` draws that row alone (for `perf record`, or to
//! compare two builds run by turns); `PROFILE_SAVE=DIR` writes each row's image there (PPM).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark: failures abort it
#![allow(clippy::default_trait_access, clippy::too_many_lines)] // wgpu's descriptors, one table

mod common;

use std::time::{Duration, Instant};

use common::{H, W};
use teleassist::robot::ArmModel;
use teleassist_render::{Gpu, OFFSCREEN_FORMAT, Offscreen, Renderer, Scene};

const FRAMES: usize = 15;

fn median(mut f: impl FnMut()) -> Duration {
    f();
    let mut times: Vec<Duration> = (0..FRAMES)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed()
        })
        .collect();
    times.sort();
    times[FRAMES / 2]
}

fn busy(model: &ArmModel, points: i32, trihedra: u16) -> Scene {
    let mut scene = common::scene_at(model, &common::many_points(model, points), model.home);
    common::add_trihedra(&mut scene, trihedra);
    scene
}

fn main() {
    let model = ArmModel::rv80().unwrap();
    let gpu = Gpu::headless().unwrap();
    println!("adapter: {}, {W}×{H}, median of {FRAMES} frames", gpu.describe());
    let samples = if gpu.msaa { 4 } else { 1 };
    let only = std::env::var("PROFILE_ONLY").ok();
    if only.is_none() {
        empty_passes(&gpu);
    }
    if std::env::var_os("PROFILE_EMPTY_ONLY").is_some() {
        return;
    }
    let full = busy(&model, 9_999, 1_000);
    let home = busy(&model, 0, 0);
    let mut variants: Vec<(&str, Scene, u32)> = vec![("the busy scene", full.clone(), samples)];
    variants.push(("home", home.clone(), samples));
    let mut home_no_arm = home.clone();
    home_no_arm.instances.clear();
    variants.push(("home without the arm's meshes", home_no_arm, samples));
    let mut home_no_labels = home.clone();
    home_no_labels.points.iter_mut().for_each(|p| p.label = None);
    home_no_labels.trihedra.iter_mut().for_each(|t| t.label = None);
    variants.push(("home without labels", home_no_labels, samples));
    let mut home_no_floor = home.clone();
    home_no_floor.floor = false;
    variants.push(("home without the floor", home_no_floor, samples));
    let mut no_labels = full.clone();
    no_labels.points.iter_mut().for_each(|p| p.label = None);
    no_labels.trihedra.iter_mut().for_each(|t| t.label = None);
    variants.push(("without labels", no_labels, samples));
    let mut no_points = full.clone();
    no_points.points.clear();
    variants.push(("without points", no_points.clone(), samples));
    let mut no_trihedra = full.clone();
    no_trihedra.trihedra.clear();
    variants.push(("without trihedra", no_trihedra.clone(), samples));
    let mut small = no_trihedra.clone();
    small.points.iter_mut().for_each(|p| p.radius *= 0.5);
    variants.push(("without trihedra, points half as large", small, samples));
    let mut no_arm = full.clone();
    no_arm.instances.clear();
    variants.push(("without the arm's meshes", no_arm, samples));
    let mut empty = full.clone();
    empty.points.clear();
    empty.trihedra.clear();
    empty.instances.clear();
    empty.segments.clear();
    empty.planes.clear();
    empty.floor = false;
    variants.push(("nothing (clear, resolve, read back)", empty.clone(), samples));
    variants.push(("nothing, 1 sample a pixel", empty.clone(), 1));
    variants.push(("the busy scene, 1 sample a pixel", full.clone(), 1));
    // The ring's trihedra 3 times larger: heads of 2.4 to 3.2 px in radius, all drawn with the
    // coarse arrow.
    let mut near_trihedra = no_points.clone();
    near_trihedra.trihedra.iter_mut().for_each(|t| t.size *= 3.0);
    let mut bare = near_trihedra.clone();
    bare.trihedra.clear();
    let lines = |scene: &Scene| teleassist_render::frame::Frame::build(scene, W, H).lines.len();
    assert_eq!(lines(&near_trihedra), lines(&bare), "no trihedron of the row is drawn as lines");
    variants.push(("without points, trihedra 3 times larger", near_trihedra, samples));
    assert!(
        only.as_deref().is_none_or(|o| variants.iter().any(|v| v.0 == o)),
        "PROFILE_ONLY names no row"
    );
    let save = std::env::var("PROFILE_SAVE").ok();
    if let Some(dir) = &save {
        std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("PROFILE_SAVE={dir}: {e}"));
    }
    for (name, scene, samples) in &variants {
        if only.as_deref().is_some_and(|o| o != *name) {
            continue;
        }
        let mut renderer = Renderer::new(&gpu.device, &gpu.queue, OFFSCREEN_FORMAT, *samples);
        let target = Offscreen::new(&gpu, &renderer, W, H).unwrap();
        if let Some(dir) = &save {
            let img = target.render(&gpu, &mut renderer, scene).unwrap();
            let mut ppm = format!("P6 {} {} 255\n", img.width, img.height).into_bytes();
            for px in img.rgba.chunks_exact(4) {
                ppm.extend_from_slice(&px[..3]);
            }
            let file: String =
                name.chars().map(|c| if c.is_alphanumeric() { c } else { '_' }).collect();
            let path = format!("{dir}/{file}.ppm");
            std::fs::write(&path, ppm).unwrap_or_else(|e| panic!("writing {path}: {e}"));
        }
        let drawn = median(|| {
            target.render(&gpu, &mut renderer, scene).unwrap();
        });
        let prepared = median(|| {
            renderer.prepare(&gpu.device, &gpu.queue, scene, W, H).unwrap();
            gpu.device.poll(teleassist_render::wgpu::PollType::wait_indefinitely()).unwrap();
        });
        let unread = median(|| {
            renderer.prepare(&gpu.device, &gpu.queue, scene, W, H).unwrap();
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            target.target().record(&mut encoder, &renderer).unwrap();
            gpu.queue.submit(Some(encoder.finish()));
            gpu.device.poll(teleassist_render::wgpu::PollType::wait_indefinitely()).unwrap();
        });
        println!("{name:<40} not read back {:>7.2} ms", unread.as_secs_f64() * 1e3);
        println!(
            "{name:<40} drawn and read back {:>7.2} ms   of which prepared on the CPU {:>6.2} ms",
            drawn.as_secs_f64() * 1e3,
            prepared.as_secs_f64() * 1e3
        );
    }
}

/// The empty pass at 4 samples, taken apart: which attachment costs what.
fn empty_passes(gpu: &Gpu) {
    use teleassist_render::wgpu;
    let tex = |samples: u32, format: wgpu::TextureFormat| {
        gpu.device
            .create_texture(&wgpu::TextureDescriptor {
                label: None,
                size: wgpu::Extent3d { width: W, height: H, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            })
            .create_view(&Default::default())
    };
    for format in [OFFSCREEN_FORMAT, wgpu::TextureFormat::Rgba8UnormSrgb] {
        println!("{format:?}");
        let colour4 = tex(4, format);
        let resolved = tex(1, format);
        let depth4 = tex(4, teleassist_render::DEPTH_FORMAT);
        for (name, store, resolve, depth) in [
            ("colour ×4 stored", wgpu::StoreOp::Store, false, false),
            ("colour ×4 discarded", wgpu::StoreOp::Discard, false, false),
            ("colour ×4 stored, resolved", wgpu::StoreOp::Store, true, false),
            ("colour ×4 discarded, resolved", wgpu::StoreOp::Discard, true, false),
            ("colour ×4 discarded, resolved, depth ×4", wgpu::StoreOp::Discard, true, true),
        ] {
            let t = median(|| {
                let mut encoder = gpu.device.create_command_encoder(&Default::default());
                {
                    let _pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: None,
                        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                            view: &colour4,
                            depth_slice: None,
                            resolve_target: resolve.then_some(&resolved),
                            ops: wgpu::Operations {
                                load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                                store,
                            },
                        })],
                        depth_stencil_attachment: depth.then_some(
                            wgpu::RenderPassDepthStencilAttachment {
                                view: &depth4,
                                depth_ops: Some(wgpu::Operations {
                                    load: wgpu::LoadOp::Clear(1.0),
                                    store: wgpu::StoreOp::Discard,
                                }),
                                stencil_ops: None,
                            },
                        ),
                        timestamp_writes: None,
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                }
                gpu.queue.submit(Some(encoder.finish()));
                gpu.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
            });
            println!("empty pass: {name:<45} {:>7.2} ms", t.as_secs_f64() * 1e3);
        }
    }
}
