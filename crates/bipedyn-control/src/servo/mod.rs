//! Servos: calibration, the hobby-servo model and its identification.
