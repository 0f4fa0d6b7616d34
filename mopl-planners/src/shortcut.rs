//! shortcut (being written).
