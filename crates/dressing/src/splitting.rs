//! Geometric integrators (placeholder until the module lands).
