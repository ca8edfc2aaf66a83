//! Markdown report of a design.
#![allow(dead_code)]
