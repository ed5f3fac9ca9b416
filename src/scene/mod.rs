//! scene (placeholder; filled in by its owner)
