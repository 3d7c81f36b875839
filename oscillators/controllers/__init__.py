"""The controller family behind one interface (work in progress; see docs/controllers.md)."""
