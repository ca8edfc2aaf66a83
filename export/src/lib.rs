//! export: DXF, STL and machining tables of cam laws (DESIGN.md §6).
//!
//! Not built yet: the crate exists so the workspace has its final shape. The export issue
//! fills it with exact LINE/ARC DXF, a closed STL solid and the EDM/mill table.
