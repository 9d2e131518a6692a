//! The srths master library.
