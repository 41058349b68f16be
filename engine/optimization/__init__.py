"""Ascent trajectory optimization: problem | transcription | solve, then re-simulate."""
