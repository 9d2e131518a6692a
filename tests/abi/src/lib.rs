//! ABI test host.
