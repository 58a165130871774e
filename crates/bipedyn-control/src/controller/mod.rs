//! The walking controller.
