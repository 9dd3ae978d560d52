//! Headless snapshots of the 3D view, compared with the references in `snapshots/` (see
//! `snapshot_support.rs` for the tolerance and UPDATE_SNAPSHOTS). They run on Mesa's software
//! Vulkan (lavapipe) and fail — never skip — when no adapter can be had.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

mod snapshot_support;

use teleassist::console::scene::ViewElement;
use teleassist::memory::TableKind;
use teleassist_render::{Gpu, Image, OFFSCREEN_FORMAT, Offscreen, Renderer, View, wgpu};
use teleassist_tests::{run_lines, script_session, view_scene};

const W: u32 = 1280;
const H: u32 = 720;

/// Draws a scene on lavapipe.
fn render(scene: &teleassist_render::Scene) -> Image {
    render_as(scene, OFFSCREEN_FORMAT)
}

/// Draws a scene on lavapipe into a target of `format`.
fn render_as(scene: &teleassist_render::Scene, format: wgpu::TextureFormat) -> Image {
    let gpu = Gpu::headless_on(wgpu::Backends::VULKAN)
        .expect("a Vulkan adapter (CI installs Mesa's lavapipe)");
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue, format, if gpu.msaa { 4 } else { 1 });
    let target = Offscreen::new(&gpu, &renderer, W, H).unwrap();
    target.render(&gpu, &mut renderer, scene).unwrap()
}

/// Runs the lines, then draws the view.
fn draw(
    lines: &[&str],
    view: View,
    hovered: Option<ViewElement>,
    selected: Option<ViewElement>,
) -> Image {
    let mut s = script_session();
    run_lines(&mut s, lines);
    render(&view_scene(&mut s, view, (hovered, selected), (W, H)))
}

/// 50 points and 10 trihedra, some of them the gripper's, after a move.
fn busy_memory() -> Vec<String> {
    let mut lines = Vec::new();
    for i in 0..40 {
        let (x, y) = (900 + (i % 8) * 110, -520 + (i / 8) * 260);
        lines.push(format!("DEFIPT AB CO {x} {y} {}", 300 + (i % 3) * 120));
    }
    for i in 0..8 {
        lines.push(format!("DEFIPT PI CO {} {} {}", -80 + i * 25, 60, 150 + i * 20));
    }
    for i in 0..6 {
        lines.push(format!("DEFITR AB CO {} {} {}", i * 30, i * 12 - 30, 180 - i * 20));
    }
    for i in 0..2 {
        lines.push(format!("DEFITR PI CO {} 0 {}", 45 + i * 45, i * 30));
    }
    lines.push("DEFIPT AB CO 1350 250 900".into());
    lines.push("COINCI MP 01 MA 41 TP 00 TA 03 V 80".into());
    lines
}

#[test]
fn home_pose_with_the_initial_memory() {
    snapshot_support::check("home_iso", &draw(&[], View::Iso, None, None), snapshot_support::VIEW);
}

#[test]
fn a_busy_memory_after_a_move_front_and_top() {
    let lines = busy_memory();
    let refs: Vec<&str> = lines.iter().map(String::as_str).collect();
    snapshot_support::check(
        "busy_front",
        &draw(&refs, View::Front, None, None),
        snapshot_support::VIEW,
    );
    snapshot_support::check(
        "busy_top",
        &draw(&refs, View::Top, None, None),
        snapshot_support::VIEW,
    );
}

#[test]
fn a_selected_and_a_hovered_element() {
    let lines =
        ["DEFIPT AB CO 1400 -300 600", "DEFIPT AB CO 1300 350 800", "DEFITR AB CO 45 0 180"];
    let image = draw(
        &lines,
        View::Iso,
        Some(ViewElement::Point(TableKind::Ma, 2)),
        Some(ViewElement::Point(TableKind::Ma, 1)),
    );
    snapshot_support::check("selected_hovered", &image, snapshot_support::VIEW);
}

#[test]
fn an_active_tradro_line_and_rotaxe_axis() {
    let lines = [
        "DEFIPT AB CO 1250 -200 900",
        "COINCI MP 01 MA 01 V 80",
        "TRADRO Y A 00 V",
        "MANCHE 1 0.6 T 1",
        "ROTAXE Z A 00 V SUR 2",
    ];
    snapshot_support::check(
        "tradro_rotaxe",
        &draw(&lines, View::Iso, None, None),
        snapshot_support::VIEW,
    );
}

#[test]
fn ten_thousand_points() {
    let mut s = script_session();
    let mut lines = Vec::new();
    for i in 0..9_999 {
        let (a, r) = (f64::from(i) * 0.137, 600.0 + f64::from(i % 50) * 22.0);
        lines.push(format!(
            "DEFIPT AB CO {:.1} {:.1} {:.1}",
            r * a.cos(),
            r * a.sin(),
            100.0 + f64::from(i % 37) * 45.0
        ));
    }
    let refs: Vec<&str> = lines.iter().map(String::as_str).collect();
    run_lines(&mut s, &refs);
    assert_eq!(s.memory().ma.len(), 10_000);
    let image = render(&view_scene(&mut s, View::Iso, (None, None), (W, H)));
    snapshot_support::check("ten_thousand_points", &image, snapshot_support::VIEW);
}

#[test]
fn a_non_srgb_target_gets_the_same_colours_encoded_by_the_shaders() {
    // The workstation's view texture is Rgba8Unorm (egui reads texture values as sRGB-coded)
    // and so is a WebGL2 canvas: the shaders, the clear colour and the labels encode sRGB there.
    let mut s = script_session();
    let scene = view_scene(&mut s, View::Iso, (None, None), (W, H));
    let srgb = render_as(&scene, wgpu::TextureFormat::Rgba8UnormSrgb);
    let unorm = render_as(&scene, wgpu::TextureFormat::Rgba8Unorm);
    // Blending and MSAA resolve run on coded values there, so edges differ a little.
    let far = srgb
        .rgba
        .chunks_exact(4)
        .zip(unorm.rgba.chunks_exact(4))
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > 6))
        .count();
    let total = (W * H) as usize;
    assert!(far * 100 < total, "{far} of {total} pixels differ by more than 6 levels");
    let mean =
        |img: &Image| img.rgba.iter().map(|&v| f64::from(v)).sum::<f64>() / img.rgba.len() as f64;
    assert!((mean(&srgb) - mean(&unorm)).abs() < 1.0, "{} vs {}", mean(&srgb), mean(&unorm));
}

#[test]
fn the_demonstration_cell_with_the_gripper_near_the_part() {
    // The table, the part, the column; the gripper tinted and the nearest pair drawn with its
    // distance, 80 mm over the grasp point.
    let mut s = script_session();
    s.replace_memory(teleassist::console::scripts::demo_memory().unwrap());
    run_lines(&mut s, &["COINCI MP 01 MA 02 TP 00 TA 02 V 60", "TRADRO Z P 00 A +120 V 30"]);
    let image = render(&view_scene(&mut s, View::Iso, (None, None), (W, H)));
    snapshot_support::check("cell_near_part", &image, snapshot_support::VIEW);
}
