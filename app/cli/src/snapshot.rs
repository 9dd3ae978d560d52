//! `run --snapshot`: the 3D view at the end of a script, rendered headless to a PNG file (the
//! `render` feature; a build without it says so instead).

use std::io::Write;
use std::path::Path;

use super::run::RunArgs;
use crate::UsageError;
use crate::control::execution::SimulatedArm;
#[cfg(feature = "render")]
use crate::control::runtime::ControllerPort;
use crate::control::runtime::SteppedController;
use crate::interpreter::Session;

#[cfg(feature = "render")]
use teleassist_render::View;
#[cfg(feature = "render")]
use teleassist_view::scene::ViewInputs;
#[cfg(feature = "render")]
use teleassist_view::snapshot::{render_view, write_png};

/// Renders the view of `session` to `path` and says so in `answers`.
#[cfg(feature = "render")]
pub(super) fn snapshot(
    session: &mut Session<SteppedController<SimulatedArm>>,
    arm: &crate::NamedArm,
    args: &RunArgs,
    path: &Path,
    answers: &mut dyn Write,
) -> anyhow::Result<()> {
    let model = &arm.model;
    let (meshes, _) = arm.meshes()?;
    let latest = session.port().latest();
    let joints = latest.joints;
    let trace: Vec<_> = session.port().trace().iter().map(|t| t.tool).collect();
    let target = session.motion_target();
    let inputs = ViewInputs {
        model,
        meshes: &meshes,
        joints,
        memory: session.memory(),
        coordinations: session.coordinations(),
        target,
        trace: &trace,
        hovered: None,
        selected: None,
        nearest: latest.nearest,
        cell_stop: latest.cell_stop,
    };
    let (w, h) = args.size;
    let view = View::parse(&args.view).ok_or_else(|| {
        UsageError(format!("{} is not a view (iso, front, side or top)", args.view))
    })?;
    let (image, adapter) = render_view(&inputs, view, w, h)?;
    write_png(path, &image)?;
    writeln!(answers, "snapshot {} ({w}×{h}, {adapter})", path.display())?;
    Ok(())
}

/// Without the renderer: a clear refusal.
#[cfg(not(feature = "render"))]
pub(super) fn snapshot(
    _session: &mut Session<SteppedController<SimulatedArm>>,
    _arm: &crate::NamedArm,
    _args: &RunArgs,
    _path: &Path,
    _answers: &mut dyn Write,
) -> anyhow::Result<()> {
    Err(UsageError(NO_RENDERER.to_owned()).into())
}

/// What a build without the renderer says of `--snapshot` and `robot meshes`.
#[cfg(not(feature = "render"))]
pub(super) const NO_RENDERER: &str =
    "this build of teleassist has no renderer (built without the `render` feature)";
