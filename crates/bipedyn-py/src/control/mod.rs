//! Bindings of bipedyn-control. (Minimal version made by the controller's branch; the servo bindings add
//! their modules here.)

pub mod controller;
