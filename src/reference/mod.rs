//! Scalar f64 CPU renderer following docs/RULES.md: the accuracy oracle.
