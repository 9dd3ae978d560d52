//! Labels as real text (glyphon over cosmic-text), with the font embedded so that every machine —
//! headless, desktop, browser — draws the same glyphs.

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use glyphon::{
    Attrs, Buffer, Cache, Color, ColorMode, Family, FontSystem, Metrics, Resolution, Shaping,
    SwashCache, TextArea, TextAtlas, TextBounds, TextRenderer, Viewport,
};

use crate::frame::PlacedLabel;
use crate::gpu::RenderError;

/// The label font: DejaVu Sans Mono Bold (Bitstream Vera licence, `assets/fonts/`), the
/// characters a label can hold (`assets/fonts/subset.sh`): a quarter of the whole font's size.
const FONT: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../assets/fonts/DejaVuSansMono-Bold-labels.ttf"
));
/// Label size, pixels.
pub const LABEL_SIZE_PX: f32 = 15.0;

/// The text renderer and its glyph atlas.
pub struct Labels {
    fonts: FontSystem,
    swash: SwashCache,
    viewport: Viewport,
    atlas: TextAtlas,
    renderer: TextRenderer,
    /// Each text of the last frame, shaped: shaping is most of a label's cost on the CPU, and a
    /// still view shows the same labels frame after frame.
    shaped: HashMap<String, Buffer>,
}

impl Labels {
    /// A label renderer for targets of `format`, `samples` per pixel, with a depth attachment of
    /// `depth_format` (labels draw over everything).
    #[must_use]
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        samples: u32,
        depth_format: wgpu::TextureFormat,
    ) -> Self {
        // The embedded font alone: `FontSystem::new_with_fonts` loads the system's fonts too
        // (and names another monospace family), so labels would change with what a machine has
        // installed.
        let mut db = glyphon::fontdb::Database::new();
        db.load_font_source(glyphon::fontdb::Source::Binary(Arc::new(FONT)));
        db.set_monospace_family("DejaVu Sans Mono");
        let fonts = FontSystem::new_with_locale_and_db("en-US".to_owned(), db);
        let cache = Cache::new(device);
        let viewport = Viewport::new(device, &cache);
        // Web mode keeps the colours sRGB-coded, as a non-sRGB target wants them.
        let mode = if format.is_srgb() { ColorMode::Accurate } else { ColorMode::Web };
        let mut atlas = TextAtlas::with_color_mode(device, queue, &cache, format, mode);
        let depth = wgpu::DepthStencilState {
            format: depth_format,
            depth_write_enabled: Some(false),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        };
        let multisample = wgpu::MultisampleState { count: samples, ..Default::default() };
        let renderer = TextRenderer::new(&mut atlas, device, multisample, Some(depth));
        Self { fonts, swash: SwashCache::new(), viewport, atlas, renderer, shaped: HashMap::new() }
    }

    /// Shapes and uploads this frame's labels.
    ///
    /// # Errors
    /// [`RenderError::Labels`] when the glyph atlas cannot take them.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        labels: &[PlacedLabel],
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        self.viewport.update(queue, Resolution { width, height });
        let metrics = Metrics::new(LABEL_SIZE_PX, LABEL_SIZE_PX * 1.2);
        let wanted: HashSet<&str> = labels.iter().map(|l| l.text.as_str()).collect();
        self.shaped.retain(|text, _| wanted.contains(text.as_str()));
        let attrs = Attrs::new().family(Family::Monospace);
        for text in wanted {
            if !self.shaped.contains_key(text) {
                let mut buffer = Buffer::new(&mut self.fonts, metrics);
                buffer.set_size(Some(200.0), Some(LABEL_SIZE_PX * 1.5));
                buffer.set_text(text, &attrs, Shaping::Basic, None);
                buffer.shape_until_scroll(&mut self.fonts, false);
                self.shaped.insert(text.to_owned(), buffer);
            }
        }
        let shaped = &self.shaped;
        let areas = labels.iter().filter_map(|label| Some((shaped.get(&label.text)?, label)));
        let areas = areas.map(|(buffer, label)| TextArea {
            buffer,
            left: label.x,
            top: label.y,
            scale: 1.0,
            bounds: TextBounds {
                left: 0,
                top: 0,
                right: i32::try_from(width).unwrap_or(i32::MAX),
                bottom: i32::try_from(height).unwrap_or(i32::MAX),
            },
            default_color: Color::rgba(
                label.colour[0],
                label.colour[1],
                label.colour[2],
                label.colour[3],
            ),
            custom_glyphs: &[],
        });
        self.renderer
            .prepare(
                device,
                queue,
                &mut self.fonts,
                &mut self.atlas,
                &self.viewport,
                areas,
                &mut self.swash,
            )
            .map_err(|e| RenderError::Labels(e.to_string()))
    }

    /// Draws the prepared labels.
    ///
    /// # Errors
    /// [`RenderError::Labels`].
    pub fn render(&self, pass: &mut wgpu::RenderPass<'_>) -> Result<(), RenderError> {
        self.renderer
            .render(&self.atlas, &self.viewport, pass)
            .map_err(|e| RenderError::Labels(e.to_string()))
    }

    /// Frees glyphs no longer used.
    pub fn trim(&mut self) {
        self.atlas.trim();
    }
}
