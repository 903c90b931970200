"""Graded assignments for teachers, built and graded with otter-grader (docs/coursework.md)."""
