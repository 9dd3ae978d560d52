//! The 3D view of teleassist (filled in by the renderer issue).
