//! Benchmark and test scenes.
