"""Design for orientability: the smallest change to a drawing's hull (a chamfer, a tab, a moved
vertex) after which a certified plan meets every goal a designer sets (friction, plan length,
one pose, a process's tolerances, no marginal state, deep wells).  docs/design.md describes it."""
