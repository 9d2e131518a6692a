//! The tracking controller (MODEL.md section 3).
