//! The HandyMan recognizer (to be written).
