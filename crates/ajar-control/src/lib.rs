//! The opening skill, written against the [`ajar_robot::Robot`] trait so that the same code drives
//! the simulated Stretch and a real one.
//!
//! So far: [`navigate`] (rotate, translate, rotate, as the authors do) and [`correct_by_touch`]
//! (the last centimetre by guarded moves: drawers and right-hinged doors extend the arm in 1 cm
//! steps until contact; left-hinged doors retract, turn the base a degree and extend again).
//! Every motion is bounded in distance, angle, steps and time, and ends with a reason.
//!
//! [`open_front`] chains them into one attempt: perceive, plan, navigate, look again and replan,
//! pre-grasp, correct by touch, grasp, pull, with a stage and a reason for any failure.

pub mod contact;
pub mod navigate;
pub mod skill;

pub use contact::{correct_by_touch, CorrectionReport, CorrectionSettings, TouchMotion};
pub use navigate::{navigate, NavigationReport, NavigationSettings};
pub use skill::{open_front, Attempt, SkillSettings, Stage};
