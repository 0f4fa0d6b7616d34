//! extend (being written).
