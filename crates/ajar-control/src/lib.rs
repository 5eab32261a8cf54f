//! The opening skill, written against the [`ajar_robot::Robot`] trait so that the same code drives
//! the simulated Stretch and a real one.
//!
//! So far: [`navigate`] (rotate, translate, rotate, as the authors do) and [`correct_by_touch`]
//! (the last centimetre by guarded moves: drawers and right-hinged doors extend the arm in 1 cm
//! steps until contact; left-hinged doors retract, turn the base a degree and extend again).
//! Every motion is bounded in distance, angle, steps and time, and ends with a reason.
//!
//! Not here yet: perception and planning glue, grasp, pull and the outcome (issue 6 continues).

pub mod contact;
pub mod navigate;

pub use contact::{correct_by_touch, CorrectionReport, CorrectionSettings};
pub use navigate::{navigate, NavigationReport, NavigationSettings};
