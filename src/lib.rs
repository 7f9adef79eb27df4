//! synseek: hybrid minimum-seeking control under unknown, switching control directions
//! (Abdelgalil and Poveda, "Hybrid Minimum-Seeking in Synergistic Lyapunov Functions"), simulated
//! on hybrid time domains and written to Rerun recordings.
//!
//! The layout follows the mathematics: [`hybrid`] is a generic hybrid system (C, F, D, G) and its
//! solver; [`manifold`] the spaces; [`synergy`] the synergistic potentials and the q-logic;
//! [`uncertainty`] the unknown directions θ; [`controller`] the laws compared; [`plant`] and
//! [`example`] the paper's five examples, [`obstacle`] the vehicles' obstacle (parry geometry and the
//! diffeomorphism φ of eq. (24)); [`closed_loop`] puts them together; [`record`] writes
//! what a run shows.

pub mod app;
pub mod bench;
pub mod cli;
pub mod closed_loop;
pub mod controller;
pub mod error;
pub mod example;
pub mod hybrid;
pub mod interrupt;
pub mod live;
pub mod manifold;
pub mod obstacle;
pub mod perturbation;
pub mod plant;
pub mod record;
pub mod report;
pub mod scenario;
pub mod scene;
pub mod simulation;
pub mod study;
pub mod summary;
pub mod sweep;
pub mod synergy;
pub mod trace;
pub mod uncertainty;
