//! The independent plan validator (being written).
