//! optimizer: the search for the best manufacturable cam law under stroke, reversal-angle,
//! radius, preload and motor-torque limits (DESIGN.md §5).
//!
//! Not built yet: the crate exists so the workspace has its final shape. The optimiser issue
//! fills it with the law families, the Clarabel core and the argmin layer.
