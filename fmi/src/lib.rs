//! FMI 2.0 CS layer.
