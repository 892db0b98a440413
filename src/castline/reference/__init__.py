"""Mitsuba 3 references (the only package that imports mitsuba)."""
